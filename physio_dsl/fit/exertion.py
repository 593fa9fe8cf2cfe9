"""The paper's Table I pipeline, and the PE anchors a patient profile needs.

1. **Each set's exertion** (the model's own definition, ``d = instructed - baseline``):
   *over* when fewer reps than instructed were done or the PE is above optimal (beyond the
   tolerance); *under* when more reps than instructed were done, or all of them at a PE
   below optimal; *optimal* otherwise (all of them at a PE within the tolerance of optimal).
   A set with all reps done and no PE heard is not counted.
2. **Each session's exertion** is the class most of its counted sets have (a tie, or none
   counted, is *optimal*). The paper assigned each session a scenario (the robot under- or
   over-instructed on purpose); from a log we can only see what the patient showed.
3. **Per session**: the average achieved reps, as % of instructed, over its sets, and the
   average PE over the sets where one was heard.
4. **k-means** (k = 3, scikit-learn, ``random_state=0``, 10 starts), separately over the
   under- and the over-exertion sessions, on (avg achieved %, 10 x avg PE): both features
   on a 0-100 scale (PE in % of the Borg CR10 range), so neither unit dominates and no
   data-dependent scaling stretches a feature that holds only noise.
5. **Names**: in each class the clusters are ranked by average PE (lowest: high performer,
   then average, then low); the under and over clusters of the same rank form one group.
   In the paper's Table I this order agrees with the order by over-exertion reps.
6. **Anchors**: ``over_1rep`` by least squares over the group's over-exerted sets, whose
   rep difference is seen (``d = instructed - achieved``); ``under_1rep`` by maximum
   likelihood over its under-exerted sets, whose difference is not seen (the patient stops
   at the instruction), summing over the differences the session's fitted pattern allows.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.special import ndtr

from ..errors import PhysioError
from ..schema.patient import PEAnchors
from .reading import Session

__all__ = [
    "CLASSES",
    "GROUPS",
    "Cluster",
    "SessionSummary",
    "classify_set",
    "summarise",
    "cluster_sessions",
    "over_anchor",
    "session_anchor",
    "under_anchor",
]

CLASSES = ("under", "optimal", "over")
GROUPS = ("high", "average", "low")  # performance order, best first
# PE noise (Borg points) tried when fitting under_1rep; the likeliest is kept.
PE_SDS = (0.05, 0.1, 0.2, 0.35, 0.5, 0.75)


def classify_set(
    achieved: int, instructed: int, pe: float | None, optimal: float, tol: float
) -> str | None:
    """``over``, ``under``, ``optimal`` or None (all reps done, no PE heard)."""
    if achieved < instructed or (pe is not None and pe > optimal + tol):
        return "over"
    if achieved > instructed or (pe is not None and pe < optimal - tol):
        return "under"
    return None if pe is None else "optimal"


@dataclass
class SessionSummary:
    """One session's averages and exertion class."""

    session: Session
    exertion: str
    counts: dict[str, int]
    avg_reps_pct: float
    avg_pe: float | None
    cluster: str | None = None  # group name (high / average / low) for under/over sessions
    anchor: float | None = None  # the session's own PE anchor (--features anchors)


def summarise(session: Session, optimal: float, tol: float) -> SessionSummary:
    """Classify a session and average its reps (% of instructed) and PE."""
    counts = dict.fromkeys(CLASSES, 0)
    for r in session.sets:
        c = classify_set(r.achieved, r.instructed, r.pe, optimal, tol)
        if c is not None:
            counts[c] += 1
    top = max(counts.values())
    leaders = [c for c in CLASSES if counts[c] == top]
    exertion = leaders[0] if top > 0 and len(leaders) == 1 else "optimal"
    pct = float(np.mean([100.0 * r.achieved / r.instructed for r in session.sets]))
    pes = [r.pe for r in session.sets if r.pe is not None]
    return SessionSummary(session, exertion, counts, pct, float(np.mean(pes)) if pes else None)


@dataclass
class Cluster:
    """One k-means cluster of under- or over-exertion sessions."""

    exertion: str
    group: str
    members: list[SessionSummary] = field(default_factory=list)

    @property
    def avg_reps_pct(self) -> float:
        return float(np.mean([m.avg_reps_pct for m in self.members]))

    @property
    def avg_pe(self) -> float:
        return float(np.mean([m.avg_pe for m in self.members if m.avg_pe is not None]))


def _files(summaries: list[SessionSummary]) -> str:
    files = sorted({s.session.file for s in summaries})
    return ", ".join(files[:5]) + (" ..." if len(files) > 5 else "")


