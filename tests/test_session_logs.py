"""One reader of session logs: ``physio fit`` and ``physio progress`` both read every format
through ``loader/session_logs.py``, each accepts the formats the other does (where it can
use them; docs/fitting.md and docs/progress.md), and one help text names them.

The expected figures are summed from the records in the tests, not read back through the
reader."""

from __future__ import annotations

import ast
import csv
import gzip
import json
from pathlib import Path

import pytest

from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "physio_dsl"
DATA = ROOT / "tests" / "data" / "progress"
LIVE = sorted((DATA / "live").iterdir())
SIM = DATA / "improving.jsonl"
READER = "loader/session_logs.py"
# The off-policy arrays (physio ope) read the logs' policy columns (action_index, state,
# propensity) that no report or fit takes: the one other module reading log lines.
OTHER_LINE_READERS = {"ope/logs.py"}


def _records(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _progress(tmp_path: Path, *logs: Path) -> dict:
    out = tmp_path / "progress"
    assert main(["progress", *map(str, logs), "--out", str(out)]) == 0
    return json.loads((out / "progress.json").read_text())


def _fit(tmp_path: Path, *logs: Path) -> dict:
    pytest.importorskip("sklearn")
    out = tmp_path / "fit"
    assert main(["fit", *map(str, logs), "--out", str(out), "--by", "patient"]) == 0
    return json.loads((out / "fit.json").read_text())


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module.lstrip("."))
            names.update(f"{node.module.lstrip('.')}.{a.name}" for a in node.names)
    return names


def test_one_module_reads_the_lines_of_session_logs():
    # A second reader would read the JSON Lines itself (loader/jsonl.py's jsonl_objects).
    readers = {
        str(p.relative_to(PACKAGE))
        for p in PACKAGE.rglob("*.py")
        if any(n.endswith("jsonl") or n.endswith("jsonl_objects") for n in _imports(p))
        and "jsonl_objects" in p.read_text()
    }
    assert readers == {READER, *OTHER_LINE_READERS}, readers
    # fit and progress take their sessions from it, and from nowhere else.
    assert "loader.session_logs.read_session_logs" in _imports(PACKAGE / "fit" / "reading.py")
    assert "loader.session_logs.read_session_logs" in _imports(
        PACKAGE / "report" / "progress_report.py"
    )
    assert not (PACKAGE / "report" / "progress_logs.py").exists()


def test_both_commands_read_through_the_one_reader(tmp_path, monkeypatch):
    import physio_dsl.loader.session_logs as logs

    read: list[tuple[str, object]] = []
    one = logs._read_one

    def spy(path, needs, out):
        read.append((Path(path).name, needs.by))
        return one(path, needs, out)

    monkeypatch.setattr(logs, "_read_one", spy)
    _progress(tmp_path, LIVE[0])
    _fit(tmp_path, LIVE[0])
    assert read == [(LIVE[0].name, "physio progress"), (LIVE[0].name, "physio fit")]


def test_one_help_text_names_the_logs_of_both_commands():
    import typer.main

    from physio_dsl.cli.application import app
    from physio_dsl.cli.options import LOGS_HELP

    group = typer.main.get_command(app)
    helps = {
        name: next(p.help for p in group.commands[name].params if p.name == "logs")  # type: ignore[attr-defined]
        for name in ("fit", "progress")
    }
    assert helps == {"fit": LOGS_HELP, "progress": LOGS_HELP}
    for kind in ("sim", "sets.csv", "sets.parquet", "sets.jsonl.gz", "serve", "course", "minimal"):
        assert kind in LOGS_HELP
    cli = PACKAGE / "cli"
    defined = [p.name for p in cli.glob("*.py") if "\nLOGS_HELP = (" in p.read_text()]
    assert sorted(defined) == ["ope.py", "options.py"]  # ope's names its plan argument too


def _run_logs(folder: Path, rows: list[dict]) -> list[Path]:
    """``rows`` as ``physio run`` writes them: sets.jsonl.gz, the unit-headed sets.csv (a BOM,
    empty cells for nulls) and, where pyarrow is installed, sets.parquet."""
    from physio_dsl.sim.records import COLUMNS

    folder.mkdir()
    gz = folder / "sets.jsonl.gz"
    gz.write_bytes(gzip.compress("".join(json.dumps(r) + "\n" for r in rows).encode()))
    names = {c.name: c.csv_name for c in COLUMNS}
    with (folder / "sets.csv").open("w", newline="", encoding="utf-8-sig") as fh:
        w = csv.writer(fh)
        w.writerow([names.get(k, k) for k in rows[0]])
        w.writerows([["" if v is None else v for v in r.values()] for r in rows])
    out = [gz, folder / "sets.csv"]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return out
    pq.write_table(pa.Table.from_pylist(rows), folder / "sets.parquet")
    return [*out, folder / "sets.parquet"]


