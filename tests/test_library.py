"""Patients and patterns by id in a plan: looked up in a patient library folder."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main
from physio_dsl.errors import InvalidDocument
from physio_dsl.loader import load_plan

ROOT = Path(__file__).resolve().parent.parent

PLAN = """\
kind: plan
name: by_id
ability: 2
phases: [assistive, active]
goal_reps: 10
evaluate:
  patients: [{patients}]
  patterns: [{patterns}]
  policies: [fixed, heuristic]
  episodes: 2
{extra}"""


def _plan(
    folder: Path,
    patients: str = "average_performer, low_performer",
    patterns: str = "struggling_day, good_day",
    extra: str = "",
) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "plan.yaml"
    path.write_text(PLAN.format(patients=patients, patterns=patterns, extra=extra))
    return path


def _problems(path: Path) -> list[str]:
    with pytest.raises(InvalidDocument) as exc:
        load_plan(path)
    return [p.format() for p in exc.value.problems]


def test_ids_resolve_against_the_shipped_patients(tmp_path, capsys):
    plan = _plan(tmp_path / "clinic")  # no patients/ folder anywhere near it
    bundle = load_plan(plan)
    assert [p.id for p in bundle.patients] == ["low_performer", "average_performer"]
    assert [p.id for p in bundle.patterns] == ["struggling_day", "good_day"]  # paper order
    assert main(["validate", str(plan)]) == 0
    out = tmp_path / "out.jsonl"
    assert main(["sim", str(plan), "--out", str(out)]) == 0
    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert {(r["tolerance"], r["pattern"]) for r in records} == {
        (t, p) for t in ("low", "average") for p in ("good_day", "struggling_day")
    }


def test_a_shipped_plan_copied_with_ids_validates_and_simulates(tmp_path):
    text = (ROOT / "plans" / "paper_uniform_10.yaml").read_text()
    text = text.replace("[../patients]", "[low_performer, average_performer, high_performer]")
    text = text.replace("[../patients/patterns]", "[linear, struggling_day]")
    text = "\n".join(ln for ln in text.splitlines() if "../policies/" not in ln)
    plan = tmp_path / "paper_ids.yaml"
    plan.write_text(text)
    assert main(["validate", str(plan)]) == 0
    out = tmp_path / "out.jsonl"
    assert main(["sim", str(plan), "--patient", "high", "--out", str(out)]) == 0
    assert len(out.read_text().splitlines()) == 2 * 18


def _library(folder: Path, noise_sd: float) -> Path:
    (folder / "patterns").mkdir(parents=True)
    patient = (ROOT / "patients" / "average_performer.yaml").read_text()
    assert "noise_sd" in patient
    lines = [
        f"noise_sd: {noise_sd}" if ln.startswith("noise_sd:") else ln for ln in patient.splitlines()
    ]
    (folder / "mine.yaml").write_text("\n".join(lines) + "\n")  # id: average_performer
    pattern = (ROOT / "patients" / "patterns" / "good_day.yaml").read_text()
    (folder / "patterns" / "good_day.yaml").write_text(pattern)
    return folder


def test_an_explicit_library_wins_and_is_the_only_place_looked(tmp_path):
    _library(tmp_path / "my_patients", noise_sd=0.25)
    plan = _plan(
        tmp_path / "plans",
        patients="average_performer",
        patterns="good_day",
        extra="  library: ../my_patients\n",
    )
    bundle = load_plan(plan)
    assert [p.noise_sd for p in bundle.patients] == [0.25]
    assert [p.id for p in bundle.patterns] == ["good_day"]
    plan = _plan(tmp_path / "plans", patients="high_performer", extra="  library: ../my_patients\n")
    assert _problems(plan) == [
        f"{plan}:7:14: evaluate.patients, item 1: unknown patient 'high_performer' "
        "(known: average_performer)",
        f"{plan}:8:14: evaluate.patterns, item 1: unknown pattern 'struggling_day' "
        "(known: good_day)",
    ]


def test_a_patients_folder_in_the_clinicians_repository_comes_first(tmp_path):
    repo = tmp_path / "clinic"
    (repo / ".git").mkdir(parents=True)
    _library(repo / "patients", noise_sd=0.75)
    plan = _plan(repo / "plans" / "shoulder", patients="average_performer, high_performer")
    bundle = load_plan(plan)
    noise = {p.id: p.noise_sd for p in bundle.patients}
    assert noise["average_performer"] == 0.75  # the repository's own
    assert noise["high_performer"] != 0.75  # not there: the shipped one


def test_an_unknown_id_is_a_positioned_error_with_a_suggestion(tmp_path, capsys):
    plan = _plan(tmp_path, patients="averge_performer", patterns="good_day, strugling_day")
    assert main(["validate", str(plan)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[:2] == [
        f"{plan}:7:14: evaluate.patients, item 1: unknown patient 'averge_performer'; did you mean "
        "'average_performer'? (known: average_performer, high_performer, low_performer)",
        f"{plan}:8:24: evaluate.patterns, item 2: unknown pattern 'strugling_day'; did you mean "
        "'struggling_day'? (known: drastic_decline, good_day, linear, linear_increase, "
        "slow_decline, struggling_day)",
    ]


def test_a_shortened_id_is_suggested_in_full(tmp_path):
    plan = _plan(tmp_path, patients="average")
    assert _problems(plan) == [
        f"{plan}:7:14: evaluate.patients, item 1: unknown patient 'average'; did you mean "
        "'average_performer'? (known: average_performer, high_performer, low_performer)"
    ]


def test_a_missing_library_folder_is_a_positioned_error(tmp_path, capsys):
    plan = _plan(tmp_path, extra="  library: ../nowhere\n")
    assert main(["validate", str(plan)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith(
        f"{plan}:11:12: evaluate.library: patient library folder not found: '../nowhere'"
    )


def test_paths_work_exactly_as_before(tmp_path, capsys):
    for name in ("paper_uniform_10", "early_mobility", "strengthening"):
        load_plan(ROOT / "plans" / f"{name}.yaml")
    # A file next to the plan named without .yaml is still a path, not an id.
    (tmp_path / "average_performer").write_text(
        (ROOT / "patients" / "high_performer.yaml").read_text()
    )
    plan = _plan(tmp_path, patients="average_performer")
    assert [p.id for p in load_plan(plan).patients] == ["high_performer"]
    plan = _plan(tmp_path, patients="../patients/average_performer.yaml, some/where")
    assert main(["validate", str(plan)]) == 1
    err = capsys.readouterr().err
    assert "patient file not found: '../patients/average_performer.yaml'" in err
    assert "patient file not found: 'some/where'" in err
    assert "unknown patient" not in err


def test_validating_a_plan_with_ids_imports_no_numerical_package(tmp_path):
    plan = _plan(tmp_path / "clinic")
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "from physio_dsl.cli import entry; entry()"]
        + ["validate", str(plan)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    imported = {
        ln.rsplit("|", 1)[1].strip() for ln in done.stderr.splitlines() if "import time:" in ln
    }
    assert not {m for m in imported if m.split(".")[0] in ("numba", "numpy", "torch", "scipy")}


def test_the_same_plan_resolves_the_same_files_from_any_folder(tmp_path, capsys, monkeypatch):
    """Issue 25, item 1: ``cd plans && physio show p.yaml`` used physio's own profiles, not
    the repository's, so a profile edited to noise_sd 1.0 showed as 0.5."""
    repo = tmp_path / "clinic"
    (repo / ".git").mkdir(parents=True)
    _library(repo / "patients", noise_sd=1.0)
    _plan(repo / "plans", patients="average_performer", patterns="good_day")

    def shown(cwd: Path, plan: str) -> tuple[dict[str, str], dict[str, float], list[str]]:
        monkeypatch.chdir(cwd)
        assert main(["show", plan, "--json"]) == 0
        view = json.loads(capsys.readouterr().out)
        files = {e["id"]: str((cwd / e["file"]).resolve()) for e in view["patients"]}
        files |= {e["id"]: str((cwd / e["file"]).resolve()) for e in view["patterns"]}
        noise = {e["id"]: e["noise_sd"] for e in view["patients"]}
        libraries = [str((cwd / f).resolve()) for f in view["libraries"]]
        return files, noise, libraries

    from_root = shown(repo, "plans/plan.yaml")
    from_plans = shown(repo / "plans", "plan.yaml")
    assert from_root == from_plans
    files, noise, libraries = from_plans
    assert files == {
        "average_performer": str((repo / "patients" / "mine.yaml").resolve()),
        "good_day": str((repo / "patients" / "patterns" / "good_day.yaml").resolve()),
    }
    assert noise == {"average_performer": 1.0}
    assert libraries[0] == str((repo / "patients").resolve())
    # The text view names the folder it used.
    assert main(["show", "plan.yaml"]) == 0
    out = capsys.readouterr().out
    assert f"  Patient library: ids are looked up in {(repo / 'patients').resolve()}, then " in out
    assert "noise sd 1 reps (" in out


