"""One interface for every policy the robot can follow: built-in rules and learned agents.

A policy picks an action index for the current set of a :class:`SessionCore`. Policies
that the batch kernel can run itself expose ``kernel_name`` (and ``q_table`` for tabular
ones), so evaluation takes the fast path; others are stepped from Python.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from ..compile import CompiledModel
from ..errors import PhysioError
from ..schema import ActionSpec, StateSpec
from ..sim.session import SessionCore

__all__ = [
    "policy_specs",
    "Policy",
    "BuiltinPolicy",
    "BUILTIN_DESCRIPTIONS",
    "KERNEL_BUILTINS",
    "MODEL_BASED_BUILTINS",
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
# Built-ins the batch kernel runs itself, and those stepped from Python.
KERNEL_BUILTINS: tuple[str, ...] = ("fixed", "random", "heuristic", "oracle")
MODEL_BASED_BUILTINS: tuple[str, ...] = ("belief",)


@runtime_checkable
class Policy(Protocol):
    """What every policy provides."""

    name: str
    kernel_name: str | None  # "fixed", "random", "heuristic", "oracle", "table" or None
    q_table: np.ndarray | None

    def act(self, core: SessionCore) -> int:
        """The action index for ``core``'s current set."""
        ...

    def action_values(self, core: SessionCore) -> np.ndarray | None:
        """Per-action values or probabilities for display, or None."""
        ...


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
    """The state and action spec a policy needs: a trained folder's own, else the defaults.

    Compile the model with these before :func:`resolve_policy`, so that a policy trained on
    a richer state runs on the state it was trained with.
    """
    text = str(name_or_path)
    if text in BUILTIN_DESCRIPTIONS or not Path(text).exists():
        return None, None
    from .artifacts import artifact_specs

    return artifact_specs(text)


def resolve_policy(name_or_path: str | Path, model: CompiledModel) -> Policy:
    """A built-in policy by name, or a trained policy artifact folder by path."""
    text = str(name_or_path)
    if text in KERNEL_BUILTINS:
        return BuiltinPolicy(text)
    if text == "belief":
        from .belief import BeliefPolicy

        return BeliefPolicy(model)
    path = Path(text)
    if not path.exists():
        raise PhysioError(
            f"'{text}' is neither a built-in policy ({', '.join(BUILTIN_DESCRIPTIONS)}) "
            "nor an existing policy artifact folder"
        )
    try:
        from .artifacts import load_policy
    except ImportError as exc:  # pragma: no cover - agents ship with the package
        raise PhysioError(f"cannot load trained policies: {exc}") from None
    return load_policy(path, model)
