"""One interface for every policy the robot can follow: built-in rules and learned agents.

A policy picks an action index for the current set of a :class:`SessionCore`. Policies
that the batch kernel can run itself expose ``kernel_name`` (and ``q_table`` for tabular
ones), so evaluation takes the fast path; others are stepped from Python.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..compile import CompiledModel
from ..compile.arrays import HypothesisArrays
from ..errors import PhysioError
from ..schema import ActionSpec, StateSpec
from ..sim.session import SessionCore
from .artifacts import artifact_specs, load_policy
from .base import Policy
from .store import locate, policy_root

__all__ = [
    "policy_specs",
    "Policy",
    "BuiltinPolicy",
    "BUILTIN_DESCRIPTIONS",
    "KERNEL_BUILTINS",
    "resolve_policy",
]

BUILTIN_DESCRIPTIONS: dict[str, str] = {
    "fixed": "always instructs the plan's goal reps (0% adjustment)",
    "random": "a uniformly random adjustment every set",
    "heuristic": (
        "clinician-like rule: after a short set ask for about what was managed; after a "
        "reported PE >= 6 ease off 10%, after PE <= 2 push 10%; otherwise keep"
    ),
    "oracle": "knows the hidden baseline reps and picks the highest-reward adjustment",
    "belief": (
        "model-based: a posterior over the cohort's patterns from achieved reps (censored "
        "at the instruction) and reported PE; picks the highest expected reward"
    ),
}
# Built-ins the batch kernel runs itself (the others are stepped from Python).
KERNEL_BUILTINS: tuple[str, ...] = ("fixed", "random", "heuristic", "oracle")


class BuiltinPolicy:
    """A built-in rule (fixed, random, heuristic, oracle), run by the kernels."""

    def __init__(self, name: str) -> None:
        if name not in KERNEL_BUILTINS:
            raise PhysioError(
                f"unknown kernel built-in policy '{name}' (one of {', '.join(KERNEL_BUILTINS)}; "
                "use resolve_policy for the others)"
            )
        self.name = name
        self.kernel_name: str | None = name
        self.q_table: np.ndarray | None = None
        self.description = BUILTIN_DESCRIPTIONS[name]

    def kernel_inputs(
        self, model: CompiledModel
    ) -> tuple[np.ndarray | None, HypothesisArrays | None]:
        """The built-in rules read no table and no hypotheses."""
        return None, None

    def act(self, core: SessionCore) -> int:
        """The action index the rule picks."""
        return core.choose(self.name)

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """The oracle shows each action's reward; random is uniform; others one-hot."""
        n = core.model.actions.shape[0]
        if self.name == "oracle":
            return np.array([core.preview(float(a))[3] for a in core.model.actions])
        if self.name == "random":
            return np.full(n, 1.0 / n)
        return None


def policy_specs(name_or_path: str | Path) -> tuple[StateSpec | None, ActionSpec | None]:
    """The state and action spec a policy needs: a trained policy's own, else the defaults.

    Compile the model with these before :func:`resolve_policy`, so that a policy trained on
    a richer state runs on the state it was trained with.
    """
    text = str(name_or_path)
    if text in BUILTIN_DESCRIPTIONS:
        return None, None
    folder = locate(text)
    if folder is None:
        return None, None
    return artifact_specs(folder)


def resolve_policy(name_or_path: str | Path, model: CompiledModel) -> Policy:
    """A built-in policy by name, or a trained policy: its folder, or its config name in
    the policy store (:mod:`physio_dsl.agents.store`; the newest of that name)."""
    text = str(name_or_path)
    if text in KERNEL_BUILTINS:
        return BuiltinPolicy(text)
    if text == "belief":
        from .belief import BeliefPolicy

        return BeliefPolicy(model)
    folder = locate(text)
    if folder is None:
        raise PhysioError(
            f"'{text}' is neither a built-in policy ({', '.join(BUILTIN_DESCRIPTIONS)}), "
            f"an existing policy folder nor a trained policy in {policy_root()}"
        )
    return load_policy(folder, model)
