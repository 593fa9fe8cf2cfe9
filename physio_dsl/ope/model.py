"""Model-based evaluation: the candidate simulated on patients fitted to the logs.

Each logged patient's PE anchors and baseline noise are fitted by maximum likelihood over
their logged sets with each session's day latent (:mod:`physio_dsl.fit.days`: the
likelihood summed over the plan's day curves with their declared prior, the baseline
latent and the reps censored at the instruction, as in ``physio fit``). The plan is
compiled with these profiles in place of the declared ones (its patterns, reward,
perception and safety unchanged) and the candidate is simulated on it: the value per
session is each patient's simulated mean, weighted by how many sessions the patient has
in the logs. No propensity and no logged reward is read, so deterministic and
live logs are evaluated alike; the estimate is the model's, and its error is the fit's.

The interval is a bootstrap over sessions: each resample draws every patient's sessions
with replacement (as weights on the same likelihood), refits (one EM step from the fit,
which lands where EM run to convergence would), draws each session's day from the plan's
patterns, and simulates as many sessions as were logged, so it holds both the fit's
uncertainty and the spread of a mean over that many sessions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..agents.policies import policy_specs, resolve_policy
from ..compile import CompiledModel
from ..compile.evaluation import plan_model
from ..fit.days import DayStep, day_columns, day_step, fit_days, plan_days, refit_days
from ..fit.mle import GroupParams
from ..fit.pipeline import DEFAULT_ANCHORS
from ..fit.reading import Session, SetRow
from ..loader import PlanBundle
from ..schema import PatientProfile
from ..sim.simulate import simulate_policy
from .evaluate import Estimate, NoOverlap
from .logs import LoggedSessions

__all__ = [
    "MODEL_RESAMPLES",
    "MODEL_ASSUMES",
    "FittedPatient",
    "PatientFit",
    "ModelFit",
    "fit_model",
    "fit_sessions",
    "model_estimate",
    "describe",
    "model_applicability",
]

# Refits in the interval: a refit of 500 sessions' patients costs about 0.1 s of CPU and
# a simulation of them a few ms (docs/ope.md), so 100 keep `physio ope --method model`
# within about 15 s.
MODEL_RESAMPLES = 100
# Simulated sessions per (patient, pattern) for the point estimate.
MODEL_EPISODES = 300
NOISE_START = 0.5  # where the baseline noise's search starts (physio fit's default)

MODEL_ASSUMES = (
    "assumes the plan's model: its declared daily patterns (each alike, as the plan "
    "evaluates them, not the logged days) and the simulator's equations, with each logged "
    "patient's PE anchors and baseline noise fitted to their sets by maximum likelihood; "
    "its error is the fit's (and the model's where the patients are not as it says)"
)


@dataclass(frozen=True)
class FittedPatient:
    """One logged patient's fitted parameters and the profile they replace."""

    id: str
    tolerance: str
    sessions: int
    params: GroupParams


