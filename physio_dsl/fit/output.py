"""What ``physio fit`` writes: patient YAML files, fit.json, sessions.csv and fit.md."""

from __future__ import annotations

import csv
import io
import json
import os
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from ..atomic import write_text_atomic
from .estimate import SHIPPED_ANCHORS, MleGroup
from .exertion import GROUPS
from .pipeline import DEFAULT_ANCHORS, FitResult, GroupFit

__all__ = [
    "PAPER_TABLE_I",
    "anchors_markdown",
    "fit_date",
    "result_json",
    "patient_yaml",
    "write_outputs",
]

# The paper's Table I: (under avg reps %, under avg PE, over avg reps %, over avg PE).
PAPER_TABLE_I: dict[str, tuple[float, float, float, float]] = {
    "high": (106.3, 1.3, 86.9, 4.4),
    "average": (115.9, 1.8, 52.9, 5.5),
    "low": (102.4, 2.4, 17.8, 6.0),
}
TITLES = {"high": "High performer", "average": "Average performer", "low": "Low performer"}


def fit_date() -> str:
    """The fit's UTC time (``SOURCE_DATE_EPOCH`` fixes it, for reproducible files)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = datetime.fromtimestamp(int(epoch), UTC) if epoch else datetime.now(UTC)
    return when.strftime("%Y-%m-%dT%H:%M:%SZ")


def _r(x: float, n: int = 3) -> float:
    return round(float(x), n)


def _group_json(g: GroupFit) -> dict[str, Any]:
    return {
        "tolerance": g.tolerance,
        "patient": g.patient_id,
        "under": {
            "sessions": len(g.under.members),
            "avg_reps_pct": _r(g.under.avg_reps_pct, 2),
            "avg_pe": _r(g.under.avg_pe),
        },
        "over": {
            "sessions": len(g.over.members),
            "avg_reps_pct": _r(g.over.avg_reps_pct, 2),
            "avg_pe": _r(g.over.avg_pe),
        },
        "pe": {
            "under_1rep": _r(g.under_1rep),
            "over_1rep": _r(g.over_1rep),
            "under_sets": g.under_sets,
            "over_sets": g.over_sets,
            "under_from": g.under_source,
            "over_from": g.over_source,
        },
    }


def _mle_group_json(g: MleGroup) -> dict[str, Any]:
    p = g.params
    return {
        "tolerance": g.tolerance,
        "patient": g.name,
        "label": g.label,
        "sessions": len(g.sessions),
        "share": _r(g.share, 4),
        "pe": {
            "under_1rep": _r(p.under_1rep),
            "over_1rep": _r(p.over_1rep),
            "pe_sd": _r(p.pe_sd),
            "under_sets": _r(g.under_sets, 1),
            "over_sets": _r(g.over_sets, 1),
        },
        "noise_sd": _r(p.noise_sd),
    }


def _settings_json(result: FitResult) -> dict[str, Any]:
    s = result.settings
    if s.method == "mle":
        return {
            "method": "mle",
            "by": s.by,
            "noise_sd": s.noise_sd,
            "pe_tolerance": s.pe_tolerance,
        }
    return {
        "method": "table-i",
        "noise_sd": s.noise_sd,
        "pe_tolerance": s.pe_tolerance,
        "kmeans": {"k": 3, "random_state": s.seed, "n_init": 10},
        "features": (
            ["avg achieved reps, % of instructed", "10 x avg PE"]
            if s.features == "paper"
            else ["10 x the session's own PE anchor"]
        ),
    }


def result_json(result: FitResult, date: str, command: str) -> dict[str, Any]:
    """The fit as one JSON document (fit.json, and ``--json`` on stdout)."""
    s = result.settings
    sessions = []
    for summ in result.summaries:
        f = result.pattern_fits[summ.session.key]
        ru = result.runner_up.get(summ.session.key)
        sessions.append(
            {
                "session": summ.session.key,
                "file": summ.session.file,
                "sets": len(summ.session.sets),
                "exertion": summ.exertion,
                "set_counts": summ.counts,
                "avg_reps_pct": _r(summ.avg_reps_pct, 2),
                "avg_pe": None if summ.avg_pe is None else _r(summ.avg_pe),
                "cluster": summ.cluster,
                "anchor": None if summ.anchor is None else _r(summ.anchor),
                "pattern": f.pattern,
                "params": f.params,
                "loglik": _r(f.loglik),
                "runner_up": None if ru is None else ru.pattern,
                "margin": None if ru is None else _r((ru.bic - f.bic) / 2),
                "recorded_patient": summ.session.recorded_patient,
                "recorded_pattern": summ.session.recorded_pattern,
            }
        )
    doc: dict[str, Any] = {
        "command": command,
        "date": date,
        "inputs": result.inputs,
        "settings": _settings_json(result),
        "sessions_total": len(result.summaries),
        "exertion": result.exertion_counts,
    }
    if s.method == "mle":
        return {
            **doc,
            "groups": [_mle_group_json(g) for g in result.mle],
            "shipped_anchors": {
                t: {"under_1rep": u, "over_1rep": o} for t, (u, o) in SHIPPED_ANCHORS.items()
            },
            "pattern_mix": result.pattern_mix,
            "recorded": _recorded(sessions),
            "sessions": sessions,
        }
    return {
        **doc,
        "groups": [_group_json(g) for g in result.groups],
        "paper_table_i": {
            k: dict(zip(("under_reps_pct", "under_pe", "over_reps_pct", "over_pe"), v, strict=True))
            for k, v in PAPER_TABLE_I.items()
        },
        "pattern_mix": result.pattern_mix,
        "recorded": _recorded(sessions),
        "sessions": sessions,
    }


def _recorded(sessions: list[dict[str, Any]]) -> dict[str, Any] | None:
    """How the fit compares with the patient and pattern labels the logs carry (simulated
    data), or None when they carry none. Never used by the fit itself."""
    labelled = [s for s in sessions if s["recorded_pattern"] is not None]
    if not labelled:
        return None
    hits = sum(s["pattern"] == s["recorded_pattern"] for s in labelled)
    table: dict[str, Any] = {}
    for patient in sorted({s["recorded_patient"] for s in labelled if s["recorded_patient"]}):
        row: dict[str, Any] = {}
        for ex in ("under", "over"):
            ms = [s for s in labelled if s["recorded_patient"] == patient and s["exertion"] == ex]
            pes = [s["avg_pe"] for s in ms if s["avg_pe"] is not None]
            row[ex] = {
                "sessions": len(ms),
                "avg_reps_pct": _r(sum(s["avg_reps_pct"] for s in ms) / len(ms), 2) if ms else None,
                "avg_pe": _r(sum(pes) / len(pes)) if pes else None,
            }
        table[patient] = row
    clusters: dict[str, Any] = {}
    for s in labelled:
        if s["cluster"] is None or s["recorded_patient"] is None:
            continue
        cell = clusters.setdefault(s["cluster"], {}).setdefault(s["exertion"], {})
        cell[s["recorded_patient"]] = cell.get(s["recorded_patient"], 0) + 1
    return {
        "sessions": len(labelled),
        "pattern_accuracy": _r(hits / len(labelled), 4),
        "table_i": table,
        "clusters": clusters,
    }


def patient_yaml(g: GroupFit, result: FitResult, date: str, command: str) -> str:
    """A ``kind: patient`` file for one group, its provenance in the comment header."""
    a = DEFAULT_ANCHORS
    files = "\n".join(
        f"#   {i['file']}  ({i['sessions']} sessions, {i['sets']} sets, sha256 {i['sha256'][:16]})"
        for i in result.inputs
    )
    ex = result.exertion_counts
    title = TITLES[g.tolerance]
    desc = (
        f'Exertion tolerance "{g.tolerance}", fitted by physio fit from '
        f"{len(result.summaries)} logged sessions. Under-exerted sessions "
        f"({len(g.under.members)}): {g.under.avg_reps_pct:.1f}% of instructed reps achieved, "
        f"average PE {g.under.avg_pe:.2f}. Over-exerted sessions ({len(g.over.members)}): "
        f"{g.over.avg_reps_pct:.1f}% achieved, average PE {g.over.avg_pe:.2f}."
    )
    how_u = (
        f"fitted from {g.under_sets} under-exerted sets"
        if g.under_source == "fitted"
        else "no usable set: the cluster's average PE"
    )
    how_o = (
        f"fitted from {g.over_sets} over-exerted sets"
        if g.over_source == "fitted"
        else "no usable set: the cluster's average PE"
    )
    return (
        f"# {title} - fitted by `physio fit` (docs/fitting.md) on {date}.\n"
        f"# Command: {command}\n"
        "# Input logs:\n"
        f"{files}\n"
        f"# Sessions: {len(result.summaries)} ({ex['under']} under-, {ex['optimal']} optimal, "
        f"{ex['over']} over-exertion); k-means k = 3 (random_state {result.settings.seed}) "
        "within the under and the over sessions,\n"
        f"# over {_features_words(result.settings.features)};\n"
        "# clusters ranked by average PE and named by performance (the paper's Table I).\n"
        f"# Baseline noise assumed: {result.settings.noise_sd} reps; PE within "
        f"{result.settings.pe_tolerance} of {a.optimal} counts as optimal.\n"
        "kind: patient\n"
        f"id: {g.patient_id}\n"
        f"title: {title} (fitted)\n"
        f"description: {json.dumps(desc)}\n"
        f"tolerance: {g.tolerance}\n"
        "pe:\n"
        f"  under_1rep: {g.under_1rep:.3f}    # {how_u}\n"
        f"  over_1rep: {g.over_1rep:.3f}     # {how_o}\n"
        f"  saturation_reps: {a.saturation_reps}\n"
        f"  optimal: {a.optimal}\n"
        f"noise_sd: {result.settings.noise_sd}\n"
    )


def mle_patient_yaml(g: MleGroup, result: FitResult, date: str, command: str) -> str:
    """A ``kind: patient`` file for one maximum-likelihood group, provenance in the header."""
    a = DEFAULT_ANCHORS
    p = g.params
    files = "\n".join(
        f"#   {i['file']}  ({i['sessions']} sessions, {i['sets']} sets, sha256 {i['sha256'][:16]})"
        for i in result.inputs
    )
    title = TITLES[g.tolerance] if g.label is None else f"Patient {g.label}"
    if g.label is None:
        who = (
            f"cluster {g.tolerance!r} of a mixture of three groups over "
            f"{len(result.summaries)} sessions (EM; {len(g.sessions)} sessions most likely "
            f"in it, weight {g.share:.3f})"
        )
    else:
        who = (
            f"patient {g.label!r}'s {len(g.sessions)} sessions; tolerance: the shipped "
            "profile with the nearest anchors"
        )
    desc = (
        f"Fitted by physio fit (maximum likelihood over the logged sets) from {who}. "
        f"Heard PE noise sd {p.pe_sd:.3f} Borg points."
    )
    return (
        f"# {title} - fitted by `physio fit` (docs/fitting.md) on {date}.\n"
        f"# Command: {command}\n"
        "# Input logs:\n"
        f"{files}\n"
        "# Method: maximum likelihood over every logged set, the baseline latent (each\n"
        "# session's fitted pattern x goal, noise_sd below) and the reps censored at the\n"
        "# instruction (docs/fitting.md, Maximum likelihood).\n"
        f"# Group: {who}.\n"
        "kind: patient\n"
        f"id: {g.name}\n"
        f"title: {title} (fitted)\n"
        f"description: {json.dumps(desc)}\n"
        f"tolerance: {g.tolerance}\n"
        "pe:\n"
        f"  under_1rep: {p.under_1rep:.3f}    # from {g.under_sets:.0f} heard sets that may be "
        "under-exerted\n"
        f"  over_1rep: {p.over_1rep:.3f}     # from {g.over_sets:.0f} heard sets that may be "
        "over-exerted\n"
        f"  saturation_reps: {a.saturation_reps}\n"
        f"  optimal: {a.optimal}\n"
        f"noise_sd: {p.noise_sd:.3f}\n"
    )


def _features_words(features: str) -> str:
    if features == "anchors":
        return "each session's own PE anchor (--features anchors)"
    return "(avg achieved reps %, 10 x avg PE) as the paper"


def _sessions_csv(doc: dict[str, Any]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = [
        "session",
        "file",
        "sets",
        "exertion",
        "avg_reps_pct",
        "avg_pe",
        "cluster",
        "anchor",
        "pattern",
        "params",
        "loglik",
        "runner_up",
        "margin",
        "recorded_patient",
        "recorded_pattern",
    ]
    w.writerow(cols)
    for s in doc["sessions"]:
        row = dict(s)
        row["params"] = json.dumps(s["params"], sort_keys=True) if s["params"] else ""
        w.writerow(["" if row[c] is None else row[c] for c in cols])
    return buf.getvalue()


def anchors_markdown(doc: dict[str, Any]) -> list[str]:
    """The fitted anchors and noises beside the shipped profiles', as markdown lines."""
    lines = [
        "| group | sessions | anchor | shipped | fitted | error |",
        "|---|---:|---|---:|---:|---:|",
    ]
    shipped = doc["shipped_anchors"]
    for g in doc["groups"]:
        name = g["patient"] if g["label"] is None else f"{g['label']} ({g['tolerance']})"
        ref = shipped[g["tolerance"]]
        for anchor in ("under_1rep", "over_1rep"):
            fitted = g["pe"][anchor]
            lines.append(
                f"| {name} | {g['sessions']} | `{anchor}` | {ref[anchor]:.2f} | {fitted:.3f} | "
                f"{fitted - ref[anchor]:+.3f} |"
            )
        lines.append(
            f"| {name} | {g['sessions']} | `noise_sd` | 0.50 | {g['noise_sd']:.3f} | "
            f"{g['noise_sd'] - 0.5:+.3f} |"
        )
        lines.append(
            f"| {name} | {g['sessions']} | PE sd (heard) | - | {g['pe']['pe_sd']:.3f} | - |"
        )
    return lines


