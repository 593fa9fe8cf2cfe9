"""``physio progress``: figures against hand-written logs (computed by hand below), opposite
trends in opposite words, a simulated six-week course and a real ``physio serve`` log, bad
input as a message naming the file and line, and the HTML rendered by headless chromium
with the network pointed nowhere."""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "progress"
LIVE = sorted((DATA / "live").iterdir())
PHYSIO = [sys.executable, "-m", "physio_dsl"]


def _report(tmp_path: Path, *args: str) -> dict:
    out = tmp_path / "report"
    assert main(["progress", *args, "--out", str(out)]) == 0
    for name in ("progress.html", "progress.md", "progress.json"):
        assert (out / name).is_file()
    return json.loads((out / "progress.json").read_text())


def _patient(data: dict, patient: str) -> dict:
    return next(p for p in data["patients"] if p["patient"] == patient)


@pytest.fixture(scope="module")
def live(tmp_path_factory) -> dict:
    tmp = tmp_path_factory.mktemp("live")
    data = _report(tmp, *map(str, LIVE), "--schedule", str(DATA / "two_weeks.yaml"))
    return _patient(data, "P017")


def test_live_sessions_figures_by_hand(live):
    # tests/data/progress/live: four sessions of P017, two blocks (abduction goal 10,
    # flexion goal 8, two sets each); the numbers are those of the files, summed by hand.
    s = live["sessions"]
    assert [x["date"] for x in s] == ["2026-11-30", "2026-12-02", "2026-12-07", "2026-12-09"]
    assert [(x["sets"], x["sets_skipped"]) for x in s] == [(4, 0), (3, 1), (2, 2), (2, 0)]
    assert [x["goal"] for x in s] == [36, 36, 36, 20]
    assert [x["instructed"] for x in s] == [36, 11 + 12 + 9, 20, 20]
    assert [x["counted"] for x in s] == [10 + 9 + 8 + 6, 11 + 11 + 9, 10 + 7, 9 + 9]
    assert [x["mean_pe"] for x in s] == [(3 + 5) / 2, (4 + 9) / 2, 6.0, 5.0]
    assert [x["rom_mean_deg"] for x in s] == [None, (70 + 90) / 2, 75.0, None]
    assert s[0]["counted_percent"] == pytest.approx(100 * 33 / 36)
    first = {e["exercise"]: e for e in s[0]["exercises"]}
    assert (first["abduction"]["counted"], first["flexion"]["counted"]) == (19, 14)
    assert first["flexion"]["mean_pe"] == 5.0
    second = {e["exercise"]: e for e in s[1]["exercises"]}
    assert (second["flexion"]["sets"], second["flexion"]["sets_skipped"]) == (1, 1)
    assert second["flexion"]["rom_mean_deg"] == 90.0
    # Session 2: a PE of 9 ended the flexion block; session 3: strong pain after the
    # abduction block stopped the session; session 4 was quit after two sets.
    assert s[1]["stopped_blocks"] == [
        {"block": 2, "exercise": "flexion", "from_set": 4, "rule": "stop_if_pe_at_least"}
    ]
    assert s[1]["stopped_session"] is None
    assert s[2]["stopped_session"] == {"from_set": 3, "rule": "stop_if_pain"}
    assert s[2]["stopped_blocks"] == []
    assert s[2]["pain"] == [{"set": 2, "level": "strong", "body_part": "shoulder"}]
    assert [x["quit_early"] for x in s] == [False, False, False, True]
    assert [len(x["safety"]) for x in s] == [1, 1, 2, 0]


def test_a_log_named_twice_counts_once(tmp_path):
    data = _report(tmp_path, str(LIVE[0]), str(LIVE[0] / "session.jsonl"), str(LIVE[1]))
    assert len(_patient(data, "P017")["sessions"]) == 2


def test_a_session_quit_before_its_first_set_is_attended(tmp_path):
    # A header and a quit, no set line (the log file is made at the first set).
    folder = tmp_path / "P017-2026-12-04"
    header = json.loads((LIVE[0] / "session.json").read_text())
    header["created"] = "2026-12-04T09:00:00Z"
    _write(folder / "session.json", json.dumps(header))
    _write(folder / "events.jsonl", '{"type": "quit", "outcome": "applied"}\n')
    data = _report(
        tmp_path, *map(str, LIVE), str(folder), "--schedule", str(DATA / "two_weeks.yaml")
    )
    p = _patient(data, "P017")
    assert p["adherence"]["missed"] == []  # Friday 12-04 was attended, if briefly
    (empty,) = [s for s in p["sessions"] if s["date"] == "2026-12-04"]
    assert (empty["sets"], empty["counted"], empty["mean_pe"], empty["quit_early"]) == (
        0,
        0,
        None,
        True,
    )


