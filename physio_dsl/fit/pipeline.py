"""``physio fit``: patient profiles and pattern mix from logged sessions (see docs/fitting.md)."""

from __future__ import annotations

import hashlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidDocument, PhysioError, Problem
from ..loader import display_path, load_document
from ..loader.bundle import sort_patterns
from ..loader.session_logs import log_file
from ..loader.shipped import shipped_path
from ..loader.validate import yaml_files_under
from ..schema.patient import PEAnchors
from ..schema.pattern import PerformancePattern
from .estimate import MleGroup, fit_groups
from .exertion import (
    CLASSES,
    GROUPS,
    Cluster,
    SessionSummary,
    cluster_sessions,
    over_anchor,
    session_anchor,
    summarise,
    under_anchor,
)
from .patterns import PatternFit, fit_pattern, multipliers
from .reading import Session, read_logs

__all__ = ["FitSettings", "GroupFit", "FitResult", "load_patterns", "fit_logs", "rank_patterns"]

# The product's default anchors, whose optimal/saturation/minimum/maximum the fit keeps.
DEFAULT_ANCHORS = PEAnchors(under_1rep=1.0, over_1rep=5.0)


@dataclass(frozen=True)
class FitSettings:
    """Settings of a fit, each a ``physio fit`` option (whose declaration holds the default)."""

    noise_sd: float
    pe_tolerance: float
    seed: int
    features: str  # "paper" or "anchors": k-means over each session's own PE anchor
    method: str  # "mle" or "table-i": the paper's pipeline (k-means, then the anchors)
    by: str  # mle: "cluster" (a mixture of three groups) or "patient" (by id)


@dataclass
class GroupFit:
    """One fitted exertion tolerance group: its under and over clusters and PE anchors."""

    tolerance: str
    under: Cluster
    over: Cluster
    under_1rep: float
    over_1rep: float
    under_sets: int
    over_sets: int
    under_source: str  # "fitted" or "average PE" (no usable set)
    over_source: str

    @property
    def patient_id(self) -> str:
        return f"{self.tolerance}_performer"


@dataclass
class FitResult:
    """Everything a fit found, ready to be written."""

    settings: FitSettings
    inputs: list[dict[str, Any]]
    summaries: list[SessionSummary]
    groups: list[GroupFit]
    patterns: list[str]
    pattern_fits: dict[str, PatternFit]  # by session key
    runner_up: dict[str, PatternFit | None] = field(default_factory=dict)
    mle: list[MleGroup] = field(default_factory=list)  # method "mle": the fitted groups

    @property
    def exertion_counts(self) -> dict[str, int]:
        c = Counter(s.exertion for s in self.summaries)
        return {k: c.get(k, 0) for k in CLASSES}

    @property
    def pattern_mix(self) -> dict[str, int]:
        c = Counter(f.pattern for f in self.pattern_fits.values())
        return {p: c.get(p, 0) for p in self.patterns}


def load_patterns(folder: Path | None) -> list[PerformancePattern]:
    """The candidate curves: every ``kind: pattern`` file in ``folder`` (default: shipped)."""
    root = folder if folder is not None else shipped_path("patients/patterns")
    if not root.is_dir():
        raise PhysioError(f"{display_path(root)}: not a folder of pattern YAML files")
    files = yaml_files_under(root)
    problems: list[Problem] = []
    patterns: list[PerformancePattern] = []
    for f in files:
        try:
            model = load_document(f, expected="pattern").model
        except InvalidDocument as exc:
            problems.extend(exc.problems)
            continue
        assert isinstance(model, PerformancePattern)
        patterns.append(model)
    if problems:
        raise InvalidDocument(problems)
    if not patterns:
        raise PhysioError(f"{display_path(root)}: no pattern YAML files (kind: pattern) in it")
    ids = Counter(p.id for p in patterns)
    dup = [i for i, n in ids.items() if n > 1]
    if dup:
        raise PhysioError(f"{display_path(root)}: pattern id(s) {', '.join(dup)} declared twice")
    return sort_patterns(patterns)


