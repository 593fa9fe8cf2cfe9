"""Wall time and peak memory of ``physio eval --sessions N`` from 10^4 to 10^7 sessions.

Each size runs in a fresh ``physio`` process (so its peak memory is its own), with the
heuristic policy on the paper's plan, summary only (no per-set logs), on the local backend
and on Ray (a local Ray instance started for each run, or the cluster in RAY_ADDRESS).
Prints a Markdown table; docs/scaling.md holds the one measured on the 2-core machine.

    python benchmarks/cohort_scaling.py                 # 10^4 .. 10^7, local and ray
    python benchmarks/cohort_scaling.py --max 1000000 --backends local
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "plans" / "paper_uniform_10.yaml"


def measure(sessions: int, backend: str, policy: str) -> dict[str, float]:
    """One ``physio eval --sessions`` run: wall time of the process and its figures."""
    cmd = [
        sys.executable,
        "-m",
        "physio_dsl",
        "eval",
        str(PLAN),
        "--policy",
        policy,
        "--sessions",
        str(sessions),
        "--backend",
        backend,
        "--json",
    ]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=ROOT)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr[-2000:]}")
    data = json.loads(done.stdout)
    return {
        "wall": wall,
        "simulate": float(data["seconds"]),
        "driver_mb": float(data["peak_rss_mb"]["driver"]),
        "worker_mb": float(data["peak_rss_mb"]["worker"]),
        "reward": float(data["mean_episode_reward"]),
    }


def main() -> None:
    """Measure every size on every backend and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max", type=int, default=10_000_000, help="Largest cohort.")
    parser.add_argument("--backends", default="local,ray", help="Comma-separated backends.")
    parser.add_argument("--policy", default="heuristic", help="Policy evaluated.")
    args = parser.parse_args()
    sizes = [n for n in (10_000, 100_000, 1_000_000, 10_000_000) if n <= args.max]
    print(f"physio eval --sessions N --policy {args.policy}, {os.cpu_count()} cores, summary only")
    print()
    print(
        "| sessions | backend | wall time (s) | simulating (s) | sessions/s | peak memory, "
        "driver (MiB) | peak memory, largest worker (MiB) | mean episode reward |"
    )
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for n in sizes:
        for backend in args.backends.split(","):
            m = measure(n, backend, args.policy)
            worker = "-" if backend == "local" else f"{m['worker_mb']:.0f}"
            print(
                f"| {n:,} | {backend} | {m['wall']:.1f} | {m['simulate']:.1f} | "
                f"{n / m['simulate']:,.0f} | {m['driver_mb']:.0f} | {worker} | {m['reward']:.4f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
