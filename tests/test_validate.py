"""``physio validate``: exit codes, one positioned line per problem, never a traceback."""

from __future__ import annotations

import ast
import json
import os
import resource
import shutil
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


SHORT_PLAN = """\
kind: plan
name: short_after_stroke
ability: 2
phases: [assistive, active]
blocks: [abduction, flexion]
sets_per_block: 2
goal_reps: 4
evaluate:
  patients: [low_performer]
  patterns: [struggling_day, drastic_decline]
  library: LIB
"""


def test_a_pattern_that_drops_after_a_short_plans_last_set_names_the_fix(tmp_path, capsys):
    """Issue 25, item 13: 2 phases x 2 blocks x 2 sets = 8 sets, and drastic_decline drops
    at a set from 4 to 15; the message says what to write, and what it says works."""
    (tmp_path / "plan.yaml").write_text(SHORT_PLAN.replace("LIB", str(ROOT / "patients")))
    assert main(["validate", str(tmp_path / "plan.yaml")]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (
        f"{tmp_path / 'plan.yaml'}:10:30: evaluate.patterns, item 2: pattern "
        "'drastic_decline' can drop at set 15, after the last set (8); leave it out, or "
        "evaluate with a pattern of your own (a copy with a new id) that drops by set 8 "
        "(at_set: {low: 4, high: 8})"
    )
    # The fix as written: a copy of the shipped pattern with a new id and that at_set.
    lib = tmp_path / "lib"
    shutil.copytree(ROOT / "patients", lib)
    shipped = (lib / "patterns" / "drastic_decline.yaml").read_text()
    assert "    low: 4\n    high: 15\n" in shipped
    (lib / "patterns" / "drastic_decline_short.yaml").write_text(
        shipped.replace("id: drastic_decline", "id: drastic_decline_short").replace(
            "high: 15", "high: 8"
        )
    )
    fixed = SHORT_PLAN.replace("LIB", str(lib)).replace(
        "drastic_decline]", "drastic_decline_short]"
    )
    (tmp_path / "plan.yaml").write_text(fixed)
    assert main(["validate", str(tmp_path / "plan.yaml")]) == 0
    assert capsys.readouterr().err.splitlines()[-1] == "ok: 1 file(s) valid"


HEAVY = ("numba", "numpy", "torch", "scipy", "stable_baselines3")
SHIPPED = ["plans", "patients", "policies", "perception"]
CLI = "from physio_dsl.cli import entry; entry()"


def _fresh_env(pycache: Path) -> dict[str, str]:
    # Bytecode cached (in a scratch folder) as in an installed package.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(pycache)
    return env


def _fresh_python(tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """``python -c ARGS...`` from the repository root, as an installed physio runs, with
    pydantic's plugin search left to physio."""
    env = _fresh_env(tmp_path)
    env.pop("PYDANTIC_DISABLE_PLUGINS", None)
    return subprocess.run(
        [sys.executable, "-c", *args], cwd=ROOT, env=env, capture_output=True, text=True
    )


def test_validation_imports_neither_numba_nor_numpy_nor_torch(tmp_path):
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", CLI, "validate", *SHIPPED],
        cwd=ROOT,
        env=_fresh_env(tmp_path),
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    imported = {ln.rsplit("|", 1)[1].strip() for ln in lines if ln.startswith("import time:")}
    assert "physio_dsl.loader.validate" in imported
    assert sorted(m for m in imported if m.split(".")[0] in HEAVY) == []
    assert not any(m.startswith(("physio_dsl.sim", "physio_dsl.kernels")) for m in imported)


def test_the_validate_process_declares_the_schema_without_field_help(tmp_path):
    # physio validate's process reads no field description (nor json); a check in the
    # same library process, and the JSON Schema, keep them (tests/test_field_help.py).
    script = "\n".join(
        [
            "import sys",
            "from physio_dsl.cli import entry",
            f"sys.argv = ['physio', 'validate', *{SHIPPED!r}]",
            "import atexit",
            "def report():",
            "    from physio_dsl.schema import PatientProfile",
            "    help = PatientProfile.model_fields['tolerance'].description",
            "    print('json' in sys.modules, help)",
            "atexit.register(report)",
            "entry()",
        ]
    )
    done = _fresh_python(tmp_path, script)
    assert (done.returncode, done.stdout.split()) == (0, ["False", "None"]), done.stderr
    library = _fresh_python(
        tmp_path,
        "from physio_dsl.cli import main; from physio_dsl.schema import PatientProfile\n"
        f"main(['validate', *{SHIPPED!r}])\n"
        "print(PatientProfile.model_fields['tolerance'].description)",
    )
    assert library.stdout.startswith("Exertion tolerance group"), library.stderr


def test_help_of_every_command_loads_no_command(tmp_path):
    from physio_dsl.cli import app

    names = [c.name or c.callback.__name__ for c in app.registered_commands]
    # Besides the CLI: the errors, and physio serve's network defaults (standard library).
    allowed = ["physio_dsl.errors", "physio_dsl.runtime", "physio_dsl.runtime.network"]
    code = (
        "import sys\n"
        "from physio_dsl.cli import main\n"
        f"ALLOWED = {allowed!r}\n"
        f"codes = [main([name, '--help']) for name in {names!r}] + [main(['--help'])]\n"
        "print(codes, sorted(m for m in sys.modules if m.startswith('physio_dsl.')"
        " and not m.startswith('physio_dsl.cli') and m not in ALLOWED),"
        f" [m for m in {HEAVY!r} if m in sys.modules])\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], env=_fresh_env(tmp_path), capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    last = done.stdout.strip().splitlines()[-1]
    assert last == f"{[0] * (len(names) + 1)} [] []"
    for name in names:
        assert f"physio {name}" in done.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["plans"],
        ["plans", "patients"],
        ["--json", "plans"],
        ["plans", "--json", "patients"],
        ["plans", "--json", "--json"],
        ["--strict", "plans"],
        ["plans", "--json", "patients", "--strict"],
    ],
)
def test_validate_is_parsed_as_typer_parses_it(args):
    """The fast path hands validate what typer's parser would have handed it."""
    import typer.main

    from physio_dsl.cli import _plain_validate, app

    command = typer.main.get_command(app).get_command(None, "validate")
    params = command.make_context("validate", list(args)).params
    # typer before 0.2x leaves click's strings here and converts them in its callback.
    paths = [Path(p) for p in params["paths"]]
    assert _plain_validate(["validate", *args]) == (paths, params["json_out"], params["strict"])


@pytest.mark.parametrize(
    "args",
    [
        [],
        ["validate"],
        ["validate", "--help"],
        ["validate", "-h", "a"],
        ["validate", "--jsn", "a"],
        ["validate", "--", "a"],
        ["validate", ""],
        ["show", "plans"],
    ],
)
def test_anything_else_is_left_to_typer(args):
    from physio_dsl.cli import _plain_validate

    assert _plain_validate(args) is None


def _printed_around_validate(tmp_path: Path, before: str, after: str) -> list[str]:
    """What ``before``, ``main(['validate', *SHIPPED])`` (as ``code``) and then ``after``
    print, in a fresh Python (which must exit 0)."""
    validate = f"from physio_dsl.cli import main\ncode = main(['validate', *{SHIPPED!r}])\n"
    done = _fresh_python(tmp_path, f"import os, sys\n{before}{validate}{after}")
    assert done.returncode == 0, done.stderr
    return done.stdout.split()


def test_validate_loads_neither_typer_nor_pydantic_plugins(tmp_path):
    printed = _printed_around_validate(
        tmp_path,
        "import pydantic.plugin._loader as plugins\n",
        "print(code, 'typer' in sys.modules, plugins._plugins,"
        " os.environ.get('PYDANTIC_DISABLE_PLUGINS'))\n",
    )
    # Exit 0, typer never imported, the plugin search never run, the environment restored.
    assert printed == ["0", "False", "None", "None"]


def test_validate_imports_no_package_metadata_and_restores_pydantic_s_plugin_loader(tmp_path):
    # The stand-in plugin loader spares importlib.metadata; pydantic's own comes back after.
    printed = _printed_around_validate(
        tmp_path,
        "",
        "print(code, 'importlib.metadata' in sys.modules,"
        " 'pydantic.plugin._loader' in sys.modules)\n"
        "import pydantic.plugin._loader as plugins\n"
        "print(hasattr(plugins, 'PYDANTIC_ENTRY_POINT_GROUP'),"
        " 'importlib.metadata' in sys.modules)\n",
    )
    assert printed == ["0", "False", "False", "True", "True"]


def test_validate_keeps_pydantic_s_plugin_loader_when_the_environment_sets_the_switch(tmp_path):
    # A user's own PYDANTIC_DISABLE_PLUGINS (here a list of names) is pydantic's to read.
    printed = _printed_around_validate(
        tmp_path,
        "os.environ['PYDANTIC_DISABLE_PLUGINS'] = 'some_plugin'\n",
        "import pydantic.plugin._loader as plugins\n"
        "print(code, hasattr(plugins, 'PYDANTIC_ENTRY_POINT_GROUP'), plugins._plugins)\n",
    )
    assert printed == ["0", "True", "{}"]


# Never loaded by validate of good files: the command-line framework (typer parses the
# other commands), anything numerical.
NOT_FOR_VALIDATE = (
    "typer",
    "click",
    "rich",
    "difflib",  # suggestions for a misspelt name: good files need none
    *HEAVY,
)
# The physio_dsl modules validate may load: the schema, the loader, and the CLI's own.
VALIDATE_PACKAGES = ("physio_dsl.schema.", "physio_dsl.loader.")
VALIDATE_MODULES = {
    "physio_dsl",
    "physio_dsl.errors",
    "physio_dsl.cli",
    "physio_dsl.cli.console",
    "physio_dsl.cli.validate",
    "physio_dsl.schema",
    "physio_dsl.loader",
}


def test_validate_imports_the_schema_and_the_loader_and_nothing_heavier(tmp_path):
    code = (
        "import sys\n"
        "before = set(sys.modules)\n"
        "from physio_dsl.cli import main\n"
        f"code = main(['validate', *{SHIPPED!r}])\n"
        "print(code, sorted(set(sys.modules) - before))\n"
    )
    done = _fresh_python(tmp_path, code)
    assert done.returncode == 0, done.stderr
    code_out, _, listed = done.stdout.strip().partition(" ")
    assert code_out == "0"
    loaded = set(ast.literal_eval(listed))
    ours = {m for m in loaded if m.split(".")[0] == "physio_dsl"}
    assert sorted(m for m in ours - VALIDATE_MODULES if not m.startswith(VALIDATE_PACKAGES)) == []
    assert (
        sorted(
            m
            for m in loaded
            if m.startswith(tuple(f"{n}." for n in NOT_FOR_VALIDATE)) or m in NOT_FOR_VALIDATE
        )
        == []
    )
    # Every kind of document was checked: the whole schema was loaded.
    assert {f"physio_dsl.schema.{m}" for m in ("plan", "policy", "sweep", "course")} <= ours


def test_models_made_after_validate_look_for_pydantic_plugins_again(tmp_path):
    printed = _printed_around_validate(
        tmp_path,
        "from pydantic import BaseModel\n",
        "class Later(BaseModel):\n"
        "    x: int\n"
        "from pydantic.plugin import _loader\n"
        "print(code, Later(x=1).x, _loader._plugins, 'importlib.metadata' in sys.modules)\n",
    )
    # pydantic's own loader, imported when the later model was made, ran its search.
    assert printed == ["0", "1", "{}", "True"]


def test_validate_leaves_next_to_no_cyclic_garbage_and_the_collector_on(tmp_path):
    # validate runs with the cyclic collector off (it would only rescan what the imports
    # made); that stays sound while a run, good files or bad, leaves little for it to find.
    code = (
        "import gc\n"
        "gc.disable()\n"
        "from physio_dsl.cli import main\n"
        "gc.collect()\n"
        f"codes = [main(['validate', *{SHIPPED!r}]), main(['validate', 'tests/data/invalid'])]\n"
        "garbage = gc.collect()\n"
        "gc.enable()\n"
        "codes.append(main(['validate', 'plans']))\n"
        "print(codes, gc.isenabled(), garbage)\n"
    )
    done = _fresh_python(tmp_path, code)
    assert done.returncode == 0, done.stderr
    codes, enabled, garbage = done.stdout.strip().rsplit(" ", 2)
    assert (codes, enabled) == ("[0, 1, 0]", "True")  # switched back on after validate
    assert int(garbage) < 5_000  # objects in cycles left by both runs: 432 when measured


def test_validate_leaves_what_it_made_to_the_end_of_the_process(tmp_path):
    # The console entry ends validate's process without the interpreter's teardown: exit
    # handlers still run and the streams are flushed, but nothing is torn down after them
    # (an object that speaks when deleted at teardown stays silent).
    script = "\n".join(
        [
            "import atexit, sys",
            "class Loud:",
            "    def __del__(self): print('torn down', flush=True)",
            "kept = Loud()",
            "atexit.register(lambda: print('handler ran'))",
            "from physio_dsl.cli import entry",
            f"sys.argv = ['physio', 'validate', *{SHIPPED!r}]",
            "entry()",
        ]
    )
    done = _fresh_python(tmp_path, script)
    assert (done.returncode, done.stdout.splitlines()) == (0, ["handler ran"]), done.stderr
    assert done.stderr.splitlines()[-1].startswith("ok: ")
    invalid = _fresh_python(
        tmp_path, script.replace(f"*{SHIPPED!r}", "'tests/data/invalid/unknown_key.yaml'")
    )
    assert (invalid.returncode, invalid.stdout.splitlines()) == (1, ["handler ran"])
    assert "unknown field" in invalid.stderr


def _cpu_seconds(args: list[str], env: dict[str, str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(args, cwd=ROOT, env=env, capture_output=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def test_validate_starts_nearly_as_fast_as_importing_pydantic(tmp_path):
    # CPU time, not wall time, and the best of three runs each: robust on a loaded machine.
    # On a quiet machine validate takes about 2.2-2.4x the bare import (docs/architecture.md,
    # benchmarks/validate_start.py). The bound catches a numerical package imported at
    # start (numba alone adds seconds); the instruction count measures the rest.
    env = _fresh_env(tmp_path)
    bare = [sys.executable, "-c", "import pydantic, yaml"]
    validate = [sys.executable, "-c", CLI, "validate", *SHIPPED]
    for args in (bare, validate):  # warm the bytecode cache and the file system
        _cpu_seconds(args, env)
    t_bare = min(_cpu_seconds(bare, env) for _ in range(3))
    t_validate = min(_cpu_seconds(validate, env) for _ in range(3))
    assert t_validate < 8 * t_bare, f"validate {t_validate:.3f} s, bare import {t_bare:.3f} s"


def test_schema_command_writes_and_checks(tmp_path, capsys):
    assert main(["schema", "--out", str(tmp_path)]) == 0
    from physio_dsl.schema import DOCUMENT_KINDS

    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == sorted(f"{kind}.schema.json" for kind in DOCUMENT_KINDS)
    assert main(["schema", "--check", "--out", str(tmp_path)]) == 0
    (tmp_path / "plan.schema.json").write_text("{}")
    assert main(["schema", "--check", "--out", str(tmp_path)]) == 1


def test_folders_are_searched_as_rglob_searches_them(tmp_path):
    from physio_dsl.loader.validate import collect_yaml_files

    (tmp_path / "a" / "deep" / "er").mkdir(parents=True)
    (tmp_path / "folder.yaml").mkdir()  # a folder, not a file
    (tmp_path / "elsewhere").mkdir()
    for name in (
        "a/one.yaml",
        "a/two.yml",
        "a/deep/three.yaml",
        "a/deep/er/.hidden.yaml",
        "a/notes.txt",
        "a/upper.YAML",
        "a/.yaml",
        "folder.yaml/inside.yaml",
        "elsewhere/linked.yaml",
    ):
        (tmp_path / name).write_text("kind: patient\n")
    (tmp_path / "a" / "link.yaml").symlink_to(tmp_path / "a" / "one.yaml")
    (tmp_path / "a" / "dangling.yaml").symlink_to(tmp_path / "nowhere.yaml")
    (tmp_path / "a" / "linked_folder").symlink_to(tmp_path / "elsewhere")
    reference = sorted(
        p for p in tmp_path.rglob("*") if p.suffix in (".yaml", ".yml") and p.is_file()
    )
    files, problems = collect_yaml_files([tmp_path])
    assert problems == []
    assert files == reference
    assert tmp_path / "a" / "link.yaml" in files
    assert tmp_path / "a" / "linked_folder" / "linked.yaml" not in files