class PatientFit:
    """Every logged patient's sets under each of the plan's day curves, ready to (re)fit."""

    def __init__(self, bundle: PlanBundle, logs: LoggedSessions):
        self.bundle = bundle
        self.ids = sorted(set(logs.patient))
        self.owner = np.array([self.ids.index(p) for p in logs.patient], dtype=np.int64)
        self.tolerance = {p: t for p, t in zip(logs.patient, logs.tolerance, strict=True)}
        self.profiles = [self._declared(bundle, pid) for pid in self.ids]
        sessions = fit_sessions(bundle, logs)
        means, log_prior = plan_days(plan_model(bundle))
        self.members = [np.flatnonzero(self.owner == j) for j in range(len(self.ids))]
        for j, pid in enumerate(self.ids):
            if not any(r.pe is not None for i in self.members[j] for r in sessions[i].sets):
                first = int(self.members[j][0])
                raise NoOverlap(
                    f"patient '{pid}' has no heard PE in any of their "
                    f"{self.members[j].shape[0]} logged session(s) (first at "
                    f"{logs.where(first, 0)}): their PE anchors cannot be fitted, so the "
                    "model-based estimate has no patient to simulate"
                )
        self.days = [
            day_columns([sessions[i] for i in own], means, log_prior, DEFAULT_ANCHORS)
            for own in self.members
        ]
        self.counts = np.bincount(self.owner, minlength=len(self.ids))

    def _declared(self, bundle: PlanBundle, pid: str) -> PatientProfile:
        # A live log names the tolerance group: the cohort's profile of that group.
        for p in bundle.patients:
            if p.id == pid:
                return p
        for p in bundle.patients:
            if p.tolerance == self.tolerance[pid]:
                return p.model_copy(update={"id": p.id if p.id == pid else pid})
        raise NoOverlap(
            f"a logged session's patient '{pid}' (tolerance '{self.tolerance[pid]}') is not "
            "in the plan's cohort, so there is no profile to fit in its place"
        )

    def fit(self) -> tuple[list[FittedPatient], list[DayStep]]:
        """Each patient's maximum-likelihood parameters on every logged session (EM over
        the sessions' days), with the EM step at the fit (each session's posterior over the
        days) that :meth:`refit` takes from there."""
        anchors = DEFAULT_ANCHORS
        mid = GroupParams(
            (anchors.minimum + anchors.optimal) / 2,
            (anchors.optimal + anchors.maximum) / 2,
            1.0,
            NOISE_START,
        )
        fitted, steps = [], []
        for j, own in enumerate(self.members):
            found = fit_days(self.days[j], np.ones(own.shape[0]), anchors, mid)
            steps.append(day_step(self.days[j], found.posterior))
            fitted.append(self._fitted(j, found.params))
        return fitted, steps

    def refit(
        self, weights: np.ndarray, fitted: Sequence[FittedPatient], steps: Sequence[DayStep]
    ) -> list[FittedPatient]:
        """Each patient refitted with session weights ``weights`` (bootstrap counts, one per
        logged session): one EM step from ``fitted`` and its ``steps``
        (:func:`physio_dsl.fit.days.refit_days`)."""
        return [
            self._fitted(j, refit_days(steps[j], weights[own], DEFAULT_ANCHORS, fitted[j].params))
            for j, own in enumerate(self.members)
        ]

    def _fitted(self, j: int, params: GroupParams) -> FittedPatient:
        return FittedPatient(self.ids[j], self.profiles[j].tolerance, int(self.counts[j]), params)

    def model(self, fitted: Sequence[FittedPatient], policy: str) -> CompiledModel:
        """The plan compiled for ``policy``'s state and actions with ``fitted`` profiles."""
        profiles = [
            prof.model_copy(
                update={
                    "pe": prof.pe.model_copy(
                        update={"under_1rep": f.params.under_1rep, "over_1rep": f.params.over_1rep}
                    ),
                    "noise_sd": f.params.noise_sd,
                }
            )
            for prof, f in zip(self.profiles, fitted, strict=True)
        ]
        state, actions = policy_specs(policy)
        # own_noise: the plan's evaluate.noise_sd would replace every patient's fitted
        # baseline noise by one declared value.
        return plan_model(self.bundle, state, actions, patients=profiles, own_noise=True)


def fit_sessions(bundle: PlanBundle, logs: LoggedSessions) -> list[Session]:
    """The logged sessions as fit reads them: instructed, counted and heard per set."""
    goals = bundle.plan.goal_per_set()
    out = []
    for i in range(logs.n_sessions):
        rows = []
        for t in range(logs.action.shape[1]):
            heard = float(logs.reported[i, t])
            rows.append(
                SetRow(
                    t + 1,
                    int(goals[t]),
                    int(logs.instructed[i, t]),
                    int(logs.observed[i, t]),
                    None if np.isnan(heard) else heard,
                )
            )
        source = logs.source[i] if logs.source else ""
        out.append(Session(str(i), source, rows, logs.patient[i]))
    return out


@dataclass
class ModelFit:
    """The logged patients fitted on every session and on each bootstrap resample."""

    fit: PatientFit
    fitted: list[FittedPatient]
    resampled: list[tuple[list[FittedPatient], np.ndarray]]  # (refit, each session's day)
    seed: int