def cluster_sessions(
    summaries: list[SessionSummary], files: list[str], seed: int = 0, features: str = "paper"
) -> dict[str, list[Cluster]]:
    """k-means (k = 3) within each of the under and over classes, clusters named by rank.

    ``features``: ``paper`` (avg achieved %, 10 x avg PE) or ``anchors`` (10 x the session's
    own PE anchor, see :func:`session_anchor`).
    """
    from sklearn.cluster import KMeans

    out: dict[str, list[Cluster]] = {}
    for exertion in ("under", "over"):
        if features == "anchors":
            members = [s for s in summaries if s.exertion == exertion and s.anchor is not None]
            x = np.array([[10.0 * (s.anchor or 0.0)] for s in members]).reshape(-1, 1)
        else:
            members = [s for s in summaries if s.exertion == exertion and s.avg_pe is not None]
            x = np.array([[s.avg_reps_pct, 10.0 * (s.avg_pe or 0.0)] for s in members])
        distinct = len({tuple(row) for row in x.round(9).tolist()})
        if distinct < 3:
            where = _files(members) if members else ", ".join(files)
            raise PhysioError(
                f"{where}: too few sessions for k = 3: {len(members)} {exertion}-exertion "
                f"session(s) with {'an anchor' if features == 'anchors' else 'a PE'} "
                f"({distinct} distinct); k-means needs at least 3 "
                f"(sessions by exertion: "
                + ", ".join(f"{c} {sum(s.exertion == c for s in summaries)}" for c in CLASSES)
                + ")"
            )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            labels = KMeans(n_clusters=3, random_state=seed, n_init=10).fit(x).labels_
        clusters = [
            [m for m, lab in zip(members, labels, strict=True) if lab == k] for k in range(3)
        ]

        def rank(ms: list[SessionSummary]) -> tuple[float, float]:
            pe = [(m.anchor if features == "anchors" else m.avg_pe) or 0.0 for m in ms]
            return (float(np.mean(pe)), -float(np.mean([m.avg_reps_pct for m in ms])))

        clusters.sort(key=rank)
        named = []
        for group, ms in zip(GROUPS, clusters, strict=True):
            for m in ms:
                m.cluster = group
            named.append(Cluster(exertion, group, ms))
        out[exertion] = named
    return out


def over_anchor(cluster: Cluster, anchors: PEAnchors) -> tuple[float | None, int]:
    """Least-squares ``over_1rep`` from over-exerted sets with a seen difference, and how many.

    ``PE = o (1 - t) + maximum t`` with ``t = (d - 1)/(saturation - 1)``, ``1 <= d < saturation``.
    """
    sat, top = anchors.saturation_reps, anchors.maximum
    num = den = 0.0
    used = 0
    for m in cluster.members:
        for r in m.session.sets:
            d = r.instructed - r.achieved
            if r.pe is None or r.achieved < 2 or not 1 <= d < sat:
                continue  # achieved 1 may be Eq. 1's one-rep case: difference unknown
            t = (d - 1) / (sat - 1)
            w = 1.0 - t
            num += w * (r.pe - top * t)
            den += w * w
            used += 1
    return (num / den if den > 0 else None), used


def under_anchor(
    cluster: Cluster,
    anchors: PEAnchors,
    means: dict[str, np.ndarray],
    noise_sd: float,
    tol: float,
) -> tuple[float | None, int]:
    """Maximum-likelihood ``under_1rep`` from under-exerted sets, and how many were used.

    A set instructed ``i`` reps at PE below optimal had a baseline ``b > i``; its prior is the
    session's fitted pattern, ``P(b) ~ round(mean + noise)``, and its PE is
    ``u (1 - t) + minimum t``, ``t = (b - i - 1)/(saturation - 1)`` (the minimum from
    ``saturation`` on), seen with Gaussian error; ``u`` and that error's sd (one of
    ``PE_SDS``) are fitted together.
    """
    sat, low = anchors.saturation_reps, anchors.minimum
    sd = max(noise_sd, 0.05)
    rows: list[tuple[np.ndarray, np.ndarray, float]] = []  # (weights over k, t over k, pe)
    ks = np.arange(1, sat + 1, dtype=np.float64)  # k = b - i; k = sat stands for "sat or more"
    t = np.minimum((ks - 1) / (sat - 1), 1.0)
    for m in cluster.members:
        mu_all = means.get(m.session.key)
        for r in m.session.sets:
            if r.pe is None or r.achieved != r.instructed or r.pe >= anchors.optimal - tol:
                continue
            mu = float(mu_all[r.set - 1]) if mu_all is not None else float(r.instructed + 1)
            edges = r.instructed + ks - 0.5
            cdf = ndtr((np.append(edges, math.inf) - mu) / sd)
            p = np.diff(cdf)
            p[-1] = 1.0 - cdf[-2]  # k >= sat together
            if p.sum() <= 0:
                p = np.ones_like(p)
            rows.append((p / p.sum(), t, r.pe))
    if not rows:
        return None, 0
    w = np.array([r[0] for r in rows])  # [sets, k]
    pe = np.array([r[2] for r in rows])

    def loglik(u: float, tau: float) -> float:
        pred = u * (1 - t) + low * t  # [k]
        dens = np.exp(-0.5 * ((pe[:, None] - pred[None, :]) / tau) ** 2) / tau  # [sets, k]
        return float(np.log(np.maximum((dens * w).sum(axis=1), 1e-300)).sum())

    best_u, best_ll = low, -math.inf
    for tau in PE_SDS:
        coarse = np.arange(low, anchors.optimal + 1e-9, 0.05)
        lls = [loglik(u, tau) for u in coarse]
        u0 = float(coarse[int(np.argmax(lls))])
        fine = np.arange(max(low, u0 - 0.05), min(anchors.optimal, u0 + 0.05) + 1e-9, 0.002)
        lls = [loglik(u, tau) for u in fine]
        i = int(np.argmax(lls))
        if lls[i] > best_ll:
            best_u, best_ll = float(fine[i]), lls[i]
    return best_u, len(rows)


def session_anchor(
    summary: SessionSummary,
    anchors: PEAnchors,
    means: dict[str, np.ndarray],
    noise_sd: float,
    tol: float,
) -> float | None:
    """The session's own anchor: ``over_1rep`` of an over-exerted session, ``under_1rep`` of
    an under-exerted one (the same estimators as a group's, over this session alone)."""
    one = Cluster(summary.exertion, "", [summary])
    if summary.exertion == "over":
        return over_anchor(one, anchors)[0]
    if summary.exertion == "under":
        return under_anchor(one, anchors, means, noise_sd, tol)[0]
    return None
