"""The belief policy: Bayesian inference over the cohort's patterns, then the best expected set.

It knows what a clinician's model knows — the cohort's declared patterns (including where a
drop may happen and the ranges of range-valued knots, discretised) and this patient's
tolerance profile and noise — but never the day's hidden baselines. After every set it
weighs each hypothesis by how well it explains the reps counted (censored at the
instruction: achieved == instructed only says baseline >= instructed) and, when heard,
the reported PE (which pins the rep difference down through the profile's anchors), under
the Gaussian baseline noise and the declared perception error (rep misses and extra
counts, exertion-score bias, spread and rounding). It then instructs the adjustment of
highest expected (true) reward under the posterior predictive of this set's baseline.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import DROP
from ..kernels.buffers import BeliefHypotheses
from ..kernels.model import multiplier
from ..sim.kernel_inputs import kernel_model
from ..sim.session import SessionCore

__all__ = ["BeliefPolicy", "Hypotheses", "build_hypotheses", "KNOT_GRID"]

# Points per range-valued knot (midpoints of equal-width bins of the range).
KNOT_GRID = 7
_MAX_HYPOTHESES = 200_000


class Hypotheses:
    """Every (pattern, knot values, drop set) hypothesis with its prior and per-set means."""

    def __init__(self, pattern: np.ndarray, mu: np.ndarray, log_prior: np.ndarray) -> None:
        self.pattern = pattern  # int64[H] pattern index of each hypothesis
        self.mu = mu  # float64[H, S] goal x multiplier
        self.log_prior = log_prior  # float64[H]

    def __len__(self) -> int:
        return int(self.pattern.shape[0])


def _grid(low: float, high: float, n: int) -> list[float]:
    if high <= low:
        return [low]
    return [low + (high - low) * (i + 0.5) / n for i in range(n)]


def build_hypotheses(model: CompiledModel, knot_grid: int = KNOT_GRID) -> Hypotheses:
    """Discretise every cohort pattern; the prior is uniform over patterns (as sampled),
    then uniform over each pattern's drop sets and knot grid points."""
    c = model.cohort
    goal = np.asarray(model.session.goal, dtype=np.float64)
    n_sets = int(model.session.n_sets)
    patterns: list[int] = []
    rows: list[np.ndarray] = []
    priors: list[float] = []
    n_patterns = int(c.pattern_kind.shape[0])
    for k in range(n_patterns):
        n = int(c.n_knots[k])
        grids = [
            _grid(float(c.knot_low[k, j]), float(c.knot_high[k, j]), knot_grid) for j in range(n)
        ]
        drops = (
            list(range(int(c.drop_low[k]), int(c.drop_high[k]) + 1))
            if int(c.pattern_kind[k]) == DROP
            else [0]
        )
        combos = list(itertools.product(drops, *grids))
        for drop_at, *vals in combos:
            values = np.array(vals, dtype=np.float64)
            if int(c.pattern_kind[k]) == DROP:
                m = np.array([values[0] if s + 1 < drop_at else values[1] for s in range(n_sets)])
            else:
                m = np.array(
                    [multiplier(n, c.knot_set, k, values, float(s + 1)) for s in range(n_sets)]
                )
            patterns.append(k)
            rows.append(goal * m)
            priors.append(1.0 / (n_patterns * len(combos)))
        if len(rows) > _MAX_HYPOTHESES:
            raise ValueError(
                f"the cohort's patterns give more than {_MAX_HYPOTHESES} belief hypotheses"
            )
    return Hypotheses(
        pattern=np.array(patterns, dtype=np.int64),
        mu=np.ascontiguousarray(np.vstack(rows), dtype=np.float64),
        log_prior=np.log(np.array(priors, dtype=np.float64)),
    )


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
        # Baselines are tracked up to the largest instruction plus the PE saturation, so
        # a censored set ("at least the instruction") is always representable.
        self._jmax_base = float(np.max(model.session.goal)) * (1.0 + max(top_action, 0.0))

    def _evaluate(self, core: SessionCore) -> tuple[np.ndarray, np.ndarray]:
        m = core.model
        if m is not self.model:
            self._bind(m)
        c = m.cohort
        p = core.patient
        sd = float(core.noise_sd)
        hyp = self.hypotheses
        sat = float(c.pe_saturation[p])
        jmax = int(math.ceil(max(float(hyp.mu.max()) + 8.0 * sd, self._jmax_base) + sat)) + 2
        posterior = np.empty(len(hyp), dtype=np.float64)
        values = np.empty(m.actions.shape[0], dtype=np.float64)
        m.kernels().belief_values(
            kernel_model(m),
            p,
            BeliefHypotheses(hyp.mu, hyp.log_prior, sd, jmax),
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
