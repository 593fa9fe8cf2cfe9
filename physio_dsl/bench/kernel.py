"""Benchmarks measured in one run: the project's kernel against plain baselines, JIT times.

Every throughput is simulated set-steps per second of the random policy on the paper's
session (plan ``paper_uniform_10``, the shipped cohort of 3 patients x 6 patterns), the
best of several repeats after warm-up. The repeats of all measurements are interleaved
round by round, so a slow spell on the machine touches them all alike and the ratios are
stable where absolute numbers are not. The baselines:

- ``plain_numba``: a hand-written numba kernel of the same model
  (:mod:`physio_dsl.bench.plain_numba`), at the same thread counts: like with like.
- ``plain_python_env``: a hand-written pure-Python gymnasium environment
  (:mod:`physio_dsl.bench.plain_env`), what a user would write without the DSL: the
  headline ratio.
- ``correctness_twin``: the project's general pure-Python twin (:mod:`physio_dsl.twins`),
  stepped as a gymnasium environment (:mod:`physio_dsl.bench.twin_env`); it exists to
  check the kernel, not to be fast.

The plain baselines model only the paper's session; for another ``--plan`` only the
project kernel and the twin are measured. Nothing here is a test: it only reports.
"""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["bench_sim", "bench_jit", "run_all", "shipped_plan_path"]

_JIT_PROBE = """
import json, sys, time
import numpy as np
from physio_dsl.compile import compile_model
from physio_dsl.loader import load_plan
from physio_dsl.sim.simulate import cell_indices, simulate_returns
bundle = load_plan(sys.argv[1])
model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
pi, ki = cell_indices(model, 1)
start = time.perf_counter()
simulate_returns(model, "random", pi, ki, seed=0)
print(json.dumps({"first_call_s": time.perf_counter() - start}))
"""

_MIN_ROUNDS = 5
# Episodes per cell of the call that sizes a measurement's repeats. At 200 (3,600
# sessions, 3 ms) a threaded call's fixed cost (starting a thread, handing the GIL over)
# was most of its time: two threads ran it 1.07x as fast as one (1.95x at the repeats'
# size), so the threaded project's repeats came out about half as long as meant, and
# its fixed cost weighed twice as much in its rate as in the plain kernel's.
_SIZING = 2000


def shipped_plan_path() -> Path:
    """plans/paper_uniform_10.yaml of the source tree (the benchmark's session)."""
    here = Path(__file__).resolve().parents[2] / "plans" / "paper_uniform_10.yaml"
    if here.is_file():
        return here
    return Path("plans/paper_uniform_10.yaml")


def _session_facts(bundle: Any) -> tuple[Any, ...]:
    """What the simulated model depends on (names, titles and answers left out)."""
    plan = bundle.plan.model_dump(exclude={"name", "title", "description", "evaluate"})
    patients = sorted(
        (p.tolerance, json.dumps(p.pe.model_dump(), sort_keys=True), p.noise_sd)
        for p in bundle.patients
    )
    patterns = sorted(
        (k.id, json.dumps(k.curve.model_dump(), sort_keys=True)) for k in bundle.patterns
    )
    reward = bundle.reward.model_dump(exclude={"id", "description"})
    return (
        json.dumps(plan, sort_keys=True),
        patients,
        patterns,
        json.dumps(reward, sort_keys=True),
    )


def _is_paper_session(bundle: Any) -> bool:
    """True when ``bundle`` simulates exactly the model the plain baselines hard-code."""
    from ..loader import load_plan

    return _session_facts(bundle) == _session_facts(load_plan(shipped_plan_path()))


def _numba_threads() -> int:
    import numba

    config: Any = numba.config
    return int(config.NUMBA_NUM_THREADS)


def _set_threads(n: int) -> None:
    import numba

    numba.set_num_threads(n)


def _episodes_for(rate: float, seconds: float, n_cells: int, n_sets: int) -> int:
    """Episodes per cell so that one repeat takes about ``seconds`` at ``rate`` set-steps/s."""
    return max(1, int(rate * seconds / n_sets / n_cells))


