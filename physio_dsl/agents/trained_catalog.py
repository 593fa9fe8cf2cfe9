"""Which trained policies in the policy store can run a plan's session (for pickers).

A candidate fits when its state and action spec fits the plan's evaluation model
(:func:`physio_dsl.compile.evaluation.plan_model`).
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..compile.evaluation import plan_model
from ..errors import PhysioError
from ..loader import PlanBundle
from .artifacts import artifact_specs, read_meta
from .fingerprint import spec_differences, spec_fingerprint
from .store import search_roots, stored_folders

__all__ = ["TrainedPolicy", "trained_policies"]


@dataclass(frozen=True)
class TrainedPolicy:
    """A trained policy folder that fits a plan (see :func:`trained_policies`)."""

    path: Path  # as found: relative to the working folder when inside it
    name: str
    algorithm: str  # "q_learning" or "ppo"

    @property
    def algorithm_label(self) -> str:
        """The learner in words."""
        return {"q_learning": "Q-learning", "ppo": "PPO"}.get(self.algorithm, self.algorithm)


def trained_policies(
    bundle: PlanBundle, roots: Sequence[str | Path] | None = None
) -> tuple[TrainedPolicy, ...]:
    """Trained policy folders in the policy stores ``roots`` whose ``meta.json`` reads
    cleanly and whose state/action spec fits ``bundle``'s plan, in folder-name order.

    ``roots`` defaults to :func:`physio_dsl.agents.store.search_roots`: the policy store
    and the store beside the plan's project. Folders that are corrupt, were trained for
    another session shape, or need a learner that is not installed are skipped, never
    raised.
    """
    found_roots = search_roots(bundle.path) if roots is None else [Path(r) for r in roots]
    cwd = Path.cwd().resolve()
    found = []
    for folder in stored_folders(found_roots):
        info = _fitting_policy(bundle, folder)
        if info is not None:
            real = folder.resolve()
            shown = real.relative_to(cwd) if real.is_relative_to(cwd) else real
            found.append(TrainedPolicy(shown, info[0], info[1]))
    return tuple(found)


def _fitting_policy(bundle: PlanBundle, folder: Path) -> tuple[str, str] | None:
    """(name, algorithm) when ``folder`` is a readable policy that fits the plan, else None."""
    try:
        meta = read_meta(folder)
        state, actions = artifact_specs(folder)
        model = plan_model(bundle, state, actions)
        fits = not spec_differences(meta["spec"], spec_fingerprint(model))
    except (PhysioError, ValueError, TypeError, KeyError, OSError):
        return None
    if not fits or not (folder / meta["policy_file"]).is_file():
        return None
    if meta["algorithm"] == "ppo" and importlib.util.find_spec("stable_baselines3") is None:
        return None
    return str(meta["name"]), str(meta["algorithm"])
