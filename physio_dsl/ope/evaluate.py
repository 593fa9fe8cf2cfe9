"""The value of a candidate policy on logged patients: WIS, DR and FQE with bootstrap intervals.

The candidate acts on every logged history as the robot would have (the kernels'
``replay_actions``: its state from what was counted and heard, its rule's action); the
estimators (:mod:`physio_dsl.ope.estimators`) weigh the logged rewards by how likely the
candidate was to do what was done. Each estimate comes with a percentile bootstrap
interval over sessions and an effective sample size, or a refusal that says why the logs
cannot support it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..agents.policies import Policy
from ..compile import CompiledModel
from ..compile.arrays import NO_HYPOTHESES
from ..errors import PhysioError
from ..sim.kernel_inputs import NO_TABLE, cells, kernel_model, policy_code
from ..sim.records import record_arrays
from . import estimators
from .logs import LoggedSessions

__all__ = [
    "METHODS",
    "NoOverlap",
    "Estimate",
    "Candidate",
    "replay",
    "prepare",
    "estimate",
    "estimate_all",
    "RESAMPLES",
    "applicable",
    "applicability",
    "support",
    "overlap",
]

METHODS: tuple[str, ...] = ("wis", "dr", "fqe")
RESAMPLES = 200  # bootstrap resamples of the sessions for wis, dr and fqe
_ENDS = {"wis": "importance sampling", "dr": "doubly robust", "fqe": "fitted Q evaluation"}


class NoOverlap(PhysioError):
    """The logs cannot support this estimate (the message says why)."""


@dataclass(frozen=True)
class Estimate:
    """One method's estimate of a candidate's value per session, and how sure it is."""

    policy: str
    method: str
    estimate: float
    ci_low: float
    ci_high: float
    sessions: int
    ess: float  # effective sample size (weighted methods); FQE: the sessions

    def as_json(self) -> dict[str, Any]:
        """The ``physio ope --json`` object: every field by name."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Candidate:
    """What the estimators read about a candidate on a set of logs."""

    name: str
    reward: np.ndarray  # float64[N, S]
    ratio: np.ndarray  # float64[N, S] candidate over behaviour probability (NaN: no propensity)
    x: np.ndarray  # int64[N, S] dense logged state
    a: np.ndarray  # int64[N, S] logged action
    b: np.ndarray  # int64[N, S] the candidate's action at the logged history
    n_states: int
    n_actions: int
    has_propensity: bool


def _patient_indices(model: CompiledModel, logs: LoggedSessions) -> np.ndarray:
    out = np.zeros(logs.n_sessions, dtype=np.int64)
    for i, (pid, tol) in enumerate(zip(logs.patient, logs.tolerance, strict=True)):
        if pid in model.patient_ids:
            out[i] = model.patient_ids.index(pid)
        elif tol in model.tolerances:  # a live log: the cohort profile of its tolerance
            out[i] = model.tolerances.index(tol)
        else:
            raise PhysioError(
                f"a logged session's patient '{pid}' (tolerance '{tol}') is not in the "
                f"plan's cohort ({', '.join(model.patient_ids)})"
            )
    return out


def _pattern_indices(model: CompiledModel, logs: LoggedSessions) -> np.ndarray:
    # Only the oracle reads a session's baselines, and it reads the logged ones.
    return np.array(
        [model.pattern_ids.index(k) if k in model.pattern_ids else 0 for k in logs.pattern],
        dtype=np.int64,
    )


