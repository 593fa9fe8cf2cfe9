"""What a robot integrator plugs in: the robot's own motion names (a declared table), IMU
recordings sent in the message, a voice for demos (espeak-ng, or any command), and a
simulated session whose log says what the robot heard."""

from __future__ import annotations

import base64
import json
import shutil
import time
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.loader import load_robot
from physio_dsl.runtime.session import open_live_session
from physio_dsl.runtime.speech import speaker_for, utterances

from .test_runtime_script import PLAN, ROOT, drive

ARI = ROOT / "plans" / "robots" / "ari.yaml"


def _session(tmp_path: Path, **kw):  # type: ignore[no-untyped-def]
    return open_live_session(
        PLAN, "P001", "average_performer", "heuristic", tmp_path / "log", interpreter="rules", **kw
    )


def test_the_motion_table_names_the_robots_own_motion(tmp_path: Path) -> None:
    table = load_robot(ARI)
    assert len(table.motions) == 27
    session = _session(tmp_path, motions=table.motions)
    (instruction,) = session.receive('{"type": "start"}')
    assert instruction["animation"] == "abduction-assistive-right"
    assert instruction["motion"] == "physio_abduction_assistive_right"
    assert _session(tmp_path / "other").receive('{"type": "start"}')[0]["motion"] is None


def test_a_bad_motion_table_is_one_positioned_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "robot.yaml"
    bad.write_text("kind: robot\nname: ari\nmotions:\n  abduction-sideways-right: wave\n")
    assert main(["validate", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "robot.yaml:4:" in err and "abduction-sideways-right" in err and "Traceback" not in err
    args = ["serve", str(PLAN), "--patient-id", "P001", "--log", str(tmp_path / "log")]
    assert main([*args, "--robot", str(bad), "--stdio"]) == 1
    assert "robot.yaml:4:" in capsys.readouterr().err
    assert not (tmp_path / "log").exists()


def test_an_imu_recording_sent_in_the_message_is_kept_and_counted(tmp_path: Path) -> None:
    pytest.importorskip("scipy")
    from physio_dsl.perception.synthetic import SyntheticSet, synthesize, write_logged_folder

    folder = write_logged_folder(
        synthesize(SyntheticSet(exercise="abduction", reps=7, seed=3)), tmp_path / "imu"
    )
    wrist = next(folder.rglob("Inertial.csv"))
    session = _session(tmp_path)
    session.receive('{"type": "start"}')
    data = base64.b64encode(wrist.read_bytes()).decode()
    assert len(data) > 64 * 1024  # more than any other message may be
    out = session.receive(json.dumps({"type": "observation", "imu_data": data, "set": 1}))
    assert out[0]["type"] == "feedback", out
    row = session.journal.records[-1]  # type: ignore[union-attr]
    kept = Path(row["imu_file"])
    assert row["counted_by"] == "imu" and kept.parent == tmp_path / "log" / "imu"
    assert kept.read_bytes() == wrist.read_bytes()
    assert row["observed_reps"] == out[0]["observed_reps"]


def test_espeak_speaks_every_sentence_the_robot_says(tmp_path: Path) -> None:
    if shutil.which("espeak-ng") is None:
        pytest.skip("espeak-ng is not installed (.ci/run installs it)")
    session = _session(tmp_path)
    said: list[str] = []
    session.speaker = speaker_for("espeak", tmp_path / "log", on_failure=said.append)
    messages = drive(session, until_set=3)
    session.speaker.close()
    spoken = utterances(messages)
    index = [
        json.loads(x) for x in (tmp_path / "log" / "utterances.jsonl").read_text().splitlines()
    ]
    assert [i["text"] for i in index] == spoken and not said
    for entry in index:
        wav = tmp_path / "log" / entry["file"]
        assert wav.read_bytes()[:4] == b"RIFF" and wav.stat().st_size > 1000


def test_a_voice_that_fails_is_reported_once_and_the_session_goes_on(tmp_path: Path) -> None:
    session = _session(tmp_path)
    said: list[str] = []
    session.speaker = speaker_for("false", tmp_path / "log", on_failure=said.append)
    drive(session)
    session.speaker.close()
    time.sleep(0.1)
    assert len(session.journal.records) == 18  # type: ignore[union-attr]
    assert len(said) == 1 and "the voice (--say) failed" in said[0]


def test_a_simulated_log_says_what_the_robot_heard(tmp_path: Path) -> None:
    session = open_live_session(
        PLAN,
        "SIM",
        "average_performer",
        "heuristic",
        tmp_path / "log",
        simulate=True,
        pattern="linear",
    )
    session.receive('{"type": "start"}')
    rows = session.journal.records  # type: ignore[union-attr]
    asked = [r for r in rows if r["pe_asked"]]
    assert len(asked) == 6 and all(r["reported_pe"] is not None for r in asked)
    assert all(r["reading"] == "model" and r["counted_by"] == "model" for r in asked)
