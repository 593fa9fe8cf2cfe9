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
from ..compile.arrays import HypothesisArrays
from ..compile.hypotheses import enumerate_hypotheses
from ..schema.policy import KNOT_GRID
from ..sim.kernel_inputs import kernel_model
from ..sim.session import SessionCore

__all__ = ["BeliefPolicy"]


class BeliefPolicy:
    """Model-based policy: posterior over the cohort's patterns, best expected reward."""

    name = "belief"
    description = (
        "model-based: a posterior over the cohort's patterns (drop sets, knot ranges) from "
        "achieved reps (censored) and reported PE; instructs the highest expected reward"
    )

    def __init__(self, model: CompiledModel, knot_grid: int = KNOT_GRID) -> None:
        # The batch kernel plans with the same posterior (``kernel_inputs``); a
        # stepped session (the TUI, the live robot) asks ``act``.
        self.kernel_name: str | None = "belief"
        self.q_table: np.ndarray | None = None
        self.knot_grid = knot_grid
        self._bind(model)

    def _bind(self, model: CompiledModel) -> None:
        """Build the hypotheses of ``model``'s cohort (done again if a core's model differs)."""
        self.model = model
        self.hypotheses: HypothesisArrays = enumerate_hypotheses(model.cohort, self.knot_grid)

    def kernel_inputs(
        self, model: CompiledModel
    ) -> tuple[np.ndarray | None, HypothesisArrays | None]:
        """No table; the hypotheses the batch kernel plans with for ``model``'s cohort."""
        if model is not self.model:
            self._bind(model)
        return None, self.hypotheses

    def _evaluate(self, core: SessionCore) -> tuple[np.ndarray, np.ndarray]:
        m = core.model
        if m is not self.model:
            self._bind(m)
        posterior = np.empty(self.hypotheses.pattern.shape[0], dtype=np.float64)
        values = np.empty(m.actions.shape[0], dtype=np.float64)
        # The core's session: its patient, baseline noise and the day's capacity scale.
        m.kernels().belief_values(
            kernel_model(m), core.cell, self.hypotheses, core.t, core.log, posterior, values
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
