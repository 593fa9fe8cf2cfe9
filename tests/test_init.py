"""``physio init``: a plan repository that validates, shows and runs its CI workflow's
commands from a temporary folder, and never writes over a file."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from physio_dsl.cli import main
from physio_dsl.cli.init_cmd import plan_repository
from physio_dsl.loader import load_plan
from physio_dsl.schema.export import json_schemas, render_schema, schema_filename

ROOT = Path(__file__).resolve().parent.parent
BIN = str(Path(sys.executable).parent)


def _env() -> dict[str, str]:
    return {**os.environ, "PATH": BIN + os.pathsep + os.environ.get("PATH", "")}


def _init(folder: Path, capsys) -> tuple[int, str]:
    code = main(
        ["init", str(folder), "--hook-repo", "https://example.org/physio", "--hook-rev", "v9"]
    )
    return code, capsys.readouterr().err


def test_init_writes_a_repository_that_validates_and_shows(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, err = _init(Path("clinic"), capsys)
    assert code == 0, err
    assert (
        err.splitlines()[0]
        == "created clinic: a plan repository of "
        + str(sum(p.is_file() for p in Path("clinic").rglob("*")))
        + " files"
    )
    repo = Path("clinic")
    names = {p.relative_to(repo).as_posix() for p in repo.rglob("*") if p.is_file()}
    assert {
        "plans/first_plan.yaml",
        "README.md",
        ".gitignore",
        ".pre-commit-config.yaml",
        ".github/workflows/validate.yml",
        "patients/average_performer.yaml",
        "patients/patterns/struggling_day.yaml",
        "schemas/plan.schema.json",
    } <= names
    # Copies of every shipped patient and pattern, schema lines pointing at schemas/.
    for shipped in sorted((ROOT / "patients").rglob("*.yaml")):
        rel = shipped.relative_to(ROOT).as_posix()
        copy = (repo / rel).read_text("utf-8")
        first, rest = copy.split("\n", 1)
        assert rest == shipped.read_text("utf-8").split("\n", 1)[1]
        schema = first.removeprefix("# yaml-language-server: $schema=")
        assert (repo / rel).parent.joinpath(schema).resolve().is_file()
    for kind, body in json_schemas().items():
        assert (repo / "schemas" / schema_filename(kind)).read_text("utf-8") == render_schema(body)
    plan_schema = (repo / "plans/first_plan.yaml").read_text("utf-8").split("\n", 1)[0]
    assert plan_schema == "# yaml-language-server: $schema=../schemas/plan.schema.json"
    # The starter plan is what the brief asks for, and resolves its ids in the copies.
    bundle = load_plan(repo / "plans/first_plan.yaml")
    plan = bundle.plan
    assert (plan.ability, plan.phases, plan.feedback) == (5, ("active", "resistive"), "after_block")
    assert isinstance(plan.goal_reps, dict) and set(plan.goal_reps) == {"active", "resistive"}
    assert plan.safety is not None and plan.safety.max_reps is not None
    assert all(p.is_builtin for p in bundle.policies)
    capsys.readouterr()
    assert main(["show", str(repo / "plans/first_plan.yaml"), "--json"]) == 0
    view = json.loads(capsys.readouterr().out)
    cohort = [e["file"] for e in view["patients"] + view["patterns"]]
    assert len(cohort) == 6
    assert all(repo.resolve() in Path(f).resolve().parents for f in cohort)
    assert main(["validate", str(repo)]) == 1  # the .pre-commit config and workflow have no kind
    capsys.readouterr()
    assert main(["validate", str(repo / "plans"), str(repo / "patients")]) == 0
    assert main(["show", str(repo / "plans/first_plan.yaml")]) == 0
    hooks = yaml.safe_load((repo / ".pre-commit-config.yaml").read_text("utf-8"))
    assert hooks == {
        "repos": [
            {
                "repo": "https://example.org/physio",
                "rev": "v9",
                "hooks": [{"id": "physio-validate", "args": ["--strict"]}],
            }
        ]
    }


def _workflow_commands(repo: Path) -> list[str]:
    flow = yaml.safe_load((repo / ".github/workflows/validate.yml").read_text("utf-8"))
    steps = flow["jobs"]["validate"]["steps"]
    return [s["run"] for s in steps if "run" in s]


def test_workflow_commands_run_and_a_broken_plan_fails_with_its_position(tmp_path, capsys):
    repo = tmp_path / "clinic"
    assert _init(repo, capsys)[0] == 0
    commands = _workflow_commands(repo)
    install, checks = commands[0], commands[1:]
    assert install == 'pip install "physio-dsl @ git+https://example.org/physio@v9"'
    assert "physio validate --strict plans patients" in checks
    for command in checks:
        done = subprocess.run(
            ["bash", "-c", command], cwd=repo, env=_env(), capture_output=True, text=True
        )
        assert done.returncode == 0, (command, done.stderr)
    good = (repo / "plans/first_plan.yaml").read_text("utf-8")
    (repo / "plans/broken.yaml").write_text(
        good.replace("name: first_plan ", "name: broken ").replace(
            "sets_per_block: 3 ", "sets_per_blok: 3 "
        ),
        encoding="utf-8",
    )
    line = next(i for i, t in enumerate(good.splitlines(), 1) if t.startswith("sets_per_block"))
    failed = [
        subprocess.run(["bash", "-c", c], cwd=repo, env=_env(), capture_output=True, text=True)
        for c in checks
    ]
    on_plans = [d.returncode for c, d in zip(checks, failed) if "schema" not in c]
    # validate, run --check and show fail; the schemas are fine
    assert len(on_plans) == 3 and all(on_plans)
    assert (
        f"plans/broken.yaml:{line}:1: sets_per_blok: unknown field 'sets_per_blok'; did you "
        "mean 'sets_per_block'?" in failed[0].stderr
    )
    # A warning alone fails the workflow's --strict validate (issue 25, item 2).
    (repo / "plans/broken.yaml").unlink()
    (repo / "plans/warns.yaml").write_text(
        good.replace("name: first_plan ", "name: warns ").replace(
            "max_increase: 2 ", 'max_increase: "25%" '
        ),
        encoding="utf-8",
    )
    validate = next(c for c in checks if c.startswith("physio validate"))
    done = subprocess.run(
        ["bash", "-c", validate], cwd=repo, env=_env(), capture_output=True, text=True
    )
    assert done.returncode == 1
    assert "plans/warns.yaml:" in done.stderr and ": warning: safety.max_increase: " in done.stderr


def test_local_checkout_is_the_default_hook_source(tmp_path, capsys):
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    assert main(["init", str(tmp_path / "r")]) == 0
    hooks = yaml.safe_load((tmp_path / "r/.pre-commit-config.yaml").read_text("utf-8"))
    repo = hooks["repos"][0]
    assert repo["rev"] and repo["hooks"] == [{"id": "physio-validate", "args": ["--strict"]}]
    flow = _workflow_commands(tmp_path / "r")[0]
    assert "physio-dsl @ git+" in flow and repo["rev"] in flow


def test_refuses_to_write_over_files_and_names_them(tmp_path, capsys):
    repo = tmp_path / "clinic"
    (repo / "plans").mkdir(parents=True)
    (repo / "plans/first_plan.yaml").write_text("mine\n", encoding="utf-8")
    (repo / "README.md").write_text("my readme\n", encoding="utf-8")
    (repo / "notes.txt").write_text("kept\n", encoding="utf-8")
    code, err = _init(repo, capsys)
    assert code == 1
    assert "already has 2 of the files physio init writes; nothing was written" in err
    assert f"  {repo / 'README.md'}" in err.splitlines()
    assert f"  {repo / 'plans/first_plan.yaml'}" in err.splitlines()
    assert sorted(p.name for p in repo.rglob("*")) == [
        "README.md",
        "first_plan.yaml",
        "notes.txt",
        "plans",
    ]
    assert (repo / "README.md").read_text("utf-8") == "my readme\n"


def test_refuses_a_file_in_the_way_of_a_folder(tmp_path, capsys):
    (tmp_path / "clinic").mkdir()
    (tmp_path / "clinic/schemas").write_text("x", encoding="utf-8")
    code, err = _init(tmp_path / "clinic", capsys)
    assert code == 1 and f"  {tmp_path / 'clinic/schemas'}" in err.splitlines()
    assert [p.name for p in (tmp_path / "clinic").iterdir()] == ["schemas"]
    (tmp_path / "file").write_text("x", encoding="utf-8")
    code, err = _init(tmp_path / "file", capsys)
    assert code == 1 and "exists and is not a folder" in err


def test_refuses_a_folder_named_like_a_plan_file(tmp_path, capsys):
    code, err = _init(tmp_path / "new" / "knee_plan.yaml", capsys)
    assert code == 1 and "names a YAML file" in err and "physio init my_clinic" in err
    assert not (tmp_path / "new").exists()  # nothing made


def test_existing_empty_folder_is_fine_and_files_are_the_plan(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert _init(tmp_path / "empty", capsys)[0] == 0
    files = plan_repository("https://example.org/physio", "v9")
    for rel, text in files.items():
        assert (tmp_path / "empty" / rel).read_text("utf-8") == text


def test_init_imports_no_numerical_package(tmp_path):
    code = (
        "import sys\nfrom physio_dsl.cli import main\n"
        f"args = ['init', {str(tmp_path / 'r')!r}, '--hook-repo', 'x', '--hook-rev', 'y']\n"
        "assert main(args) == 0\n"
        "bad = [m for m in ('numba', 'numpy', 'torch', 'scipy') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
