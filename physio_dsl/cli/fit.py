"""``physio fit``: patient profiles and the pattern mix from logged sessions.

The command is declared here (``commands.py`` imports this module to register it); like
every command it imports its work (scikit-learn, numpy, the fit package) only when it runs.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import typer

from .application import app
from .options import NOISE_SD_MAX, json_option, logs_argument, out_folder_option, seed_option


@app.command()
def fit(
    logs: list[Path] = logs_argument(),
    out: Path = out_folder_option("the patient YAML files, fit.json, sessions.csv, fit.md"),
    patterns: Path | None = typer.Option(
        None, "--patterns", help="Folder of pattern YAML files to choose from (default: shipped)."
    ),
    noise_sd: float = typer.Option(
        0.5,
        "--baseline-noise",
        min=0.0,
        max=NOISE_SD_MAX,
        help="The baseline noise (sd, in reps) the patterns are fitted with and the profiles "
        "get as noise_sd.",
    ),
    pe_tolerance: float = typer.Option(
        0.5,
        "--pe-tolerance",
        min=0.0,
        max=5.0,
        help="A PE this close to optimal (3) counts as optimal exertion.",
    ),
    features: str = typer.Option(
        "paper",
        "--features",
        help="What k-means clusters: paper (avg achieved %, avg PE of each session, as Table "
        "I) or anchors (each session's own PE anchor; for sessions that differ in pattern or "
        "policy).",
    ),
    method: str = typer.Option(
        "mle",
        "--method",
        help="mle (the PE anchors, PE noise and baseline noise by maximum likelihood over "
        "the sets) or table-i (the paper's pipeline: k-means k = 3 over session averages).",
    ),
    by: str = typer.Option(
        "cluster",
        "--by",
        help="With --method mle: cluster (a mixture of three groups, no patient ids needed) "
        "or patient (one profile per patient id in the logs).",
    ),
    seed: int = seed_option("k-means random_state (taken modulo 2**32)", default=None),
    json_out: bool = json_option("the fit"),
) -> None:
    """Fit patient profiles (by maximum likelihood over the sets, or the paper's Table I
    pipeline) and each session's daily pattern from logged sessions.

    Writes DIR/low_performer.yaml, average_performer.yaml, high_performer.yaml, fit.json,
    sessions.csv and fit.md (docs/fitting.md). Bad input is one line naming the file, line
    and column; exit 1.
    """
    run_fit(logs, out, patterns, noise_sd, pe_tolerance, features, seed, json_out, method, by)


def run_fit(
    logs: list[Path],
    out: Path,
    patterns: Path | None,
    noise_sd: float,
    pe_tolerance: float,
    features: str,
    seed: int,
    json_out: bool,
    method: str = "mle",
    by: str = "cluster",
) -> None:
    """Fit and write the outputs; print Table I and the pattern mix on stderr."""
    from ..errors import PhysioError
    from .console import print_json, say

    try:
        import sklearn  # noqa: F401
    except ImportError:
        raise PhysioError("physio fit needs scikit-learn: pip install 'physio-dsl[fit]'") from None
    from ..fit import FitSettings, fit_logs, load_patterns
    from ..fit.output import (
        anchors_markdown,
        fit_date,
        mix_markdown,
        table_i_markdown,
        write_outputs,
    )

    if features not in ("paper", "anchors"):
        raise PhysioError(f"--features is paper or anchors, got {features!r}")
    if method not in ("mle", "table-i"):
        raise PhysioError(f"--method is mle or table-i, got {method!r}")
    if by not in ("cluster", "patient"):
        raise PhysioError(f"--by is cluster or patient, got {by!r}")
    candidates = load_patterns(patterns)
    settings = FitSettings(
        noise_sd=noise_sd,
        pe_tolerance=pe_tolerance,
        seed=seed % 2**32,
        features=features,
        method=method,
        by=by,
    )
    result = fit_logs(logs, candidates, settings)
    argv = [str(p) for p in logs] + ["--out", str(out)]
    if patterns is not None:
        argv += ["--patterns", str(patterns)]
    argv += ["--baseline-noise", f"{noise_sd:g}", "--pe-tolerance", f"{pe_tolerance:g}"]
    argv += ["--method", method]
    argv += ["--by", by] if method == "mle" else ["--features", features, "--seed", str(seed)]
    command = "physio fit " + " ".join(shlex.quote(a) for a in argv)
    doc = write_outputs(result, out, command, fit_date())
    ex = doc["exertion"]
    say(
        f"{doc['sessions_total']} session(s): {ex['under']} under-, {ex['optimal']} optimal, "
        f"{ex['over']} over-exertion"
    )
    if method == "mle":
        say(f"PE anchors by maximum likelihood (by {by}), beside the shipped profiles:")
        for line in anchors_markdown(doc):
            say(line)
    else:
        say("Table I, fitted beside the paper's:")
        for line in table_i_markdown(doc):
            say(line)
    say("Pattern mix (sessions per fitted pattern):")
    for line in mix_markdown(doc):
        say(line)
    say(
        ("wrote", "green"),
        f" {', '.join(g['patient'] + '.yaml' for g in doc['groups'])}, fit.json, "
        f"sessions.csv, fit.md -> {out}",
    )
    if json_out:
        print_json(doc)
