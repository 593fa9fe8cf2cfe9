"""The batch kernel and the pure-Python twin on the same random case, policy by policy."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from physio_dsl.compile import compile_model
from physio_dsl.sim.simulate import cell_indices, simulate
from physio_dsl.twins import reference

POLICIES = ["fixed", "random", "heuristic", "oracle", "table"]


def compile_case(case: dict[str, Any], perception: Any = None) -> Any:
    """The compiled model of a random case (``tests.randomized.random_case``)."""
    return compile_model(
        case["plan"],
        case["patients"],
        case["patterns"],
        case["reward"],
        state=case["state"],
        actions=case["actions"],
        perception=perception,
    )


def kernel_and_twin(
    case: dict[str, Any],
    model: Any,
    seed: int,
    per_cell: int,
    perception: Any = None,
    *,
    state: Any = None,
    capacity: np.ndarray | None = None,
    carried_pe: np.ndarray | None = None,
) -> Iterator[tuple[str, int, Any, list[dict[str, Any]]]]:
    """(policy, episode, the kernel's result, the twin's records of that episode) for every
    kernel policy (the table policy on a random Q-table seeded by ``seed``, with about 40%
    of its states never visited: NaN rows, where the heuristic rule is followed).

    ``state`` overrides the case's state spec (``model`` must be compiled with it);
    ``capacity`` and ``carried_pe`` give each session a course's capacity scale and the
    last session's mean PE (NaN: none)."""
    rng = np.random.default_rng(seed)
    q_table = rng.normal(size=(model.state.n_states, model.actions.shape[0]))
    q_table[rng.random(model.state.n_states) < 0.4] = np.nan
    pi, ki = cell_indices(model, per_cell)
    n = len(pi)
    scale = np.ones(n) if capacity is None else capacity
    carried = np.full(n, np.nan) if carried_pe is None else carried_pe
    for policy in POLICIES:
        table = q_table if policy == "table" else None
        result = simulate(
            model, policy, pi, ki, seed=seed, q_table=table, capacity=scale, carried_pe=carried
        )
        for e in range(n):
            twin = reference.run_session(
                case["plan"],
                case["patients"][pi[e]],
                case["patterns"][ki[e]],
                case["reward"],
                policy,
                seed,
                e,
                state=case["state"] if state is None else state,
                actions=case["actions"],
                q_table=table,
                perception=perception,
                capacity=float(scale[e]),
                carried_pe=None if np.isnan(carried[e]) else float(carried[e]),
            )
            yield policy, e, result, twin
