"""Offline learning: a Q-table from logged transitions, pessimistic where data is thin.

``physio train CONFIG --from-logs LOGS`` learns the config's declared state and actions
from the logged sessions alone (no simulator): finite-horizon backups over the logged
(state, action, reward, next state) transitions, each (state, action) value lowered by
``penalty / sqrt(visits)`` (a count-based pessimism: an action seen once is trusted less
than one seen a hundred times, and one never logged is never chosen). The table is saved
only when off-policy evaluation says its lower confidence bound is not below the behaviour
policy's (``--force`` saves it anyway); the table learns from every other logged session
and is judged on the rest, never on the sessions it learned from.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from ..agents.artifacts import FORMAT, Q_TABLE_FILE, trained_on, write_artifact
from ..agents.store import policy_folder
from ..agents.tabular import TablePolicy
from ..agents.training import package_versions
from ..compile.training import build_problem
from ..errors import PhysioError, note
from .evaluate import Estimate, NoOverlap, estimate, prepare, replay
from .logs import LoggedSessions, read_logged_sessions
from .rewards import plan_rewards

__all__ = [
    "pessimistic_q",
    "OfflineOutcome",
    "learn_table",
    "train_from_logs",
    "behaviour_value",
    "split_sessions",
]

# A (state, action) never logged: lower than any value, but finite (a saved table is).
NEVER = -1e9


@njit(cache=True, error_model="numpy")
def pessimistic_q(
    x: np.ndarray, a: np.ndarray, r: np.ndarray, n_states: int, n_actions: int, penalty: float
) -> tuple[np.ndarray, np.ndarray]:
    """(Q-table [states, actions], visits) from logged sessions' states ``x``, actions
    ``a`` and rewards ``r`` ([sessions, sets]).

    One backup per set of the session, from the last: the mean of reward plus the next
    state's best value over the transitions of each (state, action), minus ``penalty``
    over the square root of their count; a pair never logged is :data:`NEVER`. With the
    set in the state (every shipped state has it) this is exact dynamic programming on
    the logged transitions; without it the sweeps share one table.
    """
    n, n_sets = r.shape
    visits = np.zeros((n_states, n_actions))
    for i in range(n):
        for t in range(n_sets):
            visits[x[i, t], a[i, t]] += 1.0
    q = np.full((n_states, n_actions), NEVER)
    sums = np.zeros((n_states, n_actions))
    for _ in range(n_sets):
        sums[:, :] = 0.0
        for i in range(n):
            for t in range(n_sets):
                target = r[i, t]
                if t + 1 < n_sets:
                    nxt = x[i, t + 1]
                    best = q[nxt, 0]
                    for c in range(1, n_actions):
                        best = max(best, q[nxt, c])
                    target += best
                sums[x[i, t], a[i, t]] += target
        for k in range(n_states):
            for c in range(n_actions):
                if visits[k, c] > 0.0:
                    q[k, c] = sums[k, c] / visits[k, c] - penalty / np.sqrt(visits[k, c])
    return q, visits


@dataclass(frozen=True)
class OfflineOutcome:
    """A table learned from logs, the gate's verdict, and where it was saved (if it was)."""

    policy: TablePolicy
    learned: Estimate
    behaviour: tuple[float, float, float]  # (value, ci_low, ci_high) of the logged policy
    passed: bool
    path: Path | None
    meta: dict[str, Any]


def behaviour_value(
    logs: LoggedSessions, level: float = 0.9, resamples: int = 200, seed: int = 0
) -> tuple[float, float, float]:
    """(mean return, bootstrap interval) of the policy that played the logs: its own value."""
    returns = logs.returns()
    rng = np.random.default_rng(seed)
    n = returns.shape[0]
    draws = [returns[rng.integers(0, n, size=n)].mean() for _ in range(resamples)]
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(np.array(draws), [tail, 1.0 - tail])
    return float(returns.mean()), float(low), float(high)


def learn_table(
    model: Any, logs: LoggedSessions, penalty: float, name: str, seed: int = 0
) -> tuple[TablePolicy, np.ndarray]:
    """The pessimistic table of ``model``'s declared state learned from ``logs``, and the
    per-state visit counts (states never logged follow the heuristic rule)."""
    if not logs.has_reward:
        raise PhysioError(
            "offline learning needs every set's reward: "
            + (logs.reward_note or "these logs record none")
        )
    if (logs.action < 0).any():
        raise PhysioError("some logged sets were typed in by a person (action_index -1)")
    probe = TablePolicy(name, np.zeros((model.state.n_states, model.actions.shape[0])))
    states = replay(model, probe, logs, seed)[1]
    q, visits = pessimistic_q(
        np.ascontiguousarray(states),
        np.ascontiguousarray(logs.action),
        np.ascontiguousarray(logs.reward),
        int(model.state.n_states),
        int(model.actions.shape[0]),
        float(penalty),
    )
    state_visits = visits.sum(axis=1).astype(np.int64)
    return TablePolicy(name, q, state_visits > 0), state_visits


