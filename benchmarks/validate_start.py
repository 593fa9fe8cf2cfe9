"""``physio validate`` on the shipped files against ``python -c "import pydantic, yaml"``.

Each command runs in a fresh process, the two interleaved run by run (a busy spell hits
both alike); the figures are medians of wall time and of CPU time (user + system of the
child), and their ratios. The package's bytecode is compiled first, as an install would.
Run from the repository root: ``python benchmarks/validate_start.py [RUNS]`` (default 11).
"""

from __future__ import annotations

import compileall
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("plans", "patients", "policies", "perception")
COMMANDS = {
    "import pydantic, yaml": [sys.executable, "-c", "import pydantic, yaml"],
    "physio validate": [
        sys.executable,
        "-c",
        "import sys; from physio_dsl.cli import entry; sys.argv[0] = 'physio'; entry()",
        "validate",
        *FOLDERS,
    ],
}


def timed(command: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``command`` (which must succeed)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, cwd=ROOT, env=env, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> None:
    """Print the median wall and CPU time of each command and validate's ratios."""
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 11
    compileall.compile_dir(ROOT / "physio_dsl", quiet=1)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    for command in COMMANDS.values():  # warm the file cache
        timed(command, env)
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in COMMANDS}
    for _ in range(runs):
        for name, command in COMMANDS.items():
            times[name].append(timed(command, env))
    median = {
        name: tuple(statistics.median(t[i] for t in got) for i in (0, 1))
        for name, got in times.items()
    }
    for name, (wall, cpu) in median.items():
        print(f"{name:22s} wall {wall * 1000:6.1f} ms   cpu {cpu * 1000:6.1f} ms")
    (bare_wall, bare_cpu), (wall, cpu) = median.values()
    load = os.getloadavg()[0]
    print(
        f"ratio: wall {wall / bare_wall:.2f}x   cpu {cpu / bare_cpu:.2f}x   "
        f"({runs} interleaved runs each, load {load:.2f} at the end)"
    )


if __name__ == "__main__":
    main()