def _shown_by_pathlib(path: str) -> str:
    # The reference: pathlib's resolve and relative_to, which display_path spares.
    folder, name = os.path.split(path)
    if name in ("", ".", "..") or os.path.islink(path):
        real = Path(path).resolve()
    else:
        real = Path(folder or ".").resolve() / name
    try:
        return str(real.relative_to(Path.cwd().resolve()))
    except ValueError:
        return path


def test_display_path_shows_paths_as_pathlib_resolves_them(tmp_path, monkeypatch):
    from physio_dsl.loader.documents import display_path

    (tmp_path / "plans" / "deep").mkdir(parents=True)
    (tmp_path / "plans" / "a.yaml").write_text("kind: plan\n")
    (tmp_path / "elsewhere.yaml").write_text("kind: plan\n")
    (tmp_path / "plans" / "link.yaml").symlink_to(tmp_path / "elsewhere.yaml")
    (tmp_path / "linked").symlink_to(tmp_path / "plans")
    monkeypatch.chdir(tmp_path / "plans")
    cases = [
        "a.yaml",
        "./a.yaml",
        "deep//../a.yaml",
        "link.yaml",
        "../linked/a.yaml",
        "../linked/deep/x.yaml",
        "../linked/deep/../a.yaml",
        str(tmp_path / "linked" / "deep" / "y.yaml"),
        "../elsewhere.yaml",
        str(tmp_path / "plans" / "deep"),
        ".",
        "..",
        "deep/",
        "missing/b.yaml",
        "/",
    ]
    shown = {case: display_path(Path(case)) for case in cases}
    assert shown == {case: _shown_by_pathlib(str(Path(case))) for case in cases}
    # A linked file outside the working folder is shown as named; a linked folder that
    # leads back inside is shown from the working folder.
    assert (shown["link.yaml"], shown["../linked/a.yaml"], shown["."]) == (
        "link.yaml",
        "a.yaml",
        ".",
    )
