"""``physio fit``: the round trip (simulate a known cohort, fit it, recover it) and formats.

The round trip follows docs/fitting.md: the shipped patients on steady days (struggling
day: over-exerted by the fixed instruction of 7 reps, good day: under-exerted, linear:
optimal), the `fixed` policy, PE heard after every set, 60-set sessions. The fit must recover the PE
anchors within 0.3, each fitted Table I row within 5 percentage points of reps and 0.3 PE
of the row the labels give, and the pattern on at least 90% of sessions. A second cohort
with all six patterns checks the pattern labels alone.
"""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest
import yaml

from physio_dsl.cli import main

pytest.importorskip("sklearn")

ROOT = Path(__file__).resolve().parent.parent
PATIENTS = ROOT / "patients"
PATTERNS = PATIENTS / "patterns"
ANCHORS = {  # the shipped profiles (paper Table I)
    "high": (1.3, 4.4),
    "average": (1.8, 5.5),
    "low": (2.4, 6.0),
}


def write_plan(folder: Path, patterns: list[str], sets_per_block: int, goal: int) -> Path:
    plan = {
        "kind": "plan",
        "name": "fit_round_trip",
        "ability": 2,
        "phases": ["assistive", "active"],
        "sets_per_block": sets_per_block,
        "goal_reps": goal,
        "feedback": "after_set",
        "evaluate": {
            "patients": [str(PATIENTS)],
            "patterns": [str(PATTERNS / f"{p}.yaml") for p in patterns],
            "policies": ["fixed"],
            "seed": 0,
        },
    }
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump(plan, sort_keys=False))
    return path


def simulate(
    folder: Path, patterns: list[str], sets_per_block: int, episodes: int, goal: int = 7
) -> Path:
    plan = write_plan(folder, patterns, sets_per_block, goal)
    out = folder / "sessions.jsonl"
    args = ["sim", str(plan), "--policy", "fixed", "--episodes", str(episodes), "--seed", "1"]
    assert main([*args, "--out", str(out)]) == 0
    return out


def fit(logs: list[Path], out: Path, *extra: str) -> dict:
    """The paper's Table I pipeline (``--method table-i``; test_fit_mle.py has the default)."""
    assert main(["fit", *map(str, logs), "--out", str(out), "--method", "table-i", *extra]) == 0
    return json.loads((out / "fit.json").read_text())


def check_round_trip(doc: dict, out: Path) -> None:
    rec = doc["recorded"]
    assert rec["pattern_accuracy"] >= 0.9
    for g in doc["groups"]:
        tol = g["tolerance"]
        under, over = ANCHORS[tol]
        assert abs(g["pe"]["under_1rep"] - under) <= 0.3, g
        assert abs(g["pe"]["over_1rep"] - over) <= 0.3, g
        truth = rec["table_i"][f"{tol}_performer"]
        for ex in ("under", "over"):
            assert abs(g[ex]["avg_reps_pct"] - truth[ex]["avg_reps_pct"]) <= 5.0
            assert abs(g[ex]["avg_pe"] - truth[ex]["avg_pe"]) <= 0.3
        # The written profile says the same, and validates.
        profile = yaml.safe_load((out / f"{tol}_performer.yaml").read_text())
        assert profile["kind"] == "patient" and profile["tolerance"] == tol
        assert profile["pe"]["under_1rep"] == pytest.approx(g["pe"]["under_1rep"], abs=1e-3)
    assert main(["validate", str(out)]) == 0


@pytest.fixture(scope="module")
def steady(tmp_path_factory, jit) -> Path:
    """The profile cohort: 3 patients x 3 steady days x 6 sessions of 60 sets."""
    folder = tmp_path_factory.mktemp("fit_steady")
    return simulate(folder, ["struggling_day", "linear", "good_day"], 10, 6)


def test_round_trip_recovers_the_profiles_and_patterns(steady, tmp_path):
    out = tmp_path / "fitted"
    doc = fit([steady], out)
    assert doc["sessions_total"] == 54
    assert doc["exertion"] == {"under": 18, "optimal": 18, "over": 18}
    check_round_trip(doc, out)
    # Every cluster holds one patient's sessions.
    for group, by_ex in doc["recorded"]["clusters"].items():
        for counts in by_ex.values():
            assert list(counts) == [f"{group}_performer"]
    header = (out / "low_performer.yaml").read_text().splitlines()[:4]
    assert any(str(steady.name) in line for line in header)  # provenance: the input file
    assert any(
        "Sessions: 54" in line for line in (out / "low_performer.yaml").read_text().splitlines()
    )