def test_live_adherence_to_the_declared_schedule(live):
    # two_weeks.yaml: Mondays, Wednesdays, Fridays from Monday 2026-11-30. Due by the last
    # session (Wed 12-09): 11-30, 12-02, 12-04, 12-07, 12-09; Friday 12-04 has no log.
    a = live["adherence"]
    assert (a["scheduled"], a["attended"], a["missed"]) == (5, 4, ["2026-12-04"])
    assert (a["upcoming"], a["outside"]) == (1, 0)
    assert [e["attended"] for e in a["entries"]] == [True, True, False, True, True]
    assert (
        "4 of 5 scheduled sessions were attended (80%) (1 missed: 2026-12-04)" in (live["summary"])
    )


def test_live_trends_by_hand(live):
    # Least squares over sessions x = 0..3 (mean 1.5, sum of squares 5).
    t = live["trends"]
    reps = (-1.5 * 33 / 4 - 0.5 * 31 / 3 + 0.5 * 17 / 2 + 1.5 * 18 / 2) / 5
    assert t["counted_per_set"]["slope_per_session"] == pytest.approx(reps)
    assert t["counted_per_set"]["direction"] == "about the same"  # 3 x 0.042 < 0.5 reps
    pe = (-1.5 * 4 - 0.5 * 6.5 + 0.5 * 6 + 1.5 * 5) / 5
    assert pe == pytest.approx(0.25)
    assert t["mean_pe"]["slope_per_session"] == pytest.approx(pe)
    assert t["mean_pe"]["first"] == pytest.approx(5.375 - 1.5 * pe)
    assert t["mean_pe"]["last"] == pytest.approx(5.375 + 1.5 * pe)
    assert t["mean_pe"]["direction"] == "rose"
    pct = (-1.5 * 3300 / 36 - 0.5 * 3100 / 32 + 0.5 * 85 + 1.5 * 90) / 5
    assert t["counted_percent"]["change"] == pytest.approx(3 * pct)  # -5.06 points
    assert t["counted_percent"]["direction"] == "fell"
    assert t["rom_mean_deg"]["direction"] == "too few sessions"  # two sessions logged ROM
    # Abduction alone: counted per set 19/2, 22/2, 17/2, 18/2 (mean 9.5).
    abduction = live["exercise_trends"]["abduction"]["counted_per_set"]
    ab = (-1.5 * 9.5 - 0.5 * 11 + 0.5 * 8.5 + 1.5 * 9) / 5
    assert abduction["slope_per_session"] == pytest.approx(ab)
    assert (abduction["first"], abduction["last"]) == pytest.approx(
        (9.5 - 1.5 * ab, 9.5 + 1.5 * ab)
    )
    assert abduction["direction"] == "fell"  # 3 x -0.4 = -1.2 reps
    flexion = live["exercise_trends"]["flexion"]["counted_per_set"]
    assert flexion["direction"] == "too few sessions"  # played in sessions 1 and 2 only
    summary = live["summary"]
    assert "the exertion heard (Borg CR10) rose from 5.0 (hard) to 5.8 (hard)" in summary
    assert "Safety rules stopped 1 session and 1 block early (1 for pain)." in summary
    assert "Pain was heard in 1 set (1 strong)." in summary
    assert "1 session ended before the last set (quit)." in summary


def test_opposite_trends_give_opposite_words(tmp_path):
    # improving: counted 6, 7, 8, 9 per set of 10, PE heard 6, 5, 4, 3; declining mirrors it.
    data = _report(tmp_path, str(DATA / "improving.jsonl"), str(DATA / "declining.jsonl"))
    up = _patient(data, "improving")
    down = _patient(data, "declining")
    assert up["trends"]["counted_per_set"]["slope_per_session"] == pytest.approx(1.0)
    assert down["trends"]["counted_per_set"]["slope_per_session"] == pytest.approx(-1.0)
    assert "the reps counted per set rose from 6.0 reps to 9.0 reps" in up["summary"]
    assert "the reps counted per set fell from 9.0 reps to 6.0 reps" in down["summary"]
    assert "the share of the instructed reps counted rose from 60% to 90%" in up["summary"]
    assert "the share of the instructed reps counted fell from 90% to 60%" in down["summary"]
    pe = "the exertion heard (Borg CR10)"
    assert f"{pe} fell from 6.0 (hard) to 3.0 (moderate)" in up["summary"]
    assert f"{pe} rose from 3.0 (moderate) to 6.0 (hard)" in down["summary"]
    assert "More reps were counted for less effort heard." in up["summary"]
    assert "Fewer reps were counted for more effort heard." in down["summary"]
    assert "No schedule was declared" in up["summary"]
    md = (tmp_path / "report" / "progress.md").read_text()
    assert up["summary"] in md and down["summary"] in md