def test_progress_reads_physio_run_logs_as_it_reads_physio_sim(tmp_path):
    # improving.jsonl: patient "improving", four episodes of policy fixed.
    rows = _records(SIM)
    by_episode: dict[int, list[dict]] = {}
    for r in rows:
        by_episode.setdefault(r["episode"], []).append(r)
    counted = [sum(r["observed_reps"] for r in by_episode[e]) for e in sorted(by_episode)]
    heard = [
        [r["reported_pe"] for r in by_episode[e] if r["reported_pe"] is not None]
        for e in sorted(by_episode)
    ]
    for log in _run_logs(tmp_path / "run", rows):
        (patient,) = _progress(tmp_path / log.name, log)["patients"]
        assert patient["patient"] == "improving", log
        sessions = patient["sessions"]
        assert [s["label"] for s in sessions] == [f"episode {e} (fixed)" for e in range(4)]
        assert [s["counted"] for s in sessions] == counted, log
        assert [s["mean_pe"] for s in sessions] == [sum(h) / len(h) for h in heard], log


def test_progress_reads_the_minimal_csv_with_block_and_patient(tmp_path, capsys):
    header = "session,set,block,exercise,instructed_reps,achieved_reps,pe,patient\n"
    log = tmp_path / "clinic.csv"
    log.write_text(
        header
        + "a,1,1,abduction,8,6,4,P1\n"
        + "a,2,2,flexion,8,8,,P1\n"
        + "b,1,1,abduction,8,7,5,P1\n"
        + "b,2,2,flexion,0,0,,P1\n"
    )
    (patient,) = _progress(tmp_path, log)["patients"]
    a, b = patient["sessions"]
    assert (a["label"], a["origin"], a["counted"], a["mean_pe"]) == ("session a", "recorded", 14, 4)
    # No goal_reps column: the instruction stands for the goal (0 for the skipped set).
    assert (b["sets"], b["sets_skipped"], b["counted"], b["goal"]) == (1, 1, 7, 8 + 0)
    # Without the columns a report by block and patient needs: refused, naming them.
    for drop, message in [
        ("block", "block: missing column(s) block (the minimal CSV: "),
        ("patient", "patient: missing column 'patient' (physio progress needs"),
    ]:
        cols = header.strip().split(",")
        keep = [i for i, c in enumerate(cols) if c != drop]
        bare = tmp_path / f"no_{drop}.csv"
        bare.write_text(
            "".join(
                ",".join(line.split(",")[i] for i in keep) + "\n"
                for line in log.read_text().splitlines()
            )
        )
        assert main(["progress", str(bare), "--out", str(tmp_path / "o")]) == 1
        err = capsys.readouterr().err
        assert f"no_{drop}.csv:2:1: {message}" in err and "Traceback" not in err, err


def test_fit_reads_serve_folders_headers_and_course_folders(tmp_path):
    # The live logs of P017 (four folders), given as folders and one as its header file.
    doc = _fit(tmp_path / "live", *LIVE[:3], LIVE[3] / "session.json")
    assert doc["sessions_total"] == 4
    assert [i["file"].rsplit("/", 2)[-2:] for i in doc["inputs"]] == [
        [f.name, "session.jsonl"] for f in LIVE
    ]
    played = [
        sum(1 for r in _records(f / "session.jsonl") if r["instructed_reps"] > 0) for f in LIVE
    ]
    assert [i["sets"] for i in doc["inputs"]] == played
    (group,) = doc["groups"]
    assert group["label"] == "P017"

    assert main(["course", str(DATA / "six_weeks.yaml"), "--sets", "--out", str(tmp_path)]) == 0
    folder = tmp_path / "six_weeks"
    attended = [
        r for r in csv.DictReader((folder / "sessions.csv").open()) if r["attended"] == "True"
    ]
    sets = [r for r in _records(folder / "sets.jsonl") if r["instructed_reps"] > 0]
    doc = _fit(tmp_path / "course", folder)
    assert doc["sessions_total"] == len(attended)
    (inputs,) = doc["inputs"]
    assert inputs["file"].endswith("six_weeks/sets.jsonl") and inputs["sets"] == len(sets)
    (group,) = doc["groups"]
    assert group["label"] == "six_weeks/0"  # the course's patient, as physio progress names it


