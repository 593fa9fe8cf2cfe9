"""The ``physio-validate`` pre-commit hook, through the real ``pre-commit`` tool.

A plan repository made by ``physio init`` (a git repository) with a good and a broken plan;
``pre-commit try-repo`` against this checkout builds the hook's environment (pip installs
this checkout, offline, from the machine's local package index) and passes on the good plan
and on YAML that is not physio's, and fails on the broken one with its FILE:LINE:COL line.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.cli.hook import is_physio_document
from physio_dsl.cli.hook import main as hook_main
from physio_dsl.cli.init_cmd import plan_repository

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent


def _local_indexes() -> list[str]:
    """The ``file://`` package indexes pip is configured with (none: the hook's
    environment could only be built from the network)."""
    done = subprocess.run(
        [sys.executable, "-m", "pip", "config", "list"], capture_output=True, text=True
    )
    urls: list[str] = []
    for line in done.stdout.splitlines():
        key, _, value = line.partition("=")
        if key.strip().endswith(("index-url", "extra-index-url")):
            urls += [u for u in value.strip().strip("'\"").split() if u.startswith("file://")]
    return list(dict.fromkeys(u for u in urls if Path(u.removeprefix("file://")).is_dir()))


def _typo_line(repo: Path) -> int:
    text = (repo / "plans/broken.yaml").read_text("utf-8")
    return next(i for i, t in enumerate(text.splitlines(), 1) if t.startswith("sets_per_blok"))


def _broken(text: str) -> str:
    return text.replace("name: first_plan ", "name: broken ").replace(
        "sets_per_block: 3 ", "sets_per_blok: 3 "
    )


@pytest.fixture()
def plan_repo(tmp_path, capsys) -> Path:
    repo = tmp_path / "clinic"
    assert main(["init", str(repo), "--hook-repo", str(ROOT), "--hook-rev", "HEAD"]) == 0
    capsys.readouterr()
    good = (repo / "plans/first_plan.yaml").read_text("utf-8")
    (repo / "plans/broken.yaml").write_text(_broken(good), encoding="utf-8")
    (repo / "settings.yaml").write_text("colour: blue\n", encoding="utf-8")
    return repo


def test_the_hook_validates_only_physio_documents(plan_repo, capsys, monkeypatch):
    monkeypatch.chdir(plan_repo)
    assert not is_physio_document(Path(".pre-commit-config.yaml"))
    assert not is_physio_document(Path("settings.yaml"))
    assert not is_physio_document(Path(".github/workflows/validate.yml"))
    assert is_physio_document(Path("plans/first_plan.yaml"))
    lost = Path("lost_kind.yaml")
    lost.write_text(
        "# yaml-language-server: $schema=schemas/plan.schema.json\nname: x\n", encoding="utf-8"
    )
    assert is_physio_document(lost)  # a plan that lost its kind: is still checked
    for text, ours in [
        ("kind: plna\n", True),  # a misspelt kind is checked (and reported)
        ("'kind': \"pattern\"\n", True),
        ("kind:\n", True),
        ("apiVersion: apps/v1\nkind: Deployment\n", False),  # another tool's kind
        ("spec:\n  kind: plan\n", False),  # not at the top level
    ]:
        Path("other.yaml").write_text(text, encoding="utf-8")
        assert is_physio_document(Path("other.yaml")) is ours, text
    good = ["plans/first_plan.yaml", "settings.yaml", ".pre-commit-config.yaml"]
    assert hook_main(good) == 0
    assert hook_main(["settings.yaml"]) == 0
    assert hook_main([]) == 0
    capsys.readouterr()
    assert hook_main(["plans/broken.yaml", "plans/first_plan.yaml"]) == 1
    err = capsys.readouterr().err
    line = _typo_line(plan_repo)
    assert err.startswith(
        f"plans/broken.yaml:{line}:1: sets_per_blok: unknown field 'sets_per_blok'"
    )
    assert hook_main([str(lost)]) == 1
    assert "lost_kind.yaml:2:1: kind: missing 'kind:'" in capsys.readouterr().err


def test_the_hook_imports_no_numerical_package(plan_repo):
    code = (
        "import sys\nfrom physio_dsl.cli.hook import main\n"
        "assert main(['plans/broken.yaml', 'plans/first_plan.yaml', 'settings.yaml']) == 1\n"
        "bad = [m for m in ('numba', 'numpy', 'torch', 'scipy') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=plan_repo, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert f"plans/broken.yaml:{_typo_line(plan_repo)}:1: sets_per_blok" in done.stderr


def _git(repo: Path, *args: str) -> None:
    subprocess.run(
        ["git", "-c", "user.email=t@example.org", "-c", "user.name=t", *args],
        cwd=repo,
        check=True,
        capture_output=True,
    )


def _head() -> str:
    done = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True, check=True
    )
    return done.stdout.strip()


@pytest.fixture()
def pre_commit(plan_repo, tmp_path) -> tuple[str, dict[str, str]]:
    """The pre-commit program and an environment that builds hooks offline."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs git and a git checkout of physio")
    program = shutil.which("pre-commit", path=str(BIN)) or shutil.which("pre-commit")
    if program is None:
        pytest.skip("pre-commit is not installed (pip install pre-commit, or the dev extra)")
    indexes = _local_indexes()
    if not indexes:
        pytest.skip(
            "no local package index in pip's configuration: pre-commit would have to download "
            "the hook's dependencies to build its environment"
        )
    _git(plan_repo, "init", "-q")
    _git(plan_repo, "add", "-A")
    env = {
        **os.environ,
        "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-home"),
        "PIP_INDEX_URL": indexes[0],
        "PIP_EXTRA_INDEX_URL": " ".join(indexes[1:]),
        "PIP_NO_INPUT": "1",
        "PATH": str(BIN) + os.pathsep + os.environ.get("PATH", ""),
    }
    return program, env


