"""Compare what is installed in this Python with a lock (``constraints/py*.txt``).

    python .ci/installed.py LOCK            exit 1 when anything installed differs from LOCK
    python .ci/installed.py LOCK --report   print the differences, exit 0 (.ci/latest)
    python .ci/installed.py LOCK --held-back  also list newer releases that pyproject.toml's
                                            upper bounds keep out (asks PyPI via pip)

The project itself (an editable install) is not in the lock and is left out; a local build
label (torch 2.13.0+cpu) matches its public version (2.13.0).
"""

from __future__ import annotations

import importlib.metadata
import re
import subprocess
import sys
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;]+)")
ROOT = Path(__file__).resolve().parent.parent
TOOLS = {"pip", "setuptools", "wheel"}


def lock_pins(path: Path) -> dict[str, Version]:
    out = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        match = PIN.match(line)
        if match:
            out[canonicalize_name(match.group(1))] = Version(match.group(2))
    return out


def installed() -> dict[str, Version]:
    out = {}
    for dist in importlib.metadata.distributions():
        name = dist.metadata["Name"]
        if name:
            out[canonicalize_name(name)] = Version(dist.version)
    return out


def differences(lock: dict[str, Version], have: dict[str, Version], own: str) -> list[str]:
    rows = []
    for name, version in sorted(have.items()):
        if name == own:
            continue
        pinned = lock.get(name)
        if pinned is None and name in TOOLS:
            continue  # the lowest lock leaves the installer to the main lock
        if pinned is None:
            rows.append(f"{name} {version}: not in the lock")
        elif Version(version.public) != pinned:
            rows.append(f"{name}: installed {version}, the lock has {pinned}")
    return rows


def held_back() -> list[str]:
    """Requirements with an upper bound whose newest release on the index it excludes."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    reqs = [Requirement(r) for r in project["dependencies"]]
    for extra in project["optional-dependencies"].values():
        reqs += [Requirement(r) for r in extra]
    rows = []
    for req in reqs:
        if not any(s.operator in ("<", "<=") for s in req.specifier):
            continue
        proc = subprocess.run(
            [sys.executable, "-m", "pip", "index", "versions", req.name],
            capture_output=True,
            text=True,
            timeout=120,
        )
        match = re.search(r"\(([^)]+)\)", proc.stdout)
        if match is None:
            rows.append(f"{req.name}: the index did not say ({proc.stderr.strip()[:80]})")
            continue
        newest = Version(match.group(1))
        if not req.specifier.contains(newest, prereleases=True):
            rows.append(f"{req.name} {newest} is out: pyproject.toml asks {req.specifier}")
    return rows


def main(argv: list[str]) -> int:
    if not argv or argv[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    lock_path = Path(argv[0])
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    rows = differences(lock_pins(lock_path), installed(), canonicalize_name(project["name"]))
    for row in rows:
        print(f"{lock_path.name}: {row}")
    if "--held-back" in argv:
        for row in held_back():
            print(f"upper bound: {row}")
    if rows and "--report" not in argv and "--held-back" not in argv:
        print(f"the install differs from {lock_path} in {len(rows)} package(s)", file=sys.stderr)
        return 1
    if not rows:
        print(f"{lock_path.name}: every installed package is the locked version")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