def _digest(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def rank_patterns(
    session: Session, patterns: list[PerformancePattern], noise_sd: float, pe_tolerance: float
) -> tuple[list[PatternFit], np.ndarray]:
    """``session``'s fit of every candidate pattern, most likely first (by BIC; declaration
    order breaks ties), and each set's baseline mean under the best (goal x multiplier;
    NaN where the pattern does not cover the set)."""
    optimal = DEFAULT_ANCHORS.optimal
    fits = [fit_pattern(p, session, noise_sd, optimal, pe_tolerance) for p in patterns]
    ranked = sorted(fits, key=lambda f: f.bic)
    best = next(p for p in patterns if p.id == ranked[0].pattern)
    m = multipliers(best, ranked[0].params, session.n_sets)
    means = np.full(session.n_sets, np.nan)
    if m is not None:
        for r in session.sets:
            means[r.set - 1] = r.goal * m[r.set - 1]
    return ranked, means


def fit_logs(
    paths: list[Path], patterns: list[PerformancePattern], settings: FitSettings
) -> FitResult:
    """Read the logs, fit every session's pattern, then the profiles: by maximum likelihood
    over the sets (``method="mle"``) or by the paper's Table I pipeline (``"table-i"``)."""
    if not paths:
        raise PhysioError("no log files given")
    sessions = read_logs(paths)
    files = [display_path(p) for p in paths]
    anchors = DEFAULT_ANCHORS
    tol = settings.pe_tolerance
    summaries = [summarise(s, anchors.optimal, tol) for s in sessions]

    fits: dict[str, PatternFit] = {}
    runner: dict[str, PatternFit | None] = {}
    means: dict[str, np.ndarray] = {}
    for s in sessions:
        ranked, means[s.key] = rank_patterns(s, patterns, settings.noise_sd, tol)
        fits[s.key] = ranked[0]
        runner[s.key] = ranked[1] if len(ranked) > 1 else None
    inputs = _inputs(paths, sessions)
    if settings.method == "mle":
        mle = fit_groups(
            sessions, [means[s.key] for s in sessions], anchors, settings.by, settings.noise_sd
        )
        for g in mle:
            names = set(g.sessions)
            for summ in summaries:
                if summ.session.key in names:
                    summ.cluster = g.name if settings.by == "patient" else g.tolerance
        return FitResult(
            settings, inputs, summaries, [], [p.id for p in patterns], fits, runner, mle
        )
    if settings.features == "anchors":
        for summ in summaries:
            summ.anchor = session_anchor(summ, anchors, means, settings.noise_sd, tol)
    clusters = cluster_sessions(summaries, files, settings.seed, settings.features)

    groups: list[GroupFit] = []
    for k, tolerance in enumerate(GROUPS):
        under, over = clusters["under"][k], clusters["over"][k]
        u, nu = under_anchor(under, anchors, means, settings.noise_sd, tol)
        o, no = over_anchor(over, anchors)
        u_src = "fitted" if u is not None else "average PE"
        o_src = "fitted" if o is not None else "average PE"
        u_val = u if u is not None else under.avg_pe
        o_val = o if o is not None else over.avg_pe
        # The profile's order: minimum <= under_1rep <= optimal <= over_1rep <= maximum.
        u_val = float(min(max(u_val, anchors.minimum), anchors.optimal))
        o_val = float(min(max(o_val, anchors.optimal), anchors.maximum))
        groups.append(GroupFit(tolerance, under, over, u_val, o_val, nu, no, u_src, o_src))
    return FitResult(settings, inputs, summaries, groups, [p.id for p in patterns], fits, runner)


def _inputs(paths: list[Path], sessions: list[Session]) -> list[dict[str, Any]]:
    """Each input file with its digest and how many sessions and sets it held."""
    inputs = []
    for given in paths:
        p = log_file(given)  # a folder (physio serve, physio course): the file of its sets
        shown = display_path(p)
        keys = [s for s in sessions if s.file == shown]
        inputs.append(
            {
                "file": shown,
                "sha256": _digest(p),
                "sessions": len(keys),
                "sets": sum(len(s.sets) for s in keys),
            }
        )
    return inputs