def replay(
    model: CompiledModel,
    policy: Policy,
    logs: LoggedSessions,
    seed: int = 0,
    noise_sd: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(the action ``policy`` takes, the state code of ``model``'s declared state) before
    every logged set ([sessions, sets] each)."""
    name = policy.kernel_name
    if name is None:
        raise PhysioError(
            f"ope evaluates policies the kernels run (built-in rules, tables, belief); "
            f"'{policy.name}' is stepped from Python"
        )
    if name == "oracle" and not logs.has_baseline:
        raise NoOverlap(
            "the oracle reads the hidden baseline reps, which these logs do not record "
            "(a live session): it cannot be evaluated on them"
        )
    q_table, hypotheses = policy.kernel_inputs(model)
    code = policy_code(name, q_table, model, hypotheses)
    logged = record_arrays(model, logs.n_sessions)
    logged.action[:] = logs.action
    logged.instructed[:] = logs.instructed
    logged.observed[:] = logs.observed
    logged.reported[:] = logs.reported
    logged.baseline[:] = np.maximum(logs.baseline, 0)
    batch = cells(_patient_indices(model, logs), _pattern_indices(model, logs), seed, 0, noise_sd)
    out = np.zeros(logs.action.shape, dtype=np.int64)
    kernels = model.kernels(code)
    kernels.replay_actions(
        kernel_model(model),
        code,
        q_table if q_table is not None else NO_TABLE,
        hypotheses if hypotheses is not None else NO_HYPOTHESES,
        batch,
        logged,
        out,
    )
    return out, np.array(logged.state)


def prepare(
    name: str, logs: LoggedSessions, actions: np.ndarray, n_actions: int, uniform: bool = False
) -> Candidate:
    """The estimators' arrays for candidate ``name`` whose actions at the logged histories
    are ``actions`` (``uniform``: a candidate that draws uniformly, the random policy)."""
    if not logs.has_reward:
        raise NoOverlap(
            f"these logs record no rewards and none can be computed ({_no_reward(logs)}), "
            "so no estimator applies"
        )
    if logs.n_sessions == 0:
        raise NoOverlap("no complete logged session to estimate from")
    if (logs.action < 0).any():
        raise NoOverlap(
            "some logged sets were typed in by a person (action_index -1): the behaviour "
            "policy's probability of them is unknown"
        )
    target = np.full(actions.shape, 1.0 / n_actions) if uniform else (actions == logs.action)
    ratio = np.asarray(target, dtype=np.float64) / logs.propensity
    codes, dense = np.unique(logs.state, return_inverse=True)
    return Candidate(
        name=name,
        reward=np.ascontiguousarray(logs.reward),
        ratio=np.ascontiguousarray(ratio),
        x=np.ascontiguousarray(dense.reshape(logs.state.shape).astype(np.int64)),
        a=np.ascontiguousarray(logs.action),
        b=np.ascontiguousarray(actions.astype(np.int64)),
        n_states=int(codes.shape[0]),
        n_actions=int(n_actions),
        has_propensity=logs.has_propensity,
    )


def _no_reward(logs: LoggedSessions) -> str:
    return logs.reward_note or (
        "the reward needs quantities these logs do not record; simulate with the plan's "
        "cohort (physio sim) to evaluate a policy"
    )


def _one(method: str, c: Candidate, idx: np.ndarray, q: np.ndarray, v: np.ndarray):
    if method == "wis":
        return estimators.wis(idx, c.reward, c.ratio)
    if estimators.fqe_table(idx, c.reward, c.x, c.a, c.b, c.n_states, c.n_actions, q, v) < 0:
        return np.nan, 0.0
    if method == "dr":
        return estimators.dr(idx, c.reward, c.ratio, c.x, c.a, q, v)
    return float(v[: idx.shape[0], 0].mean()), float(idx.shape[0])


def support(c: Candidate) -> float:
    """The share of the candidate's decisions on the logged histories whose (set, state,
    action) was logged at least once: what fitted Q evaluation rests on."""
    n, n_sets = c.reward.shape
    q = np.empty((n_sets, c.n_states, c.n_actions))
    v = np.empty((n, n_sets))
    everyone = np.arange(n, dtype=np.int64)
    missing = estimators.fqe_table(everyone, c.reward, c.x, c.a, c.b, c.n_states, c.n_actions, q, v)
    return 0.0 if missing < 0 else 1.0 - missing / float(n * n_sets)


def overlap(c: Candidate) -> str:
    """What the logs hold of the candidate's actions, in one line: how often its action is
    the logged one, through which set some session follows it (what per-decision importance
    weights need), and the share of its decisions in a logged (set, state, action) (what
    fitted Q evaluation rests on)."""
    n_sets = c.reward.shape[1]
    taken = c.ratio > 0
    follows = np.cumprod(taken, axis=1).sum(axis=0)
    through = int((follows > 0).sum())
    share = support(c)
    cells = f"{share:.1%}" if share > 0 else "none (an action it takes was never logged at a set)"
    return (
        f"{c.name}'s overlap with the logs: its action is the logged one at "
        f"{taken.mean():.0%} of {taken.size} decisions; some session follows it through set "
        f"{through} of {n_sets} ({int(follows[-1])} of {c.reward.shape[0]} through every "
        f"set); its decisions in a logged (set, state, action): {cells}"
    )


def estimate(
    method: str,
    c: Candidate,
    level: float = 0.9,
    resamples: int = RESAMPLES,
    seed: int = 0,
    min_support: float = 0.99,
    min_ess: float = 5.0,
) -> Estimate:
    """``method``'s estimate with a percentile bootstrap interval at ``level``; raises
    :class:`NoOverlap` where the logs cannot support it: importance sampling where no
    session follows the candidate through some set or the weights' effective sample size
    is below ``min_ess`` (a few sessions' weights would be the estimate), FQE where fewer
    than ``min_support`` of the candidate's decisions have a logged (set, state, action),
    DR where that is so and its weights fall short as importance sampling's would. An
    interval needs three in four bootstrap resamples to give an estimate."""
    if method not in METHODS:
        raise PhysioError(f"unknown method '{method}' (one of {', '.join(METHODS)})")
    if method in ("wis", "dr") and not c.has_propensity:
        raise NoOverlap(
            f"{_ENDS[method]} needs the behaviour policy's probability of each logged action, "
            "which these logs do not record (a rule that did not explore, or a live "
            "session); only fitted Q evaluation (fqe) applies: log with exploration "
            "(explore: {epsilon: ...} in the plan, or --explore) to use it"
        )
    if method in ("dr", "fqe"):
        share = support(c)
        if share == 0.0:
            raise NoOverlap(_refusal("fqe", c).replace("fitted Q evaluation", _ENDS[method]))
        # Doubly robust is consistent where either its model or its weights are: with
        # weights that hold at every set (as wis needs them), thin cells are corrected.
        weights_hold = method == "dr" and _weights_ess(c) >= min_ess
        if share < min_support and not weights_hold:
            raise NoOverlap(
                f"no overlap: only {share:.1%} of {c.name}'s decisions on the logged "
                f"histories were ever logged in that set and state (needed: "
                f"{min_support:.0%}); {_ENDS[method]} would rest on the rest's guesses (the "
                "set's mean for the action over every state, confounded by who got it)"
                + (
                    f", and its importance weights' effective sample size is "
                    f"{_weights_ess(c):.1f} sessions (needed: {min_ess:g}) to correct them"
                    if method == "dr"
                    else ""
                )
            )
    n, n_sets = c.reward.shape
    q = np.empty((n_sets, c.n_states, c.n_actions))
    v = np.empty((n, n_sets))
    everyone = np.arange(n, dtype=np.int64)
    value, ess = _one(method, c, everyone, q, v)
    if not np.isfinite(value):
        raise NoOverlap(_refusal(method, c))
    if method == "wis" and ess < min_ess:
        raise NoOverlap(
            f"no overlap: the importance weights' effective sample size is {ess:.1f} "
            f"sessions (needed: {min_ess:g}): the few sessions that happen to follow "
            f"{c.name} would make the estimate, and no interval would mean much"
        )
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(resamples):
        idx = np.asarray(rng.integers(0, n, size=n), dtype=np.int64)
        draw = _one(method, c, idx, q, v)[0]
        if np.isfinite(draw):
            draws.append(draw)
    # A resample without support counts as an interval as wide as the logs allow: when
    # more than a quarter of them have none, the interval is not reported as if it held.
    if len(draws) < 0.75 * resamples:
        lacks = (
            f"no session that follows {c.name} through every set"
            if method == "wis"
            else f"no logged set where some action {c.name} takes was taken"
        )
        raise NoOverlap(
            f"{_ENDS[method]}: {resamples - len(draws)} of {resamples} bootstrap resamples "
            f"have {lacks}; the logs support no interval"
        )
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(np.array(draws), [tail, 1.0 - tail])
    return Estimate(c.name, method, float(value), float(low), float(high), n, float(ess))


def _weights_ess(c: Candidate) -> float:
    """The least Kish size over the sets of the per-decision weights on every session."""
    everyone = np.arange(c.reward.shape[0], dtype=np.int64)
    return float(estimators.wis(everyone, c.reward, c.ratio)[1])


def _thin(c: Candidate) -> str:
    """Why the importance weights hold no estimate although every action had a chance."""
    follows = np.cumprod(c.ratio > 0, axis=1).sum(axis=0)
    last = int(np.argmax(follows == 0)) + 1
    counts = ", ".join(str(int(k)) for k in follows[:last])
    sets = ", ".join(str(t + 1) for t in range(last))
    smallest = float(np.nanmin(c.ratio[c.ratio > 0] ** -1)) if (c.ratio > 0).any() else 0.0
    chance = (
        f"though the logs explore ({c.name}'s action, where it was taken, had a logged "
        f"probability of at least {smallest:.4f}, so each of its actions had a chance), "
        if smallest > 0.0
        else ""
    )
    return (
        f"no overlap in these sessions: {chance}no logged session of {c.reward.shape[0]} takes "
        f"{c.name}'s actions through set {last} (of {c.reward.shape[1]}): sessions "
        f"following it through sets {sets}: {counts}; so importance sampling has nothing "
        "to weigh there (its effective sample size is 0); a candidate that leaves the "
        "logged rule at many sets needs far more sessions or more exploration"
    )


def _refusal(method: str, c: Candidate) -> str:
    if method == "wis":
        return _thin(c)
    seen = np.zeros((c.reward.shape[1], c.n_actions), dtype=bool)
    for t in range(c.reward.shape[1]):
        seen[t, np.unique(c.a[:, t])] = True
    for t in range(c.reward.shape[1]):
        for action in np.unique(c.b[:, t]):
            if not seen[t, action]:
                return (
                    f"no overlap: {c.name} takes action {int(action)} at set {t + 1}, which "
                    f"no logged session ever took there; {_ENDS[method]} cannot value it"
                )
    return f"no overlap: the logs cannot support {_ENDS[method]} of {c.name}"


def estimate_all(
    c: Candidate, methods: Sequence[str] = METHODS, **options: Any
) -> list[Estimate | NoOverlap]:
    """Every method's estimate, or its refusal, in order."""
    out: list[Estimate | NoOverlap] = []
    for method in methods:
        try:
            out.append(estimate(method, c, **options))
        except NoOverlap as exc:
            out.append(exc)
    return out


def applicable(logs: LoggedSessions) -> dict[str, str]:
    """Each method's applicability to ``logs``: "" where it applies, else why not."""
    why: dict[str, str] = {}
    for method in METHODS:
        if not logs.has_reward:
            why[method] = "no rewards logged (a live session), none computable"
        elif method in ("wis", "dr") and not logs.has_propensity:
            why[method] = "no propensity logged (a rule that did not explore, or a live session)"
        else:
            why[method] = ""
    return why


# Fitted Q evaluation's caveat: the declared state does not hold the day's hidden
# pattern, so its cells mix days as the logged rule reached them (docs/ope.md measures
# -0.8 per session on the heuristic from epsilon 0.1 logs, where dr is unbiased).
FQE_CAVEAT = (
    "a model over the declared state, biased where that state misses what the rewards "
    "depend on, such as the day's hidden capacity"
)


def applicability(logs: LoggedSessions) -> str:
    """One line on which methods apply to ``logs`` and which to read where several do."""
    why = applicable(logs)
    parts = [f"{m}: {why[m] or 'applies'}" for m in METHODS]
    if not why["fqe"]:
        read = (
            "read dr or wis, which weigh the logged rewards"
            if not why["dr"]
            else "the only method here"
        )
        parts[METHODS.index("fqe")] += f" ({FQE_CAVEAT}; {read})"
    return "; ".join(parts)


def candidate(
    bundle: Any, logs: LoggedSessions, policy: str, seed: int = 0, noise_sd: float | None = None
) -> Candidate:
    """Candidate ``policy`` (a built-in or trained policy) replayed on ``logs`` of
    ``bundle``'s plan, ready for the estimators."""
    from ..agents.policies import policy_specs, resolve_policy
    from ..compile.evaluation import plan_model

    state, actions = policy_specs(policy)
    model = plan_model(bundle, state, actions, noise_sd=noise_sd)
    logged_grid = plan_model(bundle, noise_sd=noise_sd).actions
    if not np.array_equal(model.actions, logged_grid):
        raise PhysioError(
            f"'{policy}' acts on another action grid than the plan's (the logs' action "
            "indices would mean other adjustments)"
        )
    chosen = resolve_policy(policy, model)
    model = getattr(chosen, "model", model)
    actions_taken = replay(model, chosen, logs, seed, noise_sd)[0]
    return prepare(
        chosen.name,
        logs,
        actions_taken,
        int(model.actions.shape[0]),
        uniform=chosen.kernel_name == "random",
    )