def test_all_six_patterns_are_told_apart(tmp_path, jit):
    logs = simulate(tmp_path, [p.stem for p in sorted(PATTERNS.glob("*.yaml"))], 3, 3, goal=10)
    doc = fit([logs], tmp_path / "fitted")
    assert doc["sessions_total"] == 54
    assert doc["recorded"]["pattern_accuracy"] >= 0.9
    assert sum(doc["pattern_mix"].values()) == 54
    drastic = [s for s in doc["sessions"] if s["pattern"] == "drastic_decline"]
    assert drastic and all(4 <= s["params"]["at_set"] <= 15 for s in drastic)
    # Sessions that differ in their day: clustering each session's own anchor recovers the
    # profiles too (the paper's features do not: docs/fitting.md).
    out = tmp_path / "anchors"
    doc = fit([logs], out, "--features", "anchors")
    assert doc["settings"]["features"] == ["10 x the session's own PE anchor"]
    check_round_trip(doc, out)


def test_round_trip_large(tmp_path, jit):
    """The figures of docs/fitting.md: 20 sessions per patient and day."""
    logs = simulate(tmp_path, ["struggling_day", "linear", "good_day"], 10, 20)
    out = tmp_path / "fitted"
    check_round_trip(fit([logs], out), out)
    six = tmp_path / "six"
    six.mkdir()
    logs6 = simulate(six, [p.stem for p in sorted(PATTERNS.glob("*.yaml"))], 3, 20, goal=10)
    assert fit([logs6], six / "fitted")["recorded"]["pattern_accuracy"] >= 0.9
    check_round_trip(fit([logs6], six / "anchors", "--features", "anchors"), six / "anchors")


def _records(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def _core(doc: dict) -> list:
    return [(g["tolerance"], g["pe"], g["under"], g["over"]) for g in doc["groups"]]


def test_every_format_gives_the_same_fit(steady, tmp_path):
    """JSONL, JSONL.gz, the unit-suffixed CSV, Parquet and the minimal CSV agree."""
    base = _core(fit([steady], tmp_path / "jsonl"))
    gz = tmp_path / "sets.jsonl.gz"
    gz.write_bytes(gzip.compress(steady.read_bytes()))
    assert _core(fit([gz], tmp_path / "gz")) == base

    rows = _records(steady)
    minimal = tmp_path / "minimal.csv"
    lines = ["session,set,exercise,instructed_reps,achieved_reps,pe"]
    lines += [
        f"s{r['episode']},{r['set']},{r['exercise']},{r['instructed_reps']},"
        f"{r['observed_reps']},{'' if r['reported_pe'] is None else r['reported_pe']}"
        for r in rows
    ]
    minimal.write_text("\n".join(lines) + "\n")
    # The minimal CSV has no goal: the instruction stands for it (here they are equal).
    assert _core(fit([minimal], tmp_path / "minimal")) == base

    # physio run's CSV: units in the headers, a BOM, empty cells for nulls; and Parquet.
    import csv

    from physio_dsl.sim.records import COLUMNS

    names = {c.name: c.csv_name for c in COLUMNS}
    with (tmp_path / "sets.csv").open("w", newline="", encoding="utf-8-sig") as fh:
        w = csv.writer(fh)
        w.writerow([names.get(k, k) for k in rows[0]])
        w.writerows([["" if v is None else v for v in r.values()] for r in rows])
    assert "instructed_reps (reps)" in (tmp_path / "sets.csv").read_text(encoding="utf-8-sig")
    assert _core(fit([tmp_path / "sets.csv"], tmp_path / "csv")) == base
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    pq.write_table(pa.Table.from_pylist(rows), tmp_path / "sets.parquet")
    assert _core(fit([tmp_path / "sets.parquet"], tmp_path / "parquet")) == base


def test_patterns_folder_and_json(steady, tmp_path, capsys):
    """--patterns limits the candidates; --json prints fit.json's document on stdout."""
    folder = tmp_path / "mine"
    folder.mkdir()
    for name in ("linear", "good_day"):
        (folder / f"{name}.yaml").write_text((PATTERNS / f"{name}.yaml").read_text())
    capsys.readouterr()
    assert (
        main(
            ["fit", str(steady), "--out", str(tmp_path / "o"), "--patterns", str(folder), "--json"]
            + ["--method", "table-i"]
        )
        == 0
    )
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert list(doc["pattern_mix"]) == ["linear", "good_day"]
    assert "Pattern mix" in captured.err and "Table I" in captured.err
    assert doc == json.loads((tmp_path / "o" / "fit.json").read_text())