def bench_sim(plan: Path, seconds: float = 1.5) -> dict[str, float]:
    """Set-steps per second of the project kernel and the baselines, and their ratios.

    About ``seconds`` of repeats per measurement, at least three each; the best counts.
    """
    from ..compile import compile_model
    from ..loader import load_plan
    from ..sim.simulate import cell_indices, simulate_returns
    from .twin_env import ReferenceSessionEnv

    bundle = load_plan(plan)
    model = compile_model(bundle.plan, bundle.patients, bundle.patterns, bundle.reward)
    n_sets = bundle.plan.n_sets
    n_cells = len(model.patient_ids) * len(model.pattern_ids)
    all_cores = _numba_threads()
    per_repeat = seconds / 10
    paper = _is_paper_session(bundle)

    def project(threads: int) -> Callable[[], float]:
        pi, ki = cell_indices(model, 1)
        simulate_returns(model, "random", pi, ki)  # JIT warm-up (or cache load)
        _set_threads(threads)
        start = time.perf_counter()
        simulate_returns(model, "random", *cell_indices(model, _SIZING), seed=1)
        rate = _SIZING * n_cells * n_sets / (time.perf_counter() - start)
        pi, ki = cell_indices(model, _episodes_for(rate, per_repeat, n_cells, n_sets))

        def run() -> float:
            _set_threads(threads)
            start = time.perf_counter()
            simulate_returns(model, "random", pi, ki, seed=1)
            return pi.shape[0] * n_sets / (time.perf_counter() - start)

        return run

    def plain_numba(threads: int) -> Callable[[], float]:
        from . import plain_numba as pn

        pi0, ki0 = cell_indices(model, 1)
        tolerance = {p.id: p.tolerance for p in bundle.patients}
        tol = [pn.TOLERANCES.index(tolerance[p]) for p in model.patient_ids]
        pat = [pn.PATTERNS.index(k) for k in model.pattern_ids]
        p_of = np.array(tol, dtype=np.int64)[pi0]
        k_of = np.array(pat, dtype=np.int64)[ki0]
        pn.simulate_returns(p_of, k_of, 0)  # JIT warm-up (or cache load)
        _set_threads(threads)
        start = time.perf_counter()
        pn.simulate_returns(np.repeat(p_of, _SIZING), np.repeat(k_of, _SIZING), 1)
        rate = _SIZING * n_cells * n_sets / (time.perf_counter() - start)
        reps = _episodes_for(rate, per_repeat, n_cells, n_sets)
        pp, kk = np.repeat(p_of, reps), np.repeat(k_of, reps)

        def run() -> float:
            _set_threads(threads)
            start = time.perf_counter()
            pn.simulate_returns(pp, kk, 1)
            return pp.shape[0] * n_sets / (time.perf_counter() - start)

        return run

    def python_env(env: Any, n_actions: int) -> Callable[[], float]:
        env.reset(seed=1)
        rand = random.Random(1).random

        def episodes(k: int) -> float:
            steps = 0
            start = time.perf_counter()
            for _ in range(k):
                env.reset()
                done = False
                while not done:
                    _, _, done, _, _ = env.step(int(n_actions * rand()))
                    steps += 1
            return steps / (time.perf_counter() - start)

        k = max(1, int(episodes(20) * per_repeat / n_sets))
        return lambda: episodes(k)

    runs: dict[str, Callable[[], float]] = {
        "project_1_thread": project(1),
        "project_all_cores": project(all_cores),
    }
    if paper:
        from .plain_env import PlainPhysioEnv

        runs["plain_numba_1_thread"] = plain_numba(1)
        runs["plain_numba_all_cores"] = plain_numba(all_cores)
        runs["plain_python_env"] = python_env(PlainPhysioEnv(), 15)
    twin = ReferenceSessionEnv(
        bundle.plan, list(bundle.patients), list(bundle.patterns), bundle.reward
    )
    runs["correctness_twin"] = python_env(twin, len(twin.grid))
    best = dict.fromkeys(runs, 0.0)
    deadline = time.perf_counter() + seconds * len(runs)
    rounds = 0
    try:
        while rounds < _MIN_ROUNDS or time.perf_counter() < deadline:
            for name, run in runs.items():
                best[name] = max(best[name], run())
            rounds += 1
    finally:
        _set_threads(all_cores)
    out = {f"{name}_steps_per_s": rate for name, rate in best.items()}
    if paper:
        out["ratio_vs_plain_python_env"] = best["project_all_cores"] / best["plain_python_env"]
        out["ratio_vs_plain_python_env_1_thread"] = (
            best["project_1_thread"] / best["plain_python_env"]
        )
        out["ratio_vs_plain_numba_1_thread"] = (
            best["project_1_thread"] / best["plain_numba_1_thread"]
        )
        out["ratio_vs_plain_numba_all_cores"] = (
            best["project_all_cores"] / best["plain_numba_all_cores"]
        )
    out["ratio_vs_correctness_twin"] = best["project_all_cores"] / best["correctness_twin"]
    out["threads"] = float(all_cores)
    out["rounds"] = float(rounds)
    if hasattr(os, "getloadavg"):
        # Runnable processes on the machine: above ``threads``, others competed for the cores.
        out["load_average_1_min"] = os.getloadavg()[0]
    return out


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
        from .policy_paths import bench_policy_paths, bench_ppo_training
        from .training import bench_train

        figures["train"] = bench_train()
        figures["policy_paths"] = bench_policy_paths()
        figures["ppo_training"] = bench_ppo_training()
    return figures
