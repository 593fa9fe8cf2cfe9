"""Run simulated sessions with a policy and turn the kernel's arrays into records.

This is the facade over :mod:`physio_dsl.kernels`: it owns shapes, seeds and the mapping
from policy names to kernel codes.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import partial
from typing import Any

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import NO_HYPOTHESES, HypothesisArrays
from ..compile.tables import KERNEL_POLICIES
from ..errors import PhysioError
from ..kernels.buffers import Cells, SetLog
from .kernel_inputs import NO_TABLE, cells, kernel_model, policy_code
from .records import SimulationResult, action_string, record_arrays, records_to_jsonl

__all__ = [
    "KERNEL_POLICIES",
    "SimulationResult",
    "simulate",
    "cell_indices",
    "action_string",
    "records_to_jsonl",
    "simulate_policy",
    "simulate_returns",
    "evaluation_path",
]

_MIN_CHUNK = 256  # episodes: below this a thread costs more than it saves
_SEPARATION = 128  # bytes between two threads' scratch rows: a cache line pair (prefetch)


def cell_indices(
    model: CompiledModel,
    episodes_per_cell: int,
    patients: list[int] | None = None,
    patterns: list[int] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(patient, pattern) index of every episode: ``episodes_per_cell`` for each pair."""
    ps = patients if patients is not None else list(range(len(model.patient_ids)))
    ks = patterns if patterns is not None else list(range(len(model.pattern_ids)))
    pi = np.repeat(np.array([p for p in ps for _ in ks], dtype=np.int64), episodes_per_cell)
    ki = np.repeat(np.array([k for _ in ps for k in ks], dtype=np.int64), episodes_per_cell)
    return pi, ki