def test_fit_and_progress_agree_on_every_format(tmp_path):
    """Each format either command reads, read by the other: the same sessions and played
    sets as the records hold."""
    rows = _records(SIM)
    minimal = tmp_path / "minimal.csv"
    minimal.write_text(
        "session,set,block,exercise,instructed_reps,achieved_reps,pe,patient\n"
        + "".join(
            f"s{r['episode']},{r['set']},{r['block']},{r['exercise']},{r['instructed_reps']},"
            f"{r['observed_reps']},{'' if r['reported_pe'] is None else r['reported_pe']},"
            f"{r['patient']}\n"
            for r in rows
        )
    )
    expected = {log: (4, len(rows)) for log in [SIM, minimal, *_run_logs(tmp_path / "run", rows)]}
    for folder in LIVE:
        live = _records(folder / "session.jsonl")
        expected[folder] = (1, sum(1 for r in live if r["instructed_reps"] > 0))
    for log, (n_sessions, n_played) in expected.items():
        progress = _progress(tmp_path / f"p_{log.name}", log)
        sessions = [s for p in progress["patients"] for s in p["sessions"]]
        assert (len(sessions), sum(s["sets"] for s in sessions)) == (n_sessions, n_played), log
        (inputs,) = _fit(tmp_path / f"f_{log.name}", log)["inputs"]
        assert (inputs["sessions"], inputs["sets"]) == (n_sessions, n_played), log


def _broken_inputs(tmp_path: Path, command: str) -> dict[str, tuple[Path, str]]:
    """Broken logs of each format both commands now read: path, and the start of the
    message (file:line:col: column: ...) ``command`` must give."""
    course = tmp_path / "course"
    course.mkdir(parents=True)
    (course / "sessions.csv").write_text("course,session,day\n0,1,1\n")
    (course / "sets.jsonl").write_text("")
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "sessions.csv").write_text("course,session,day,attended\n0,1,1,False\n")
    (stray / "sets.jsonl").write_text(json.dumps({"course": 0, "session": 1, "set": 1}) + "\n")
    live = tmp_path / "live"
    live.mkdir()
    (live / "session.json").write_text(json.dumps({"format": "physio-session/0"}))
    (live / "session.jsonl").write_text("")
    run_csv = tmp_path / "sets.csv"
    run_csv.write_text(
        "episode,set,block,exercise,goal_reps (reps),instructed_reps (reps),"
        "observed_reps (reps),reported_pe,patient\n0,1,1,abduction,10,10,-2,3,p\n"
    )
    # physio progress reads a live folder's header; physio fit only its lines.
    live_problem = (
        "live/session.json:1:1: format: unknown session log format 'physio-session/0'"
        if command == "progress"
        else "live/session.jsonl:1:1: -: no sets in the log"
    )
    return {
        "course without attended": (course, "course/sessions.csv:1:1: attended: missing column"),
        "set of a missed session": (stray, "stray/sets.jsonl:1:1: session: course 0 session 1"),
        "live folder": (live, live_problem),
        "run csv with a negative count": (
            run_csv,
            "sets.csv:2:7: observed_reps: must not be negative, got '-2'",
        ),
    }


@pytest.mark.parametrize("command", ["fit", "progress"])
def test_broken_logs_of_every_shared_format_are_positioned_problems(tmp_path, capsys, command):
    out = tmp_path / "out"
    for name, (path, message) in _broken_inputs(tmp_path / "logs", command).items():
        code = main([command, str(path), "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 1, (name, err)
        assert "Traceback" not in err and message in err, (name, err)
    assert not out.exists()  # nothing written for a log it could not read


def test_an_unreadable_csv_is_a_positioned_problem(tmp_path, monkeypatch):
    from physio_dsl.errors import InvalidDocument
    from physio_dsl.loader.session_logs import Needs, read_session_logs

    log = tmp_path / "sets.csv"
    log.write_text("session,set,exercise,instructed_reps,achieved_reps,pe\n1,1,flexion,8,8,3\n")
    real = Path.read_bytes

    def refused(self: Path) -> bytes:
        if self == log:
            raise PermissionError(13, "Permission denied")
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", refused)
    with pytest.raises(InvalidDocument) as caught:
        read_session_logs([log], Needs())
    assert str(caught.value).endswith("sets.csv:1:1: -: cannot read the file: Permission denied")


_HEADER = "course,session,day,attended\n"


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("0,1,x,True", "sessions.csv:2:3: day: expected a number"),
        ("0,1.5,1,True", "sessions.csv:2:2: session: expected a whole number"),
        ("0,1,1,yes", "sessions.csv:2:4: attended: expected True or False"),
        ("-1,1,1,True", "sessions.csv:2:1: course: must not be negative"),
    ],
)
def test_a_course_sessions_cell_is_read_as_every_log_cell_is(tmp_path, row, message):
    # The same cell rules, and the cell's own column, as the rows of a CSV log.
    from physio_dsl.errors import InvalidDocument
    from physio_dsl.loader.session_logs import Needs, read_session_logs

    (tmp_path / "sessions.csv").write_text(_HEADER + row + "\n")
    (tmp_path / "sets.jsonl").write_text("")
    with pytest.raises(InvalidDocument) as caught:
        read_session_logs([tmp_path], Needs())
    assert message in str(caught.value)