def _typo_message(repo: Path) -> str:
    return (
        f"plans/broken.yaml:{_typo_line(repo)}:1: sets_per_blok: unknown field 'sets_per_blok'; "
        "did you mean 'sets_per_block'?"
    )


@pytest.mark.slow
def test_pre_commit_try_repo_passes_the_good_plan_and_fails_the_broken_one(plan_repo, pre_commit):
    program, env = pre_commit
    # The committed checkout (what CI's clean clone is): try-repo would otherwise mix in
    # whatever uncommitted changes the working tree holds.
    head = _head()

    def try_repo(*files: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [program, "try-repo", str(ROOT), "physio-validate", "--ref", head, "--files", *files],
            cwd=plan_repo,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )

    good = try_repo("plans/first_plan.yaml", "settings.yaml", ".pre-commit-config.yaml")
    assert good.returncode == 0, good.stdout + good.stderr
    assert "physio validate....." in good.stdout and "Passed" in good.stdout
    bad = try_repo("plans/broken.yaml", "plans/first_plan.yaml")
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert "Failed" in bad.stdout
    assert _typo_message(plan_repo) in bad.stdout


@pytest.mark.slow
def test_the_config_physio_init_writes_runs_the_hook(plan_repo, pre_commit):
    """What a clinician runs: pre-commit with the repository's own config, on every file
    (the workflow, pre-commit's config and other YAML among them)."""
    program, env = pre_commit
    config = plan_repository(str(ROOT), _head())[".pre-commit-config.yaml"]
    (plan_repo / ".pre-commit-config.yaml").write_text(config, encoding="utf-8")
    _git(plan_repo, "add", "-A")

    def run_all() -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [program, "run", "--all-files"],
            cwd=plan_repo,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )

    bad = run_all()
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert _typo_message(plan_repo) in bad.stdout
    _git(plan_repo, "rm", "-q", "-f", "plans/broken.yaml")
    good = run_all()
    assert good.returncode == 0, good.stdout + good.stderr
    assert "physio validate....." in good.stdout and "Passed" in good.stdout
