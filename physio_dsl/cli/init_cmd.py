"""``physio init DIR``: start a clinician's plan repository, ready to validate and run.

It writes a starter plan, copies of the shipped patient profiles and daily patterns (their
``# yaml-language-server: $schema=`` lines pointing at a ``schemas/`` copy written beside
them), a ``.pre-commit-config.yaml`` running physio's ``physio-validate`` hook, a GitHub
Actions workflow that installs physio and validates every file, and a README. It never
writes over a file: if any target exists it names them all, writes nothing and exits 1.
Nothing here imports a numerical package.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from .. import __version__
from ..atomic import write_text_atomic
from ..errors import PhysioError
from ..loader.shipped import PACKAGE_PARENT, content_root
from ..schema.export import json_schemas, render_schema, schema_filename
from .console import error, finish, say

__all__ = ["init", "plan_repository", "hook_source"]

TEMPLATES = Path(__file__).resolve().parent.parent / "templates" / "init"

# template file -> where it goes in the new repository
SKELETON: dict[str, str] = {
    "plan.yaml": "plans/first_plan.yaml",
    "README.md": "README.md",
    "gitignore": ".gitignore",
    "pre-commit-config.yaml": ".pre-commit-config.yaml",
    "validate.yml": ".github/workflows/validate.yml",
}

_SCHEMA_LINE = re.compile(r"^# yaml-language-server: \$schema=\S*\n?")


def _git(root: Path, *args: str) -> str | None:
    git = shutil.which("git")
    if git is None or not (root / ".git").exists():
        return None
    try:
        done = subprocess.run(
            [git, "-C", str(root), *args], capture_output=True, text=True, timeout=20, check=False
        )
    except (OSError, subprocess.SubprocessError):
        return None
    out = done.stdout.strip()
    return out if done.returncode == 0 and out else None


def hook_source(repo: str | None, rev: str | None) -> tuple[str, str]:
    """Where pre-commit and CI get physio: ``repo`` and ``rev``, defaulting to the git
    checkout this physio runs from (its ``origin`` remote, else its path, at its current
    commit), else the version tag."""
    if repo is None:
        repo = _git(PACKAGE_PARENT, "remote", "get-url", "origin")
        if repo is None and (PACKAGE_PARENT / ".git").exists():
            repo = str(PACKAGE_PARENT)
        if repo is None:
            raise PhysioError(
                "cannot tell where this physio comes from (it is not a git checkout); "
                "give --hook-repo URL (and --hook-rev TAG) for the pre-commit and CI files"
            )
    if rev is None:
        local = Path(repo)
        here = local if local.is_dir() else PACKAGE_PARENT
        rev = _git(here, "rev-parse", "HEAD") or f"v{__version__}"
    return repo, rev


def _pip_url(repo: str) -> str:
    if "://" in repo or repo.startswith("git@"):
        return repo
    return Path(repo).resolve().as_uri()


def _with_schema_line(text: str, schema: str) -> str:
    return f"# yaml-language-server: $schema={schema}\n" + _SCHEMA_LINE.sub("", text, count=1)


def _shipped_patients() -> dict[str, str]:
    try:
        root = content_root() / "patients"
    except PhysioError:
        raise PhysioError(
            "physio init copies the patient profiles and daily patterns shipped in physio's "
            f"source folder (patients/), which this install does not have ({PACKAGE_PARENT}); "
            "run it from an install of a physio checkout (pip install -e PATH), or from a "
            "checkout's folder"
        ) from None
    out: dict[str, str] = {}
    for path in sorted(root.glob("*.yaml")):
        schema = f"../schemas/{schema_filename('patient')}"
        out[f"patients/{path.name}"] = _with_schema_line(path.read_text("utf-8"), schema)
    for path in sorted((root / "patterns").glob("*.yaml")):
        schema = f"../../schemas/{schema_filename('pattern')}"
        out[f"patients/patterns/{path.name}"] = _with_schema_line(path.read_text("utf-8"), schema)
    if not out:
        raise PhysioError(f"no shipped patient profiles found in {root}")
    return out


def plan_repository(repo: str, rev: str) -> dict[str, str]:
    """Every file of a new plan repository: relative path -> text."""
    files: dict[str, str] = {}
    for template, target in SKELETON.items():
        text = (TEMPLATES / template).read_text("utf-8")
        text = text.replace("{{HOOK_REPO}}", repo).replace("{{HOOK_REV}}", rev)
        if target.endswith("validate.yml"):
            text = text.replace(f"git+{repo}@", f"git+{_pip_url(repo)}@")
        files[target] = text
    files.update(_shipped_patients())
    for kind, body in json_schemas().items():
        files[f"schemas/{schema_filename(kind)}"] = render_schema(body)
    return dict(sorted(files.items()))


def init(folder: Path, hook_repo: str | None, hook_rev: str | None) -> None:
    """Write a plan repository into ``folder`` (created if needed), or name what is in the
    way and write nothing."""
    if folder.exists() and not folder.is_dir():
        error(f"'{folder}' exists and is not a folder")
        finish(1)
    from ..loader.yaml_source import YAML_SUFFIXES

    if not folder.exists() and folder.suffix.lower() in YAML_SUFFIXES:
        # A plan file is what was meant: a repository folder named like one is a mistake.
        error(
            f"'{folder}' names a YAML file, but physio init makes a plan repository folder "
            "(e.g. physio init my_clinic); it writes a starter plan at plans/first_plan.yaml"
        )
        finish(1)
    repo, rev = hook_source(hook_repo, hook_rev)
    files = plan_repository(repo, rev)
    in_the_way = [rel for rel in files if (folder / rel).exists() or (folder / rel).is_symlink()]
    # A file where a folder of ours must go (e.g. a file named 'plans') is in the way too.
    for rel in files:
        for parent in Path(rel).parents:
            if str(parent) != "." and (folder / parent).exists() and not (folder / parent).is_dir():
                in_the_way.append(str(parent))
    if in_the_way:
        names = sorted(dict.fromkeys(in_the_way))
        error(
            f"{folder} already has {len(names)} of the files physio init writes; nothing was "
            "written. Move them away or choose another folder:"
        )
        for name in names:
            say(f"  {folder / name}")
        finish(1)
    for rel, text in files.items():
        target = folder / rel
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise PhysioError(f"cannot create {target.parent}: {exc.strerror or exc}") from None
        write_text_atomic(target, text)
    n_patients = sum(1 for f in files if f.count("/") == 1 and f.startswith("patients/"))
    n_patterns = sum(1 for f in files if f.startswith("patients/patterns/"))
    say(("created", "green"), f" {folder}: a plan repository of {len(files)} files")
    say("  plans/first_plan.yaml            the starter plan (ability 5, active then resistive)")
    say(f"  patients/                        {n_patients} patient profiles")
    say(f"  patients/patterns/               {n_patterns} daily patterns")
    say("  schemas/                         JSON Schemas, for editor completion")
    say("  .pre-commit-config.yaml          physio validate before every commit")
    say("  .github/workflows/validate.yml   physio validate on every push")
    say("  README.md, .gitignore")
    say(f"next: cd {folder} && physio show plans/first_plan.yaml")
