"""``physio validate`` on the shipped files against ``python -c "import pydantic, yaml"``.

Each command runs in a fresh process, the two interleaved run by run (a busy spell hits
both alike); the figures are medians of wall time and of CPU time (user + system of the
child), and their ratios, then each command's fastest run and that ratio. The package's
bytecode is compiled first, as an install would.
Run from the repository root: ``python benchmarks/validate_start.py [RUNS] [--floors]
[--instructions]`` (11 runs by default); ``--floors`` also times pydantic's own start (one
model made and used) and the schema with the nine document kinds' validators built, reading
no file. ``--instructions`` counts instead the instructions each command executes, once
under valgrind's callgrind: a measure that a busy or shared machine does not disturb.
"""

from __future__ import annotations

import compileall
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("plans", "patients", "policies", "perception")
# What validate runs under (cli._validate_lean and cli.entry): no plugin search and a
# stand-in plugin loader that finds none, no field help (a stand-in help module that finds
# none), no collector, and no interpreter teardown at the end.
LEAN = (
    "import gc, os, sys, types; gc.disable(); os.environ['PYDANTIC_DISABLE_PLUGINS'] = '__all__'\n"
    "loader = types.ModuleType('pydantic.plugin._loader'); loader.get_plugins = lambda: ()\n"
    "sys.modules[loader.__name__] = loader\n"
    "help = types.ModuleType('physio_dsl.schema.field_help'); help.Docstrings = dict\n"
    "help.module_docstrings = lambda module, path: {}; sys.modules[help.__name__] = help\n"
)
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
# Floors, for the breakdown: one pydantic model made and used (pydantic's own start), and
# the schema imported with the nine document kinds' validators built, reading no file.
FLOORS = {
    "one pydantic model": [
        sys.executable,
        "-c",
        LEAN + "import pydantic, yaml\nfrom pydantic import BaseModel, Field\n"
        "class M(BaseModel):\n    x: int = Field(ge=0)\nM(x=1)\nos._exit(0)",
    ],
    "schema, kinds built": [
        sys.executable,
        "-c",
        LEAN + "import yaml\nfrom physio_dsl.schema import DOCUMENT_KINDS\n"
        "for model in DOCUMENT_KINDS.values():\n    model.model_rebuild()\nos._exit(0)",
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


def instructions(command: list[str], env: dict[str, str]) -> int:
    """The instructions one run of ``command`` executes, counted by callgrind."""
    counted = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *command],
        cwd=ROOT,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    return int(re.findall(r"Collected : (\d+)", counted.stderr)[-1])


def main() -> None:
    """Print the median wall and CPU time of each command and validate's ratios."""
    args = sys.argv[1:]
    floors = "--floors" in args
    counts = [a for a in args if a not in ("--floors", "--instructions")]
    runs = int(counts[0]) if counts else 11
    compileall.compile_dir(ROOT / "physio_dsl", quiet=1)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    commands = {**COMMANDS, **(FLOORS if floors else {})}
    if "--instructions" in args:
        if shutil.which("valgrind") is None:
            sys.exit("--instructions needs valgrind (apt-get install valgrind)")
        counted = {name: instructions(command, env) for name, command in commands.items()}
        for name, n in counted.items():
            ratio = n / counted["import pydantic, yaml"]
            print(f"{name:22s} {n / 1e6:8.1f} M instructions   ratio {ratio:.2f}x")
        return
    for command in commands.values():  # warm the file cache
        timed(command, env)
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for _ in range(runs):
        for name, command in commands.items():
            times[name].append(timed(command, env))
    median = {
        name: tuple(statistics.median(t[i] for t in got) for i in (0, 1))
        for name, got in times.items()
    }
    bare_wall, bare_cpu = median["import pydantic, yaml"]
    for name, (wall, cpu) in median.items():
        print(
            f"{name:22s} wall {wall * 1000:6.1f} ms   cpu {cpu * 1000:6.1f} ms   "
            f"ratio: wall {wall / bare_wall:.2f}x   cpu {cpu / bare_cpu:.2f}x"
        )
    # The fastest run of each: what a quiet machine gives (a busy spell only adds time;
    # timeit's advice), steadier than the medians where the machine is shared.
    fastest = {name: min(wall for wall, _ in got) for name, got in times.items()}
    bare_fastest = fastest["import pydantic, yaml"]
    for name, wall in fastest.items():
        print(f"{name:22s} fastest {wall * 1000:6.1f} ms   ratio {wall / bare_fastest:.2f}x")
    load = os.getloadavg()[0]
    print(f"({runs} interleaved runs each, load {load:.2f} at the end)")


if __name__ == "__main__":
    main()