def fit_model(
    bundle: PlanBundle, logs: LoggedSessions, resamples: int = MODEL_RESAMPLES, seed: int = 0
) -> ModelFit:
    """Fit the logged patients, and refit them on ``resamples`` bootstrap resamples.

    A resample draws every patient's sessions with replacement (the counts weigh each
    session's sets in the same likelihood) and the day of each of the logged number of
    sessions from the plan's patterns; raises :class:`NoOverlap` where the patients cannot
    be fitted."""
    if logs.n_sessions == 0:
        raise NoOverlap("no complete logged session to fit the patients to")
    fit = PatientFit(bundle, logs)
    n = logs.n_sessions
    fitted, steps = fit.fit()
    rng = np.random.default_rng(seed)
    resampled = []
    for _ in range(resamples):
        weights = np.zeros(n)
        for own in fit.members:
            weights[own] = rng.multinomial(own.shape[0], np.full(own.shape[0], 1.0 / own.shape[0]))
        refit = fit.refit(weights, fitted, steps)
        days = rng.integers(0, len(bundle.patterns), size=n).astype(np.int64)
        resampled.append((refit, days))
    return ModelFit(fit, fitted, resampled, seed)


def model_estimate(mf: ModelFit, policy: str, level: float = 0.9) -> Estimate:
    """The candidate's value per session on the fitted patients, weighted by their logged
    sessions, with a percentile bootstrap interval at ``level`` over the resamples' refits
    (each simulating as many sessions as were logged, so the interval holds the spread of
    a mean over that many sessions as well as the fit's)."""
    fit, n = mf.fit, int(mf.fit.owner.shape[0])
    model = fit.model(mf.fitted, policy)
    chosen = resolve_policy(policy, model)
    # The point estimate: every (patient, pattern) simulated alike, weighted by the logs.
    n_patients, n_patterns = len(fit.ids), len(fit.bundle.patterns)
    pi = np.repeat(np.arange(n_patients, dtype=np.int64), n_patterns * MODEL_EPISODES)
    ki = np.tile(np.arange(n_patterns, dtype=np.int64), n_patients * MODEL_EPISODES)
    returns = simulate_policy(model, chosen, pi, ki, mf.seed).returns
    per_patient = np.bincount(pi, weights=returns) / np.bincount(pi)
    value = float(fit.counts @ per_patient / n)
    logged_pi = np.sort(fit.owner)
    draws = [
        simulate_policy(
            fit.model(refit, policy), chosen, logged_pi, days, mf.seed + 1 + r
        ).returns.mean()
        for r, (refit, days) in enumerate(mf.resampled)
    ]
    # Each draw is exchangeable with the logged sessions' mean under the fitted model, so
    # the interval is between the draws' order statistics at (B + 1) x tail (Weibull's
    # plotting positions), which hold one more such value with chance ``level``; numpy's
    # default positions hold it with chance (B - 1) (1 - 2 tail) / (B + 1), 88% for
    # 90% at 100 draws.
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(np.array(draws), [tail, 1.0 - tail], method="weibull")
    return Estimate(policy, "model", value, float(low), float(high), n, float(n))


def model_applicability(logs: LoggedSessions) -> str:
    """One line on whether the model-based estimate applies to ``logs``: it needs a heard
    PE in some session of every logged patient (what their anchors are fitted from)."""
    deaf = [
        pid
        for pid in sorted(set(logs.patient))
        if not np.isfinite(logs.reported[[p == pid for p in logs.patient]]).any()
    ]
    if deaf:
        return f"model: no heard PE for patient {', '.join(deaf)} (their anchors cannot be fitted)"
    return (
        "model: applies (--method model: the simulator on patients fitted to the logs, no "
        "propensity needed)"
    )


def describe(fitted: Sequence[FittedPatient]) -> str:
    """The fitted patients in one line: each one's anchors and noise beside their sessions."""
    return "; ".join(
        f"{f.id} ({f.sessions} sessions): under_1rep {f.params.under_1rep:.2f}, over_1rep "
        f"{f.params.over_1rep:.2f}, baseline noise {f.params.noise_sd:.2f} reps"
        for f in fitted
    )
