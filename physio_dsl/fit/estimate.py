"""``physio fit --method mle``: profiles by maximum likelihood over the logged sets.

Each session's daily pattern is fitted first (:mod:`physio_dsl.fit.patterns`; it does not
use the anchors), giving every set's baseline mean. Then, per cluster (``--by cluster``:
a mixture of three groups fitted by EM, no patient ids needed) or per patient
(``--by patient``: the logs' patient ids), the PE anchors, the heard PE's noise and the
baseline noise maximise the likelihood of :mod:`physio_dsl.fit.likelihood`, with the
baseline latent and the reps censored at the instruction. Clusters are named by
performance (the lowest ``under_1rep + over_1rep``: high performer); a patient is given
the tolerance of the shipped profile whose anchors are nearest.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import PhysioError
from ..schema.patient import PEAnchors
from .exertion import GROUPS
from .likelihood import SetColumns, build_columns
from .mle import GroupParams, fit_group, fit_mixture
from .reading import Session

__all__ = ["SHIPPED_ANCHORS", "MleGroup", "fit_groups"]

# The shipped profiles' anchors (patients/*.yaml, the paper's Table I average PEs): the
# names a fitted patient gets, and the reference the fit's table is printed beside.
SHIPPED_ANCHORS: dict[str, tuple[float, float]] = {
    "high": (1.3, 4.4),
    "average": (1.8, 5.5),
    "low": (2.4, 6.0),
}
_SLUG = re.compile(r"[^a-z0-9_]+")


@dataclass
class MleGroup:
    """One fitted group (a cluster or a patient): its parameters and what they came from."""

    name: str  # the profile id written
    tolerance: str
    params: GroupParams
    sessions: list[str]  # session keys assigned (the most likely group, for clusters)
    share: float  # the mixture weight (1 for a patient)
    under_sets: float  # heard sets that may be under-exerted (responsibility-weighted)
    over_sets: float  # heard sets that may be over-exerted
    label: str | None = None  # the patient id, when fitted per patient


def _counts(cols: SetColumns, weights: np.ndarray) -> tuple[float, float]:
    w = weights[cols.session] * cols.heard
    may_u = (cols.valid & (cols.cu != 0)).any(axis=1)
    may_o = (cols.valid & (cols.co != 0)).any(axis=1)
    return float(w[may_u].sum()), float(w[may_o].sum())


def _slug(text: str) -> str:
    s = _SLUG.sub("_", text.lower()).strip("_")
    s = s if s and s[0].isalpha() else f"patient_{s}"
    return s[:64]


def nearest_tolerance(p: GroupParams) -> str:
    """The tolerance whose shipped anchors are nearest to ``p``'s (Euclidean, PE points)."""
    return min(
        SHIPPED_ANCHORS,
        key=lambda t: math.hypot(
            p.under_1rep - SHIPPED_ANCHORS[t][0], p.over_1rep - SHIPPED_ANCHORS[t][1]
        ),
    )


def fit_groups(
    sessions: list[Session],
    means: list[np.ndarray],
    anchors: PEAnchors,
    by: str,
    noise_sd: float,
) -> list[MleGroup]:
    """The fitted groups: three clusters (``by = "cluster"``) or one per patient id."""
    for s, mu in zip(sessions, means, strict=True):
        if np.isnan([mu[r.set - 1] for r in s.sets]).any():
            raise PhysioError(
                f"{s.file}:{s.first_line}: no candidate pattern covers the {s.n_sets} sets of "
                f"session {s.key} (a per_set curve of another length?)"
            )
    cols = build_columns(sessions, means, anchors)
    files = sorted({s.file for s in sessions})
    where = ", ".join(files[:5]) + (" ..." if len(files) > 5 else "")
    if not cols.heard.any():
        raise PhysioError(f"{where}: no heard PE in any set: the anchors cannot be fitted")
    start = GroupParams(
        (anchors.minimum + anchors.optimal) / 2,
        (anchors.optimal + anchors.maximum) / 2,
        1.0,
        noise_sd,
    )
    out: list[MleGroup] = []
    if by == "patient":
        labels = [s.recorded_patient for s in sessions]
        missing = [s for s, lab in zip(sessions, labels, strict=True) if not lab]
        if missing:
            raise PhysioError(
                f"{missing[0].file}:{missing[0].first_line}: --by patient needs a patient id "
                "on every session (patient, patient_id); this session has none"
            )
        for label in sorted({lab for lab in labels if lab}):
            w = np.array([1.0 if lab == label else 0.0 for lab in labels])
            p = fit_group(cols, w, anchors, start, cycles=8)
            nu, no = _counts(cols, w)
            keys = [s.key for s, lab in zip(sessions, labels, strict=True) if lab == label]
            out.append(MleGroup(_slug(label), nearest_tolerance(p), p, keys, 1.0, nu, no, label))
        return out
    k = len(GROUPS)
    if cols.n_sessions < k:
        raise PhysioError(
            f"{where}: too few sessions for {k} clusters: {cols.n_sessions}; "
            "fit per patient instead (--by patient)"
        )
    mix = fit_mixture(cols, anchors, k, noise_sd)
    best = np.argmax(mix.responsibilities, axis=1)
    for j, tolerance in enumerate(GROUPS):
        w = mix.responsibilities[:, j]
        nu, no = _counts(cols, w)
        keys = [s.key for s, b in zip(sessions, best, strict=True) if b == j]
        out.append(
            MleGroup(
                f"{tolerance}_performer",
                tolerance,
                mix.params[j],
                keys,
                float(mix.weights[j]),
                nu,
                no,
            )
        )
    return out