def _play(
    model: CompiledModel,
    code: int,
    q_table: np.ndarray | None,
    batch: Cells,
    log: SetLog | None,
    hypotheses: HypothesisArrays | None = None,
) -> np.ndarray:
    """Run every episode of ``batch`` on the compiled kernels, split over threads.

    ``log`` None keeps rewards only (each thread reuses a one-row scratch log);
    ``hypotheses`` are the belief policy's (its module plans with them).
    """
    import numba

    kernels = model.kernels(code)
    args = (
        kernel_model(model),
        code,
        q_table if q_table is not None else NO_TABLE,
        hypotheses if hypotheses is not None else NO_HYPOTHESES,
        batch,
    )
    n = int(batch.patient.shape[0])
    returns = np.zeros(n, dtype=np.float64)
    threads = max(1, min(int(numba.get_num_threads()), n // _MIN_CHUNK))
    if threads == 1:
        spare = None if log is not None else record_arrays(model, 1)
        kernels.play_episodes(*args, log, spare, 0, n, returns)
        return returns
    # The kernel releases the GIL: plain threads run the chunks in parallel, and every
    # episode seeds itself, so the split does not change a single number.
    bounds = np.linspace(0, n, threads + 1).astype(int)
    spares = _scratch_rows(model, threads) if log is None else [None] * threads

    def run(i: int) -> None:
        kernels.play_episodes(*args, log, spares[i], bounds[i], bounds[i + 1], returns)

    # The other chunks start first; this thread plays the first one meanwhile.
    with ThreadPoolExecutor(max_workers=threads - 1) as pool:
        others = [pool.submit(run, i) for i in range(1, threads)]
        run(0)
        for other in others:
            other.result()
    return returns


def _scratch_rows(model: CompiledModel, threads: int) -> list[SetLog]:
    """One-row scratch logs for ``threads`` threads (rewards only), rows of one log with
    unused rows around each, so that no two threads' rows (written every set) share a
    cache line: their small arrays, allocated one by one, could sit side by side."""
    gap = -(-_SEPARATION // (8 * int(model.session.n_sets)))  # rows of the narrowest column
    block = record_arrays(model, gap + threads * (gap + 1) + gap)  # unused rows at both ends
    rows = [gap + i * (gap + 1) for i in range(threads)]
    return [SetLog(*(column[r : r + 1] for column in block)) for r in rows]


def simulate(
    model: CompiledModel,
    policy: str,
    patient_idx: np.ndarray,
    pattern_idx: np.ndarray,
    seed: int = 0,
    noise_sd: float | None = None,
    q_table: np.ndarray | None = None,
    episode_offset: int = 0,
    capacity: np.ndarray | None = None,
    carried_pe: np.ndarray | None = None,
    hypotheses: HypothesisArrays | None = None,
) -> SimulationResult:
    """Simulate one session per entry of ``patient_idx``/``pattern_idx`` with full records.

    ``policy`` is a built-in name, ``"table"`` with a Q-table of shape [states, actions],
    or ``"belief"`` with its ``hypotheses``; ``capacity`` scales each session's capacity
    and ``carried_pe`` is the mean PE heard in each patient's last session (a course's
    sessions; None: 1.0 and NaN).
    """
    code = policy_code(policy, q_table, model, hypotheses)
    play = partial(_play, model, code, q_table, hypotheses=hypotheses)
    batch = cells(patient_idx, pattern_idx, seed, episode_offset, noise_sd, capacity, carried_pe)
    return _simulated(model, policy, batch, noise_sd, play)


def simulate_returns(
    model: CompiledModel,
    policy: str,
    patient_idx: np.ndarray,
    pattern_idx: np.ndarray,
    seed: int = 0,
    noise_sd: float | None = None,
    q_table: np.ndarray | None = None,
) -> np.ndarray:
    """Episode rewards only (fast path for evaluation and benchmarks)."""
    code = policy_code(policy, q_table, model)
    return _play(model, code, q_table, cells(patient_idx, pattern_idx, seed, 0, noise_sd), None)


def evaluation_path(policy: Any, model: CompiledModel | None = None) -> str:
    """How :func:`simulate_policy` plays ``policy`` (on ``model``): ``kernel`` (the kernels
    run it), ``batch`` (the kernels play set by set, it acts on every session's state at
    once) or ``stepped`` (one :class:`~physio_dsl.sim.session.SessionCore` per session;
    also for a model that explores, whose draws are made where a stepped session decides)."""
    if policy.kernel_name is not None:
        return "kernel"
    if getattr(policy, "act_states", None) is None or (model is not None and model.explore > 0):
        return "stepped"
    return "batch"


def _play_sets(
    model: CompiledModel,
    act_states: Callable[[np.ndarray], Any],
    batch: Cells,
    log: SetLog,
) -> np.ndarray:
    """Play every session of ``batch`` set by set: the kernels play set k of all of them,
    ``act_states`` picks the actions of set k+1 from all their state codes in one call."""
    kernels = model.kernels()
    km = kernel_model(model)
    n = int(batch.patient.shape[0])
    n_actions = int(model.actions.shape[0])
    streams = np.zeros((n, 3), dtype=np.uint64)
    last_pe = np.full(n, np.nan)
    returns = np.zeros(n, dtype=np.float64)
    states = np.zeros(n, dtype=np.int64)
    episodes = np.arange(batch.offset, batch.offset + n, dtype=np.uint64)
    kernels.batch_begin(km, batch, episodes, log, streams, 0, n)
    for s in range(int(model.session.n_sets)):
        kernels.batch_states(km, batch, s, log, last_pe, 0, n, states)
        chosen = np.ascontiguousarray(np.asarray(act_states(states)).reshape(-1), dtype=np.int64)
        if chosen.shape != (n,) or (n and (chosen.min() < 0 or chosen.max() >= n_actions)):
            raise PhysioError(f"a policy gave actions outside 0..{n_actions - 1} for {n} sessions")
        kernels.batch_play(km, batch, s, chosen, log, streams, last_pe, returns, 0, n)
    return returns


def simulate_policy(
    model: CompiledModel,
    policy: Any,
    patient_idx: np.ndarray,
    pattern_idx: np.ndarray,
    seed: int = 0,
    noise_sd: float | None = None,
    episode_offset: int = 0,
    capacity: np.ndarray | None = None,
    carried_pe: np.ndarray | None = None,
) -> SimulationResult:
    """Simulate with any :class:`physio_dsl.agents.policies.Policy`.

    Policies the kernel runs (``kernel_name``: built-ins, tabular, belief) take the
    parallel batch path with what :meth:`kernel_inputs` gives it; a policy that acts on a
    batch of state codes (``act_states``: a neural network, one forward pass per set) is
    played set by set in batch by the kernels; any other is stepped set by set through
    :class:`physio_dsl.sim.session.SessionCore`. All three run the same model functions,
    so they give identical patients for the same seed.
    """
    play: Callable[[Cells, SetLog], np.ndarray]
    if policy.kernel_name is not None:
        q_table, hypotheses = policy.kernel_inputs(model)
        code = policy_code(policy.kernel_name, q_table, model, hypotheses)
        play = partial(_play, model, code, q_table, hypotheses=hypotheses)
    elif evaluation_path(policy, model) == "batch":
        play = partial(_play_sets, model, policy.act_states)
    else:
        play = partial(_step_sessions, model, policy)
    # "table" is the kernel's name of a learned policy: the records keep the policy's own.
    batch = cells(patient_idx, pattern_idx, seed, episode_offset, noise_sd, capacity, carried_pe)
    return _simulated(model, policy.name, batch, noise_sd, play)


def _simulated(
    model: CompiledModel,
    policy: str,
    batch: Cells,
    noise_sd: float | None,
    play: Callable[[Cells, SetLog], np.ndarray],
) -> SimulationResult:
    """The sessions of ``batch`` as ``play`` plays them into a fresh record log, with the
    policy's name and the noise asked for (None: each patient's own)."""
    log = record_arrays(model, int(batch.patient.shape[0]))
    returns = play(batch, log)
    return SimulationResult(
        model, policy, int(batch.seed), noise_sd, batch.patient, batch.pattern, log, returns
    )


def _step_sessions(model: CompiledModel, policy: Any, batch: Cells, arrays: SetLog) -> np.ndarray:
    """Step one :class:`~physio_dsl.sim.session.SessionCore` per session of ``batch`` with
    ``policy.act`` into ``arrays``; return the sessions' rewards."""
    from .session import SessionCore

    n = int(batch.patient.shape[0])
    s = model.session.n_sets
    noise_sd = None if batch.noise_sd < 0 else batch.noise_sd  # < 0: each patient's own
    cores = [
        SessionCore(
            model,
            int(batch.patient[e]),
            int(batch.pattern[e]),
            int(batch.seed),
            batch.offset + e,
            noise_sd,
            capacity=float(batch.capacity[e]),
            carried_pe=float(batch.carried_pe[e]),
        )
        for e in range(n)
    ]
    reset = getattr(policy, "reset", None)
    if reset is not None:
        for core in cores:
            reset(core)
    # Every session in lockstep, so a policy that acts on many cores at once
    # (``act_batch``) gets them all per set; the reward sum runs in the kernel's order.
    act_batch = getattr(policy, "act_batch", None)
    returns = np.zeros(n, dtype=np.float64)
    for _ in range(s):
        chosen = act_batch(cores) if act_batch is not None else [policy.act(c) for c in cores]
        for e, core in enumerate(cores):
            a = int(chosen[e])
            if model.explore > 0.0:  # the plan's exploration, as the batch kernel's
                a = core.explore(a)[0]
            returns[e] += core.step(a).reward
    # Each core's log holds its session's rows in the batch record columns.
    for e, core in enumerate(cores):
        for batch_rows, rows in zip(arrays, core.log, strict=True):
            batch_rows[e] = rows
    return returns
