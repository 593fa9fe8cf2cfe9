"""Range of motion (issue 23 item 4): the declared decline against hand computations and
the slow twin, its own random stream, the last_rom_band state feature, a reward that
reads rom, and ROM in the live protocol and its log."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from physio_dsl.errors import PhysioError
from physio_dsl.runtime.session import LiveSession, open_live_session
from physio_dsl.schema import PatientProfile
from physio_dsl.schema.policy import LastROMBandFeature, StateSpec
from physio_dsl.twins.model import true_rom

from .test_runtime_script import plan_variant

ROOT = Path(__file__).resolve().parent.parent


def _profile(rom: dict[str, Any] | None) -> PatientProfile:
    data = yaml.safe_load((ROOT / "patients" / "average_performer.yaml").read_text())
    if rom is not None:
        data["rom"] = rom
    return PatientProfile.model_validate(data)


# Hand-computed from the documented default (full 120 degrees, onset PE 5, 6% per point):
# 120 x (1 - 0.06 x (PE - 5)) above PE 5, 120 at or below it.
@pytest.mark.parametrize(
    ("pe", "degrees"),
    [(0.0, 120.0), (3.0, 120.0), (5.0, 120.0), (6.0, 112.8), (8.0, 98.4), (10.0, 84.0)],
)
def test_the_default_decline_against_hand_computation(pe: float, degrees: float) -> None:
    from physio_dsl.kernels.rom import true_rom as kernel_rom

    patient = _profile({})
    assert true_rom(pe, patient) == pytest.approx(degrees, abs=1e-9)
    assert kernel_rom(pe, 120.0, 5.0, 0.06) == pytest.approx(degrees, abs=1e-9)


def test_a_patient_without_a_decline_has_no_rom() -> None:
    assert math.isnan(true_rom(8.0, _profile(None)))


def test_a_decline_that_reaches_zero_is_refused() -> None:
    with pytest.raises(ValueError, match="per_pe x \\(10 - onset_pe\\)"):
        _profile({"onset_pe": 0.0, "per_pe": 0.1})


def _model(rom: dict[str, Any] | None, state: StateSpec | None = None, reward: Any = None):
    from physio_dsl.compile import compile_model
    from physio_dsl.loader import load_plan

    b = load_plan(ROOT / "plans" / "paper_uniform_10.yaml")
    patients = [_profile(rom)]
    return compile_model(b.plan, patients, b.patterns[:2], reward or b.reward, state=state)


def _records(model: Any, policy: str = "heuristic", episodes: int = 20) -> list[dict[str, Any]]:
    from physio_dsl.sim.simulate import cell_indices, simulate

    pi, ki = cell_indices(model, episodes)
    return list(simulate(model, policy, pi, ki, seed=3).records())


def test_the_simulated_rom_is_the_twins_decline_without_measurement_error() -> None:
    patient = _profile({"measure_sd_deg": 0.0})
    rows = _records(_model({"measure_sd_deg": 0.0}))
    played = [r for r in rows if r["instructed_reps"] > 0]
    assert played and all(r["rom"] == true_rom(r["pe_score"], patient) for r in played)
    # Some sets over-exerted (the decline was exercised), some did not.
    assert {r["rom"] < 120.0 for r in played} == {True, False}


def test_the_measurement_error_has_the_declared_spread() -> None:
    patient = _profile({})
    rows = _records(_model({}), episodes=100)
    errors = np.array([r["rom"] - true_rom(r["pe_score"], patient) for r in rows])
    n = errors.size  # 2 patterns x 100 sessions x 18 sets
    assert n == 3600
    assert abs(errors.mean()) < 4 * 3.0 / math.sqrt(n)
    assert abs(errors.std(ddof=1) - 3.0) < 4 * 3.0 / math.sqrt(2 * n)


def test_rom_moves_no_other_draw() -> None:
    without = _records(_model(None))
    with_rom = _records(_model({}))
    assert "rom" not in without[0] and "rom" in with_rom[0]
    assert [{k: v for k, v in r.items() if k != "rom"} for r in with_rom] == without


def test_last_rom_band_reads_the_last_measured_rom() -> None:
    spec = StateSpec(
        features=[
            {"kind": "set"},
            {"kind": "last_rom_band", "edges": [100.0, 112.0]},
        ]
    )
    model = _model({}, state=spec)
    assert model.state.n_states == 18 * 4
    rows = _records(model, episodes=10)
    for i, r in enumerate(rows):
        band = r["state"] % 4
        if r["set"] == 1:
            assert band == 0  # none measured yet
            continue
        last = rows[i - 1]["rom"]  # every set of these sessions is played
        assert band == 1 + (last >= 100.0) + (last >= 112.0)
    assert {r["state"] % 4 for r in rows} == {0, 1, 2, 3}


def test_the_feature_declares_its_cardinality() -> None:
    feature = LastROMBandFeature(kind="last_rom_band", edges=[90.0])
    assert feature.dynamic and feature.cardinality(None) == 3  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="strictly increasing"):
        LastROMBandFeature(kind="last_rom_band", edges=[110.0, 100.0])


def _rom_reward() -> Any:
    from physio_dsl.schema.reward import RewardSpec

    return RewardSpec.model_validate(
        {
            "id": "keep_rom",
            "terms": [{"kind": "expression", "name": "rom_kept", "expr": "rom / 120"}],
        }
    )


def test_a_reward_term_reads_the_true_rom() -> None:
    patient = _profile({})
    rows = _records(_model({}, reward=_rom_reward()))
    assert all(
        r["reward_rom_kept"] == pytest.approx(true_rom(r["pe_score"], patient) / 120, abs=1e-12)
        for r in rows
    )


def test_a_reward_reading_rom_needs_every_patient_to_declare_a_decline() -> None:
    with pytest.raises(PhysioError, match="reads rom, but patient 'average_performer'"):
        _model(None, reward=_rom_reward())


# --- the live protocol and its log ------------------------------------------------------


def _live(tmp_path: Path) -> LiveSession:
    plan = plan_variant(tmp_path, "rom", feedback="after_set")
    return open_live_session(plan, "P001", "average_performer", "heuristic", tmp_path / "log")


def _send(session: LiveSession, **message: Any) -> list[dict[str, Any]]:
    return session.receive(json.dumps(message))


def test_an_observation_carries_the_robots_rom_into_feedback_and_the_log(tmp_path: Path) -> None:
    session = _live(tmp_path)
    _send(session, type="start")
    _send(session, type="observation", reps=9, rom=104.5)
    out = _send(session, type="answer", pe=4)
    assert out[0]["type"] == "feedback"
    assert (out[0]["rom"], out[0]["rom_source"]) == (104.5, "robot")
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert (row["rom"], row["rom_source"]) == (104.5, "robot")
    # A set without one logs none.
    _send(session, type="observation", reps=9)
    _send(session, type="answer", pe=4)
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert (row["rom"], row["rom_source"]) == (None, None)
    history = session.hello()["history"]
    assert [(h["rom"], h["rom_source"]) for h in history] == [(104.5, "robot"), (None, None)]


@pytest.mark.parametrize(
    ("rom", "words"),
    [
        ("ninety", "rom"),
        (-5, "greater than or equal to 0"),
        (400, "less than or equal to 360"),
        (True, "rom"),
        (None, None),  # null: no ROM, accepted
    ],
)
def test_a_malformed_rom_gets_an_error_reply(tmp_path: Path, rom: Any, words: str | None) -> None:
    session = _live(tmp_path)
    _send(session, type="start")
    out = _send(session, type="observation", reps=9, rom=rom)
    if words is None:
        assert out[0]["type"] == "question"
        return
    assert out[0]["type"] == "error" and words in out[0]["error"]
    # The session goes on: the same set takes a good observation.
    assert _send(session, type="observation", reps=9, rom=100)[0]["type"] == "question"


def test_a_non_finite_rom_gets_an_error_reply(tmp_path: Path) -> None:
    session = _live(tmp_path)
    _send(session, type="start")
    out = session.receive('{"type": "observation", "reps": 9, "rom": NaN}')
    assert out[0]["type"] == "error"


def test_a_recordings_rom_is_logged_as_the_imus(tmp_path: Path) -> None:
    plan = plan_variant(tmp_path, "rom", feedback="after_set")
    session = open_live_session(plan, "P001", "average_performer", "heuristic", tmp_path / "log")
    session._count_imu = lambda path, exercise: (8, 97.25)  # the perception package's answer
    recording = tmp_path / "set.csv"
    recording.write_text("")
    _send(session, type="start")
    _send(session, type="observation", imu=str(recording))
    _send(session, type="answer", pe=5)
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert (row["observed_reps"], row["rom"], row["rom_source"]) == (8, 97.25, "imu")
    # The robot's own ROM stands over the recording's.
    _send(session, type="observation", imu=str(recording), rom=101.0)
    _send(session, type="answer", pe=5)
    row = session.journal.records[-1]  # type: ignore[union-attr]
    assert (row["rom"], row["rom_source"]) == (101.0, "robot")


def test_a_resumed_session_replays_the_logged_rom(tmp_path: Path) -> None:
    session = _live(tmp_path)
    _send(session, type="start")
    _send(session, type="observation", reps=9, rom=104.5)
    _send(session, type="answer", pe=4)
    resumed = _live(tmp_path)
    history = resumed.hello()["history"]
    assert [(h["rom"], h["rom_source"]) for h in history] == [(104.5, "robot")]


def test_a_session_logged_before_rom_and_pain_were_columns_resumes(tmp_path: Path) -> None:
    """A physio-session/2 log written before the pain, body_part, rom and rom_source columns
    existed resumes: its lines read those as nothing heard or measured, and the sets logged
    after the resume carry them."""
    session = _live(tmp_path)
    _send(session, type="start")
    _send(session, type="observation", reps=9)
    _send(session, type="answer", pe=4)
    session.journal.close()  # type: ignore[union-attr]
    log = tmp_path / "log" / "session.jsonl"
    added = ("pain", "body_part", "rom", "rom_source")
    old = [json.loads(line) for line in log.read_text().splitlines()]
    assert all(row[k] is None for row in old for k in added)
    log.write_text(
        "".join(json.dumps({k: v for k, v in row.items() if k not in added}) + "\n" for row in old)
    )
    resumed = _live(tmp_path)
    assert [h["rom"] for h in resumed.hello()["history"]] == [None]
    assert _send(resumed, type="start")[0]["set"] == 2
    _send(resumed, type="observation", reps=8, rom=99.0)
    _send(resumed, type="answer", pe=5)
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert len(lines) == 2 and "rom" not in lines[0]
    assert (lines[1]["observed_reps"], lines[1]["rom"], lines[1]["rom_source"]) == (
        8,
        99.0,
        "robot",
    )


# --- the kernels against the pure-Python twin -------------------------------------------


@pytest.mark.parametrize("case_seed", range(6))
def test_kernel_rom_and_its_state_equal_the_twin(jit: Any, case_seed: int) -> None:
    from physio_dsl.schema.patient import ROMDecline

    from .randomized import random_case
    from .twin_runs import compile_case, kernel_and_twin

    case = random_case(case_seed)
    rng = np.random.default_rng(case_seed)
    # Random declines on every other patient (the rest measure none), the state reading it.
    case["patients"] = [
        p.model_copy(
            update={
                "rom": ROMDecline(
                    full_deg=float(rng.uniform(60, 170)),
                    onset_pe=float(rng.uniform(2, 7)),
                    per_pe=float(rng.uniform(0.0, 0.09)),
                    measure_sd_deg=float(rng.choice([0.0, 2.0, 6.0])),
                )
            }
            if i % 2 == 0
            else {}
        )
        for i, p in enumerate(case["patients"])
    ]
    edges = sorted(float(x) for x in rng.choice(np.arange(60.0, 170.0, 7.0), 2, replace=False))
    feature = LastROMBandFeature(kind="last_rom_band", edges=edges)
    case["state"] = StateSpec(features=[*case["state"].features, feature])
    model = compile_case(case)
    measured = 0
    for policy, e, result, twin in kernel_and_twin(case, model, case_seed, 2):
        for s, rec in enumerate(twin):
            where = (policy, e, s)
            kernel = result.rom[e, s]
            if rec["rom"] is None:
                assert np.isnan(kernel), where
            else:
                assert kernel == pytest.approx(rec["rom"], abs=1e-9), where
                measured += 1
            assert result.state[e, s] == rec["state"], where
            assert result.reward[e, s] == pytest.approx(rec["reward"], abs=1e-9), where
    assert measured > 0
