"""``physio validate``: exit codes, one positioned line per problem, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from physio_dsl.cli import main

ROOT = Path(__file__).resolve().parent.parent
INVALID = sorted((Path(__file__).parent / "data" / "invalid").glob("*.yaml"))


def test_shipped_content_is_valid(capsys):
    assert (
        main(["validate", str(ROOT / "plans"), str(ROOT / "patients"), str(ROOT / "policies")]) == 0
    )
    assert "valid" in capsys.readouterr().err


@pytest.mark.parametrize("path", INVALID, ids=lambda p: p.stem)
def test_each_broken_file_gives_its_positioned_message(path, capsys):
    expected = path.read_text(encoding="utf-8").splitlines()[0].removeprefix("# expect: ")
    assert main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    first = err.splitlines()[0]
    assert first.startswith(
        str(path.relative_to(Path.cwd())) if path.is_relative_to(Path.cwd()) else str(path)
    )
    assert expected in first
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "content, message",
    [
        (b"", "the file is empty"),
        (b"# only a comment\n", "the file is empty"),
        (b"\x00\x01\x02garbage\xff\xfe", "not a text file"),
        (b"\xff\xfe\xfa not utf8", "not UTF-8"),
        (b"kind: plan\n\tname: x\n", "YAML syntax error"),
        (b"kind: plan\n---\nkind: plan\n", "more than one YAML document"),
        (b"just a string", "expected a YAML mapping"),
    ],
)
def test_unreadable_files_are_problems_not_crashes(tmp_path, capsys, content, message):
    path = tmp_path / "broken.yaml"
    path.write_bytes(content)
    assert main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    assert "broken.yaml:" in err and message in err
    assert "Traceback" not in err


def test_one_line_per_problem_and_json_report(tmp_path, capsys):
    path = tmp_path / "two.yaml"
    path.write_text(
        "kind: patient\nid: Bad Id\ntolerance: medium\npe: {under_1rep: 1, over_1rep: 5}\n"
    )
    assert main(["validate", "--json", str(path)]) == 1
    out, err = capsys.readouterr()
    report = json.loads(out)
    assert report["ok"] is False
    assert [(p["line"], p["loc"]) for p in report["problems"]] == [(2, "id"), (3, "tolerance")]
    lines = [ln for ln in err.splitlines() if ln.startswith(str(path))]
    assert len(lines) == 2
    assert lines[0].split(":")[1:4] == ["2", "5", " id"]


def test_missing_path_is_a_problem_and_no_path_is_a_usage_error(capsys):
    assert main(["validate", "no/such/place.yaml"]) == 1
    assert "file or folder not found" in capsys.readouterr().err
    assert main(["validate"]) == 2


def test_problems_in_a_referenced_file_are_reported(tmp_path, capsys):
    (tmp_path / "p.yaml").write_text("kind: patient\nid: p\ntolerance: low\n")
    plan = (ROOT / "plans" / "paper_uniform_10.yaml").read_text()
    plan = plan.replace("patients: [../patients]", "patients: [p.yaml]")
    plan = plan.replace("../patients/patterns", str(ROOT / "patients" / "patterns"))
    (tmp_path / "plan.yaml").write_text(plan)
    assert main(["validate", str(tmp_path / "plan.yaml")]) == 1
    err = capsys.readouterr().err
    assert "referenced patient file 'p.yaml' is invalid" in err
    assert "p.yaml:1:1: pe: required field 'pe' is missing" in err


def test_pattern_longer_than_the_plan_is_refused(tmp_path, capsys):
    (tmp_path / "short.yaml").write_text(
        "kind: pattern\nid: short\ncurve: {kind: per_set, values: [1, 1, 1]}\n"
    )
    plan = (ROOT / "plans" / "paper_uniform_10.yaml").read_text()
    plan = plan.replace("patterns: [../patients/patterns]", "patterns: [short.yaml]")
    plan = plan.replace("[../patients]", f"[{ROOT / 'patients'}]")
    (tmp_path / "plan.yaml").write_text(plan)
    assert main(["validate", str(tmp_path / "plan.yaml")]) == 1
    assert "lists 3 per-set values but the plan has 18 sets" in capsys.readouterr().err


def test_validation_imports_neither_numba_nor_torch():
    folders = [str(ROOT / d) for d in ("plans", "patients", "policies")]
    code = (
        "import sys\n"
        "from physio_dsl.cli import main\n"
        f"rc = main(['validate', *{folders!r}])\n"
        "heavy = ('numba', 'torch', 'stable_baselines3', 'numpy')\n"
        "print(rc, [m for m in heavy if m in sys.modules])\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "0 []"


def test_schema_command_writes_and_checks(tmp_path, capsys):
    assert main(["schema", "--out", str(tmp_path)]) == 0
    from physio_dsl.schema import DOCUMENT_KINDS

    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == sorted(f"{kind}.schema.json" for kind in DOCUMENT_KINDS)
    assert main(["schema", "--check", "--out", str(tmp_path)]) == 0
    (tmp_path / "plan.schema.json").write_text("{}")
    assert main(["schema", "--check", "--out", str(tmp_path)]) == 1