def table_i_markdown(doc: dict[str, Any]) -> list[str]:
    """Table I of the fit beside the paper's, as markdown lines."""
    lines = [
        "| group | under: avg reps | under: avg PE | over: avg reps | over: avg PE | "
        "sessions (under / over) | `under_1rep` | `over_1rep` | paper: under reps / PE | "
        "paper: over reps / PE |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for g in doc["groups"]:
        p = PAPER_TABLE_I[g["tolerance"]]
        lines.append(
            f"| {TITLES[g['tolerance']]} | {g['under']['avg_reps_pct']:.1f}% | "
            f"{g['under']['avg_pe']:.2f} | {g['over']['avg_reps_pct']:.1f}% | "
            f"{g['over']['avg_pe']:.2f} | {g['under']['sessions']} / {g['over']['sessions']} | "
            f"{g['pe']['under_1rep']:.2f} | {g['pe']['over_1rep']:.2f} | "
            f"{p[0]}% / {p[1]} | {p[2]}% / {p[3]} |"
        )
    return lines


def mix_markdown(doc: dict[str, Any]) -> list[str]:
    """The pattern mix (sessions per fitted pattern, by exertion) as markdown lines."""
    lines = ["| pattern | sessions | under | optimal | over |", "|---|---:|---:|---:|---:|"]
    for pid, n in doc["pattern_mix"].items():
        by = {c: 0 for c in ("under", "optimal", "over")}
        for s in doc["sessions"]:
            if s["pattern"] == pid:
                by[s["exertion"]] += 1
        lines.append(f"| `{pid}` | {n} | {by['under']} | {by['optimal']} | {by['over']} |")
    return lines


def recorded_markdown(doc: dict[str, Any]) -> list[str]:
    """Against the logs' own labels (simulated data): pattern accuracy, recorded Table I."""
    rec = doc.get("recorded")
    if not rec:
        return []
    lines = [
        "## Against the labels in the logs",
        "",
        f"Pattern recovered on {rec['pattern_accuracy']:.1%} of {rec['sessions']} sessions.",
        "",
        "| recorded patient | under: sessions | under: avg reps | under: avg PE | "
        "over: sessions | over: avg reps | over: avg PE |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]

    def cell(v: float | None, fmt: str) -> str:
        return "-" if v is None else format(v, fmt)

    for patient, row in rec["table_i"].items():
        u, o = row["under"], row["over"]
        lines.append(
            f"| `{patient}` | {u['sessions']} | {cell(u['avg_reps_pct'], '.1f')} | "
            f"{cell(u['avg_pe'], '.2f')} | {o['sessions']} | {cell(o['avg_reps_pct'], '.1f')} | "
            f"{cell(o['avg_pe'], '.2f')} |"
        )
    lines += ["", "| cluster | exertion | recorded patients |", "|---|---|---|"]
    for group in GROUPS:
        for ex, counts in sorted(rec["clusters"].get(group, {}).items()):
            who = ", ".join(f"{p} {n}" for p, n in sorted(counts.items()))
            lines.append(f"| {group} | {ex} | {who} |")
    lines.append("")
    return lines


def write_outputs(result: FitResult, out: Path, command: str, date: str) -> dict[str, Any]:
    """Write every output file into ``out`` and return the JSON document: a profile YAML
    per fitted patient, ``fit.json``, ``sessions.csv`` and ``fit.md``."""
    doc = result_json(result, date, command)
    out.mkdir(parents=True, exist_ok=True)
    if result.settings.method == "mle":
        profiles = {g.name: mle_patient_yaml(g, result, date, command) for g in result.mle}
        how = f"Maximum likelihood over the sets, by {result.settings.by}."
        fitted = [
            "## PE anchors and noise (fitted, beside the shipped profiles)",
            "",
            *anchors_markdown(doc),
        ]
    else:
        profiles = {g.patient_id: patient_yaml(g, result, date, command) for g in result.groups}
        how = f"Baseline noise {result.settings.noise_sd} reps."
        fitted = ["## Table I (fitted, beside the paper's)", "", *table_i_markdown(doc)]
    for name, text in profiles.items():
        write_text_atomic(out / f"{name}.yaml", text)
    write_text_atomic(out / "fit.json", json.dumps(doc, indent=2, allow_nan=False) + "\n")
    write_text_atomic(out / "sessions.csv", _sessions_csv(doc))
    ex = doc["exertion"]
    md = [
        "# physio fit",
        "",
        f"{date}; `{command}`",
        "",
        f"{doc['sessions_total']} sessions: {ex['under']} under-, {ex['optimal']} optimal, "
        f"{ex['over']} over-exertion. {how}",
        "",
        *fitted,
        "",
        "## Pattern mix",
        "",
        *mix_markdown(doc),
        "",
        *recorded_markdown(doc),
    ]
    write_text_atomic(out / "fit.md", "\n".join(md))
    if result.settings.method != "mle":
        assert [g.tolerance for g in result.groups] == list(GROUPS)
    return doc