def split_sessions(logs: LoggedSessions) -> tuple[LoggedSessions, LoggedSessions]:
    """(every other session from the first, the rest): the half a table learns from and
    the half the gate judges it on (judged on its own data, a table looks better than it
    is: it picked what those sessions happened to reward)."""

    everyone = np.arange(logs.n_sessions)
    return logs.subset(everyone[0::2]), logs.subset(everyone[1::2])


def _gate_method(logs: LoggedSessions) -> str:
    return "dr" if logs.has_propensity else "fqe"


def train_from_logs(
    config: Path,
    logs_paths: list[Path],
    plan: Path | None = None,
    out: Path | None = None,
    penalty: float = 1.0,
    force: bool = False,
    seed: int = 0,
    command: list[str] | None = None,
    log: Callable[[str], None] = note,
) -> OfflineOutcome:
    """Learn ``config``'s table from the logged sessions and save it if the gate passes.

    The gate: the learned table's lower confidence bound (doubly robust where the logs
    record propensities, else fitted Q evaluation) must not be below the behaviour
    policy's; where ope cannot estimate the table at all (no overlap), it does not pass.
    """
    problem = build_problem(config, plan)
    model = problem.model
    cfg = problem.config
    read = read_logged_sessions(
        logs_paths,
        int(model.session.n_sets),
        problem.plan.plan.goal_per_set(),
        str(problem.plan_path),
    )
    logs = plan_rewards(problem.plan, read, problem.reward)
    if logs.n_sessions == 0:
        raise PhysioError(f"no complete session of {model.session.n_sets} sets in the logs")
    name = f"{cfg.name}_offline"
    if logs.n_sessions < 2:
        raise PhysioError("offline learning needs at least two logged sessions")
    learning, judging = split_sessions(logs)
    policy, state_visits = learn_table(model, learning, penalty, name, seed)
    method = _gate_method(logs)
    assert policy.q_table is not None
    behaviour = behaviour_value(judging, seed=seed)
    actions = replay(model, policy, judging, seed)[0]
    refusal = ""
    try:
        learned = estimate(method, prepare(name, judging, actions, int(model.actions.shape[0])))
    except NoOverlap as exc:
        refusal = str(exc)
        learned = Estimate(name, method, np.nan, np.nan, np.nan, logs.n_sessions, 0.0)
    passed = not refusal and learned.ci_low >= behaviour[1]
    verdict = (
        f"{method} refused ({refusal})"
        if refusal
        else f"{method} {learned.estimate:.3f} [{learned.ci_low:.3f}, {learned.ci_high:.3f}]"
    )
    log(
        f"{name}: learned from {learning.n_sessions} logged session(s), penalty {penalty}, "
        f"judged on the other {judging.n_sessions}: "
        f"{verdict} vs the logged policy's {behaviour[0]:.3f} "
        f"[{behaviour[1]:.3f}, {behaviour[2]:.3f}]"
    )
    digest = hashlib.sha256(
        json.dumps(
            {
                "config": Path(config).read_text(encoding="utf-8"),
                "logs": [hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in logs_paths]
                if all(Path(p).is_file() for p in logs_paths)
                else [str(p) for p in logs_paths],
                "penalty": penalty,
            },
            sort_keys=True,
        ).encode()
    ).hexdigest()[:12]
    meta: dict[str, Any] = {
        "format": FORMAT,
        "name": name,
        "algorithm": "q_learning",
        "algorithm_configured": "offline",
        "algorithm_reason": "learned from logged sessions with a count-based penalty",
        "policy_file": Q_TABLE_FILE,
        "config_hash": digest,
        "config_file": str(config),
        "plan": str(problem.plan_path),
        **trained_on(model, cfg.state, cfg.actions),
        "seed": seed,
        "from_logs": [str(p) for p in logs_paths],
        "logged_sessions": logs.n_sessions,
        "learned_from_sessions": learning.n_sessions,
        "penalty": penalty,
        "gate": {
            "method": method,
            "estimate": None if refusal else learned.estimate,
            "ci_low": None if refusal else learned.ci_low,
            "behaviour": behaviour[0],
            "behaviour_ci_low": behaviour[1],
            "passed": passed,
            "forced": bool(force and not passed),
            "refusal": refusal or None,
        },
        "command": command if command is not None else list(sys.argv),
        "versions": package_versions(),
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }
    if not passed and not force:
        why = refusal or (
            f"its lower bound {learned.ci_low:.3f} is below the logged policy's {behaviour[1]:.3f}"
        )
        raise PhysioError(
            f"not saved: {why}; more logged sessions (or more exploration) may help, or "
            "--force saves it anyway"
        )
    out_dir = Path(out) if out is not None else policy_folder(name, digest)
    text = (
        f"# Policy '{name}', learned by physio train --from-logs from {logs.n_sessions} logged\n"
        f"# session(s) with the config below (its algorithm section unused).\n"
        + Path(config).read_text(encoding="utf-8")
    )
    assert policy.q_table is not None
    table = np.where(np.isnan(policy.q_table), NEVER, policy.q_table)
    path = write_artifact(out_dir, meta, text, q_table=table, state_visits=state_visits)
    return OfflineOutcome(policy, learned, behaviour, passed, path, meta)