def test_a_steady_patient_is_said_to_stay_the_same(tmp_path):
    # Counted 8, 8, 9, 8 of 10 (mean 8.25, slope 0.1: a fitted change of 0.3 < 0.5 reps);
    # heard 4, 4, 4, 4.
    rows = [
        {
            "episode": e,
            "set": 1,
            "block": 1,
            "exercise": "flexion",
            "patient": "steady",
            "goal_reps": 10,
            "instructed_reps": 10,
            "observed_reps": c,
            "reported_pe": 4.0,
        }
        for e, c in enumerate([8, 8, 9, 8])
    ]
    log = _write(tmp_path / "steady.jsonl", "".join(json.dumps(r) + "\n" for r in rows))
    p = _patient(_report(tmp_path, str(log)), "steady")
    assert p["trends"]["counted_per_set"]["slope_per_session"] == pytest.approx(
        (-1.5 * 8 - 0.5 * 8 + 0.5 * 9 + 1.5 * 8) / 5
    )
    assert "the reps counted per set stayed about the same, at 8.2 reps" in p["summary"]
    assert "the exertion heard (Borg CR10) stayed about the same, at 4.0 (" in p["summary"]
    assert "rose" not in p["summary"] and "fell" not in p["summary"]
    assert "More reps" not in p["summary"] and "Fewer reps" not in p["summary"]


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> tuple[Path, dict]:
    tmp = tmp_path_factory.mktemp("course")
    assert main(["course", str(DATA / "six_weeks.yaml"), "--sets", "--out", str(tmp)]) == 0
    folder = tmp / "six_weeks"
    return folder, _report(tmp, str(folder))


def test_six_week_course_against_its_own_files(course):
    folder, data = course
    rows = list(csv.DictReader((folder / "sessions.csv").open()))
    sets = [json.loads(line) for line in (folder / "sets.jsonl").open()]
    p = _patient(data, "six_weeks/0")
    assert len(data["patients"]) == 1
    attended = [int(r["session"]) for r in rows if r["attended"] == "True"]
    missed = [int(r["session"]) for r in rows if r["attended"] == "False"]
    assert len(rows) == 18 and missed  # the schedule: 6 weeks x Mon, Wed, Fri
    a = p["adherence"]
    assert (a["scheduled"], a["attended"]) == (18, len(attended))
    assert a["missed"] == [f"session {k} (day {rows[k - 1]['day']})" for k in missed]
    assert [s["label"] for s in p["sessions"]] == [
        f"session {k} (day {rows[k - 1]['day']})" for k in attended
    ]
    for s, k in zip(p["sessions"], attended, strict=True):
        mine = [r for r in sets if r["session"] == k]
        played = [r for r in mine if r["instructed_reps"] > 0]
        assert s["counted"] == sum(r["observed_reps"] for r in played)
        assert s["instructed"] == sum(r["instructed_reps"] for r in played)
        assert s["goal"] == sum(r["goal_reps"] for r in mine)
        heard = [r["reported_pe"] for r in played if r["reported_pe"] is not None]
        assert s["mean_pe"] == pytest.approx(sum(heard) / len(heard))
        stopped = sorted({r["block"] for r in mine if r["instructed_reps"] == 0})
        assert [b["block"] for b in s["stopped_blocks"]] == stopped
    blocks = sum(len(s["stopped_blocks"]) for s in p["sessions"])
    assert blocks >= 1  # the course has a stopped block
    assert f"{len(attended)} of 18 scheduled sessions were attended" in p["summary"]
    assert f"Safety rules stopped {blocks} block" in p["summary"]


def test_sets_leave_the_course_report_as_it_was(course, tmp_path):
    folder, _ = course
    assert main(["course", str(DATA / "six_weeks.yaml"), "--out", str(tmp_path)]) == 0
    for name in ("sessions.csv", "summary.json", "report.md"):
        assert (tmp_path / "six_weeks" / name).read_bytes() == (folder / name).read_bytes()
    assert not (tmp_path / "six_weeks" / "sets.jsonl").exists()


