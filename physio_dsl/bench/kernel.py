"""Benchmarks measured in one run: kernel vs pure-Python twin, and JIT compile times.

Ratios are computed from figures measured seconds apart on the same machine, so they are
meaningful where absolute numbers are not. Nothing here is a test: it only reports.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["bench_sim", "bench_jit", "shipped_plan_path"]

_JIT_PROBE = """
import json, sys, time
import numpy as np
from ..compile import compile_model
from ..loader import load_plan
from ..sim.simulate import cell_indices, simulate_returns
bundle = load_plan(sys.argv[1])
model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
pi, ki = cell_indices(model, 1)
start = time.perf_counter()
simulate_returns(model, "random", pi, ki, seed=0)
print(json.dumps({"first_call_s": time.perf_counter() - start}))
"""


def shipped_plan_path() -> Path:
    """plans/paper_uniform_10.yaml of the source tree (the benchmark's session)."""
    here = Path(__file__).resolve().parent.parent / "plans" / "paper_uniform_10.yaml"
    if here.is_file():
        return here
    return Path("plans/paper_uniform_10.yaml")


def bench_sim(plan: Path, seconds: float = 1.5) -> dict[str, float]:
    """Set-steps per second of the numba kernel (all cores) and of the pure-Python twin."""
    from ..compile import compile_model
    from ..loader import load_plan
    from ..sim.simulate import simulate_returns
    from ..twins.reference import ReferenceSessionEnv

    bundle = load_plan(plan)
    model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
    n_cells = len(model.patient_ids) * len(model.pattern_ids)
    n = 200_000
    idx = np.arange(n)
    patients = idx % len(model.patient_ids)
    patterns = (idx // len(model.patient_ids)) % len(model.pattern_ids)
    simulate_returns(model, "random", patients[:n_cells], patterns[:n_cells])  # JIT warm-up
    best = 0.0
    deadline = time.perf_counter() + seconds
    while True:
        start = time.perf_counter()
        simulate_returns(model, "random", patients, patterns, seed=1)
        elapsed = time.perf_counter() - start
        best = max(best, n * model.session.n_sets / elapsed)
        if time.perf_counter() > deadline:
            break
    env = ReferenceSessionEnv(
        bundle.plan, list(bundle.patients), list(bundle.patterns), bundle.reward
    )
    env.reset(seed=1)
    env.action_space.seed(1)
    steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(180):
            _, _, done, _, _ = env.step(int(env.action_space.sample()))
            steps += 1
            if done:
                env.reset()
    twin = steps / (time.perf_counter() - start)
    return {
        "kernel_steps_per_s": best,
        "python_twin_steps_per_s": twin,
        "ratio": best / twin,
        "threads": float(_numba_threads()),
    }


def _numba_threads() -> int:
    import numba

    return int(numba.get_num_threads())


def bench_jit(plan: Path) -> dict[str, float]:
    """Seconds to the first simulation in a fresh process: cold cache, then warm cache."""
    with tempfile.TemporaryDirectory(prefix="physio-jit-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        times = []
        for _ in range(2):
            done = subprocess.run(
                [sys.executable, "-c", _JIT_PROBE, str(plan)],
                capture_output=True,
                text=True,
                env=env,
                check=False,
                timeout=600,
            )
            if done.returncode != 0:
                raise RuntimeError(f"JIT probe failed: {done.stderr.strip()[-500:]}")
            times.append(float(json.loads(done.stdout.strip().splitlines()[-1])["first_call_s"]))
    return {"cold_s": times[0], "cached_s": times[1]}


def run_all(plan: Path, seconds: float = 1.5, train: bool = True) -> dict[str, Any]:
    """Every benchmark section (``train`` needs the PPO extra: torch, stable-baselines3)."""
    figures: dict[str, Any] = {"sim": bench_sim(plan, seconds), "jit": bench_jit(plan)}
    if train:
        from .training import bench_train

        figures["train"] = bench_train()
    return figures
