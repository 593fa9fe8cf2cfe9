"""The belief policy: Bayesian inference over the cohort's patterns, then the best expected set.

It knows what a clinician's model knows — the cohort's declared patterns (including where a
drop may happen and the ranges of range-valued knots, discretised), this patient's
tolerance profile and noise, and in a course the day's capacity scale (the course's own
rule) — but never the day's hidden baselines. After every set it
weighs each hypothesis by how well it explains the reps counted (censored at the
instruction: achieved == instructed only says baseline >= instructed) and, when heard,
the reported PE (which pins the rep difference down through the profile's anchors), under
the Gaussian baseline noise and the declared perception error (rep misses and extra
counts, exertion-score bias, spread and rounding). It then instructs the adjustment of
highest expected (true) reward under the posterior predictive of this set's baseline.
"""

from __future__ import annotations

import numpy as np

from ..compile import CompiledModel
from ..compile.hypotheses import enumerate_hypotheses
from ..kernels.belief_math import baseline_cap, hypothesis_means
from ..kernels.buffers import BeliefHypotheses
from ..sim.kernel_inputs import kernel_model
from ..sim.session import SessionCore

__all__ = ["BeliefPolicy", "Hypotheses", "build_hypotheses", "KNOT_GRID"]

# Points per range-valued knot (midpoints of equal-width bins of the range).
KNOT_GRID = 7


class Hypotheses:
    """Every (pattern, knot values, drop set) hypothesis with its prior and per-set means."""

    def __init__(self, pattern: np.ndarray, mu: np.ndarray, log_prior: np.ndarray) -> None:
        self.pattern = pattern  # int64[H] pattern index of each hypothesis
        self.mu = mu  # float64[H, S] goal x multiplier
        self.log_prior = log_prior  # float64[H]

    def __len__(self) -> int:
        return int(self.pattern.shape[0])


def build_hypotheses(model: CompiledModel, knot_grid: int = KNOT_GRID) -> Hypotheses:
    """Discretise every cohort pattern (:func:`physio_dsl.compile.hypotheses.
    enumerate_hypotheses`); the means come from the kernels' own multiplier."""
    hyp = enumerate_hypotheses(model.cohort, knot_grid)
    goal = np.ascontiguousarray(model.session.goal, dtype=np.float64)
    mu = np.empty((len(hyp.pattern), goal.shape[0]), dtype=np.float64)
    hypothesis_means(model.cohort, goal, hyp, mu)
    return Hypotheses(pattern=hyp.pattern, mu=mu, log_prior=hyp.log_prior)


class BeliefPolicy:
    """Model-based policy: posterior over the cohort's patterns, best expected reward."""

    name = "belief"
    description = (
        "model-based: a posterior over the cohort's patterns (drop sets, knot ranges) from "
        "achieved reps (censored) and reported PE; instructs the highest expected reward"
    )

    def __init__(self, model: CompiledModel, knot_grid: int = KNOT_GRID) -> None:
        self.kernel_name: str | None = None
        self.q_table: np.ndarray | None = None
        self.knot_grid = knot_grid
        self._bind(model)

    def _bind(self, model: CompiledModel) -> None:
        """Build the hypotheses of ``model``'s cohort (done again if a core's model differs)."""
        self.model = model
        self.hypotheses = build_hypotheses(model, self.knot_grid)
        top_action = float(np.max(model.actions))
        self._top_instructed = float(np.max(model.session.goal)) * (1.0 + max(top_action, 0.0))

    def _evaluate(self, core: SessionCore) -> tuple[np.ndarray, np.ndarray]:
        m = core.model
        if m is not self.model:
            self._bind(m)
        c = m.cohort
        p = core.patient
        sd = float(core.noise_sd)
        hyp = self.hypotheses
        sat = float(c.pe_saturation[p])
        # This session's means: the patterns' times the day's capacity scale (a course's).
        mu = hyp.mu if core.capacity == 1.0 else hyp.mu * core.capacity
        jmax = baseline_cap(float(mu.max()), sd, self._top_instructed, sat)
        posterior = np.empty(len(hyp), dtype=np.float64)
        values = np.empty(m.actions.shape[0], dtype=np.float64)
        m.kernels().belief_values(
            kernel_model(m),
            p,
            BeliefHypotheses(mu, hyp.log_prior, sd, jmax),
            core.t,
            core.log,
            posterior,
            values,
        )
        return values, posterior

    def act(self, core: SessionCore) -> int:
        """The action of highest expected reward (the first on ties)."""
        values, _ = self._evaluate(core)
        return int(np.argmax(values))

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """Expected reward of every action under the posterior predictive."""
        return self._evaluate(core)[0]

    def pattern_posterior(self, core: SessionCore) -> dict[str, float]:
        """Posterior probability of each cohort pattern before the current set."""
        _, posterior = self._evaluate(core)
        out = np.zeros(len(core.model.pattern_ids), dtype=np.float64)
        np.add.at(out, self.hypotheses.pattern, posterior)
        return {pid: float(out[i]) for i, pid in enumerate(core.model.pattern_ids)}
