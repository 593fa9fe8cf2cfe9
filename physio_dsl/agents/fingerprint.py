"""What must match between a trained policy and the model it runs on, and the config hash."""

from __future__ import annotations

import hashlib
import json
from typing import Any

import numpy as np

from ..compile import CompiledModel
from ..compile.training import TrainingProblem

__all__ = [
    "spec_fingerprint",
    "spec_differences",
    "config_hash",
    "canonical_json",
    "training_session",
]


def spec_fingerprint(model: CompiledModel) -> dict[str, Any]:
    """The model's state encoding and action grid as plain JSON data.

    Two models with equal fingerprints give the same state code and the same action for
    the same history, so a policy trained on one runs correctly on the other.
    """
    st = model.state
    out: dict[str, Any] = {
        "features": list(model.feature_names),
        "cardinalities": [int(c) for c in np.asarray(st.card)],
        "n_states": int(st.n_states),
        "actions": [round(float(a), 6) for a in np.asarray(model.actions)],
    }
    # A declared feature has a stride (the compiled state says which are declared).
    if st.avg_stride != 0:
        out["avg_reps"] = {
            "window": int(st.avg_window),
            "low_pct": float(st.avg_low),
            "bin_pct": float(st.avg_bin),
            "n_bins": int(st.avg_n_bins),
            "start_pct": float(st.avg_start),
        }
    if st.pe_stride != 0:
        out["pe_edges"] = [float(e) for e in np.asarray(st.pe_edges)]
    if st.carried_stride != 0:
        out["carried_edges"] = [float(e) for e in np.asarray(st.carried_edges)]
    if st.rom_stride != 0:
        out["rom_edges"] = [float(e) for e in np.asarray(st.rom_edges)]
    return out


def spec_differences(trained: dict[str, Any], current: dict[str, Any]) -> list[str]:
    """Plain-language differences between two fingerprints (empty when they match)."""
    labels = {
        "features": "state features",
        "cardinalities": "feature sizes (codes per feature; the set feature follows the plan)",
        "n_states": "number of states",
        "actions": "action grid",
        "avg_reps": "avg_reps bins",
        "pe_edges": "last_pe_band edges",
        "carried_edges": "last_session_pe edges",
        "rom_edges": "last_rom_band edges",
    }
    diffs = []
    for key, label in labels.items():
        if trained.get(key) != current.get(key):
            diffs.append(f"{label}: trained {trained.get(key)}, here {current.get(key)}")
    return diffs


def canonical_json(data: Any) -> str:
    """Compact JSON with sorted keys: the same data always gives the same text."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def training_session(problem: TrainingProblem) -> dict[str, Any]:
    """The parts of the training plan that shape what is learned: the session itself.

    Its name, texts and ``evaluate`` block (cohort, policies, episodes, seed, perception)
    are left out: editing them must not force a retrain of a cached policy.
    """
    plan = problem.plan.plan
    return {
        "phases": list(plan.phases),
        "blocks": list(plan.blocks),
        "sets_per_block": plan.sets_per_block,
        "goal_reps": plan.goal_per_set(),
        "feedback": plan.feedback,
    }


# Fields added after trained policies were cached: left out of the hash while unset, so a
# config that does not use them hashes as it did (and its cached policy is found again).
_LATER_PATIENT_FIELDS = ("pain", "rom")
_LATER_SAFETY_FIELDS = ("stop_if_pain", "on_pain")


def _without_unset(data: dict[str, Any], names: tuple[str, ...]) -> dict[str, Any]:
    return {k: v for k, v in data.items() if not (k in names and v is None)}


def _plan_dump(data: dict[str, Any]) -> dict[str, Any]:
    safety = data.get("safety")
    if isinstance(safety, dict):
        data = {**data, "safety": _without_unset(safety, _LATER_SAFETY_FIELDS)}
    return data


def config_hash(resolved_config: dict[str, Any], problem: TrainingProblem) -> str:
    """sha256 of the canonical resolved config plus everything it resolved to.

    File locations are left out (the resolved config's ``train`` paths are relative to
    wherever the artifact is written); the plan, patients, patterns and the state/action
    fingerprint are hashed by content instead, so the hash names what was trained on.
    """
    config = {k: v for k, v in resolved_config.items() if k != "train"}
    train = {
        k: v
        for k, v in resolved_config.get("train", {}).items()
        if k not in ("plan", "patients", "patterns", "course")
    }
    payload = {
        "config": config,
        "train": train,
        "plan": training_session(problem),
        "patients": [
            _without_unset(p.model_dump(mode="json"), _LATER_PATIENT_FIELDS)
            for p in problem.patients
        ],
        "patterns": [p.model_dump(mode="json") for p in problem.patterns],
        "spec": spec_fingerprint(problem.model),
    }
    if problem.course is not None:
        # The training contexts come from simulating the course: its rules, and its stage
        # plans and rewards (of a plan's evaluate block only the noise and perception the
        # course plays with: its policies, episodes and seed do not shape the contexts).
        course = problem.course
        payload["course"] = {
            "course": course.course.model_dump(mode="json"),
            "stages": [
                {
                    **_plan_dump(s.plan.model_dump(mode="json", exclude={"evaluate"})),
                    "noise_sd": s.plan.evaluate.noise_sd,
                    "perception": s.plan.evaluate.model_dump(mode="json")["perception"],
                }
                for s in course.stages
            ],
            "rewards": [s.reward.model_dump(mode="json") for s in course.stages],
        }
    return hashlib.sha256(canonical_json(payload).encode()).hexdigest()