def test_rom_where_logged(tmp_path):
    lines = [json.loads(x) for x in (LIVE[0] / "session.jsonl").read_text().splitlines()]
    lines[0]["rom"] = 60
    lines[1]["rom"] = 70.5
    lines[2]["rom"] = 80
    lines[3]["rom"] = None  # none measured
    log = _write(tmp_path / "s.jsonl", "".join(json.dumps(x) + "\n" for x in lines))
    (s,) = _patient(_report(tmp_path, str(log)), "P017")["sessions"]
    assert s["rom_mean_deg"] == pytest.approx((60 + 70.5 + 80) / 3)
    assert [e["rom_mean_deg"] for e in s["exercises"]] == [(60 + 70.5) / 2, 80.0]
    html = (tmp_path / "report" / "progress.html").read_text()
    assert "ROM (°)" in html and "range of motion by session" in html


def test_no_rom_logged_shows_none(tmp_path):
    data = _report(tmp_path, str(DATA / "improving.jsonl"))
    assert _patient(data, "improving")["trends"]["rom_mean_deg"]["sessions"] == 0
    for name in ("progress.html", "progress.md"):
        text = (tmp_path / "report" / name).read_text()
        assert "ROM" not in text and "range of motion" not in text


def test_real_serve_log_is_read(tmp_path):
    # A live session over stdio (no simulated field in its log): three sets counted by
    # the robot, an answer after the first block, then quit.
    log = tmp_path / "P042"
    lines = ['{"type":"start"}']
    for _ in range(4):
        lines += [
            '{"type":"observation","reps":7}',
            '{"type":"answer","text":"it was a five"}',
            '{"type":"end_rest"}',
        ]
    lines.append('{"type":"quit"}')
    run = subprocess.run(
        [
            *PHYSIO,
            "serve",
            str(ROOT / "plans" / "early_mobility.yaml"),
            "--patient-id",
            "P042",
            "--log",
            str(log),
            "--interpreter",
            "rules",
        ],
        input="\n".join(lines) + "\n",
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    records = [json.loads(line) for line in (log / "session.jsonl").open()]
    assert records and not {"baseline_reps", "pe_score", "reward"} & set(records[0])
    p = _patient(_report(tmp_path, str(log)), "P042")
    (s,) = p["sessions"]
    assert s["origin"] == "live" and s["quit_early"]
    assert s["sets"] == len(records)
    assert s["counted"] == sum(r["observed_reps"] for r in records)
    assert s["instructed"] == sum(r["instructed_reps"] for r in records)
    heard = [r["reported_pe"] for r in records if r["reported_pe"] is not None]
    assert heard == [5.0] and s["mean_pe"] == 5.0
    assert "ended before the last set (quit)" in p["summary"]


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


GOOD = (DATA / "improving.jsonl").read_text().splitlines()


@pytest.mark.parametrize(
    "name, text, message",
    [
        ("missing.jsonl", None, "missing.jsonl:1:1: -: no such file or folder"),
        (
            "corrupt.jsonl",
            "\n".join([GOOD[0], '{"episode": 0, "set": 2,', GOOD[2]]) + "\n",
            "corrupt.jsonl:2:25: -: not valid JSON: Expecting property name",
        ),
        (
            "torn.jsonl",
            "\n".join([GOOD[0], GOOD[1][:40]]),
            "torn.jsonl:2:41: -: not valid JSON (a truncated last line)",
        ),
        ("other.jsonl", '{"time": 1, "value": 3}\n', "other.jsonl:1:1: -: unknown log format"),
        ("array.jsonl", "[1, 2]\n", "array.jsonl:1:1: -: each line must be a JSON object"),
        (
            "pe.jsonl",
            GOOD[1].replace('"reported_pe":6.0', '"reported_pe":11') + "\n",
            "pe.jsonl:1:1: reported_pe: 11 is outside the CR10 scale 0-10",
        ),
        (
            "rom.jsonl",
            GOOD[1].replace('"reported_pe":6.0', '"reported_pe":6.0,"rom":"wide"') + "\n",
            "rom.jsonl:1:1: rom: expected degrees (a number), got 'wide'",
        ),
        (
            "columns.jsonl",
            '{"episode": 0, "patient": "x", "set": 1}\n',
            "columns.jsonl:1:1: block: missing column(s) block, exercise",
        ),
        (
            "old/session.jsonl",
            (LIVE[0] / "session.jsonl").read_text(),
            "session.json:1:1: format: unknown session log format 'physio-session/1'",
        ),
    ],
)
def test_bad_input_names_file_and_line(tmp_path, capsys, name, text, message):
    path = tmp_path / name
    if text is not None:
        _write(path, text)
    if name.startswith("old/"):
        _write(path.parent / "session.json", '{"format": "physio-session/1"}\n')
        path = path.parent
    assert main(["progress", str(path), "--out", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_a_course_folder_without_sets_says_how_to_get_them(tmp_path, capsys):
    folder = tmp_path / "course"
    _write(folder / "sessions.csv", "course,session,day,attended\n0,1,0,True\n")
    assert main(["progress", str(folder), "--out", str(tmp_path / "out")]) == 1
    assert "sets.jsonl:1:1: -: no such file: write the course's sets with physio course --sets" in (
        capsys.readouterr().err
    )


CHROMIUM = next(
    (p for p in (shutil.which("chromium"), "/usr/bin/chromium") if p and Path(p).exists()), None
)


@pytest.mark.skipif(
    CHROMIUM is None,
    reason="no headless browser: Debian's chromium is not installed (apt-get install "
    "chromium; .ci/run does this as root)",
)
def test_html_renders_offline_in_chromium(tmp_path, course):
    folder, _ = course
    _report(tmp_path, str(folder), *map(str, LIVE), "--schedule", str(DATA / "two_weeks.yaml"))
    html_path = tmp_path / "report" / "progress.html"
    html = html_path.read_text()
    # Self-contained: no address to fetch, no script, no stylesheet or image to load.
    for needle in ("http://", "https://", "<script", "<link", "<img", "url(", "@import"):
        assert needle not in html
    assert html.count("<svg") >= 5
    net_log = tmp_path / "net.json"
    shot = tmp_path / "shot.png"
    args = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--proxy-server=127.0.0.1:9",  # any request would go nowhere (and show in the log)
        f"--user-data-dir={tmp_path / 'profile'}",
        f"--log-net-log={net_log}",
        "--window-size=1100,1600",
    ]
    env = {**os.environ, "HOME": str(tmp_path)}
    dom = subprocess.run(
        [*args, "--dump-dom", html_path.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert "Patient P017" in dom.stdout and "Patient six_weeks/0" in dom.stdout
    assert "<polyline" in dom.stdout
    # Every request the page made (the browser's own calls home, update checks and network
    # time, have no origin as initiator; a page opened from a file has the origin "null").
    requested = {
        e["params"]["url"]
        for e in json.loads(net_log.read_text()).get("events", [])
        if isinstance(e.get("params"), dict)
        and "url" in e["params"]
        and e["params"].get("initiator", "not an origin") != "not an origin"
    }
    assert all(u.startswith(("file:", "data:", "about:")) for u in requested), requested
    run = subprocess.run(
        [*args, f"--screenshot={shot}", html_path.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 20_000
    # Printable: the print rules start each patient on a page of their own.
    pdf = tmp_path / "report.pdf"
    run = subprocess.run(
        [*args, f"--print-to-pdf={pdf}", html_path.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    data = pdf.read_bytes()
    assert data[:5] == b"%PDF-" and len(re.findall(rb"/Type ?/Page[^s]", data)) >= 2


def test_exercises_are_shown_by_their_catalogue_titles(tmp_path):
    # The shipped catalogue titles abduction "Shoulder abduction" and flexion "Shoulder
    # flexion"; an id no catalogue declares is shown as it is. The JSON keeps the ids.
    rows = [
        {
            "episode": 0,
            "set": s,
            "block": s,
            "exercise": exercise,
            "patient": "P1",
            "goal_reps": 8,
            "instructed_reps": 8,
            "observed_reps": 7,
            "reported_pe": 4.0,
        }
        for s, exercise in enumerate(["abduction", "flexion", "arm_circles"], start=1)
    ]
    log = _write(tmp_path / "s.jsonl", "".join(json.dumps(r) + "\n" for r in rows))
    (s,) = _patient(_report(tmp_path, str(log)), "P1")["sessions"]
    assert [e["exercise"] for e in s["exercises"]] == ["abduction", "flexion", "arm_circles"]
    md = (tmp_path / "report" / "progress.md").read_text()
    html = (tmp_path / "report" / "progress.html").read_text()
    for shown in ("| 1 | Shoulder abduction | 1 / 0 |", "| 1 | Shoulder flexion | 1 / 0 |"):
        assert shown in md
    assert "| 1 | arm_circles | 1 / 0 |" in md
    assert "| abduction |" not in md and "| flexion |" not in md
    assert '<td class="text">Shoulder flexion</td>' in html
    assert '<td class="text">flexion</td>' not in html
