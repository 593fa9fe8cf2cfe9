"""The options commands share: the plan is positional, one --seed, one --noise-sd."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from physio_dsl.cli import app, main
from physio_dsl.cli.options import NOISE_SD_MAX

ROOT = Path(__file__).resolve().parent.parent
PLAN = str(ROOT / "plans" / "paper_uniform_10.yaml")
SEEDED_PLAN = ROOT / "plans" / "strengthening.yaml"  # evaluate.seed: 11
CONFIG = str(ROOT / "policies" / "paper_q.yaml")


class _Called(BaseException):  # main() turns any Exception into a message
    """Raised by a stand-in for the library so a command stops where its work begins."""


def _capture(monkeypatch: pytest.MonkeyPatch, module: Any, name: str) -> dict[str, Any]:
    seen: dict[str, Any] = {}

    def stand_in(*args: Any, **kwargs: Any) -> None:
        seen.update(args=args, kwargs=kwargs)
        raise _Called

    monkeypatch.setattr(module, name, stand_in)
    return seen


def _run_until_called(argv: list[str]) -> None:
    with pytest.raises(_Called):
        main(argv)


def test_train_takes_the_plan_as_its_second_argument(monkeypatch):
    from physio_dsl.cli import train

    seen = _capture(monkeypatch, train, "train_policy")
    _run_until_called(["train", CONFIG, PLAN, "--seed", "4"])
    assert seen["kwargs"]["plan"] == Path(PLAN) and seen["kwargs"]["seed"] == 4
    assert seen["kwargs"]["command"] == ["physio", "train", CONFIG, PLAN, "--seed", "4"]
    _run_until_called(["train", CONFIG])
    assert seen["kwargs"]["plan"] is None and seen["kwargs"]["seed"] is None


def test_bench_takes_the_plan_as_an_optional_argument(monkeypatch):
    from physio_dsl.cli import bench

    seen = _capture(monkeypatch, bench, "run_all")
    _run_until_called(["bench", PLAN, "--no-train"])
    assert seen["args"] == (Path(PLAN), 1.5, False)
    _run_until_called(["bench", "--no-train"])
    assert seen["args"][0] == bench.shipped_plan_path()


def test_tui_defaults_to_the_plans_seed(monkeypatch):
    pytest.importorskip("textual")
    import tui

    seen = _capture(monkeypatch, tui, "make_app")
    _run_until_called(["tui", str(SEEDED_PLAN)])
    assert seen["kwargs"]["seed"] == 11
    _run_until_called(["tui", str(SEEDED_PLAN), "--seed", "0"])
    assert seen["kwargs"]["seed"] == 0


def test_reps_eval_count_and_seed(monkeypatch):
    import physio_dsl.perception.reps_eval as reps_eval

    seen = _capture(monkeypatch, reps_eval, "evaluate_reps")
    _run_until_called(["reps-eval", "--count", "7"])
    assert seen["kwargs"]["n"] == 7 and seen["kwargs"]["seed"] == 0
    _run_until_called(["reps-eval", "-n", "3", "--seed", "5"])
    assert seen["kwargs"]["n"] == 3 and seen["kwargs"]["seed"] == 5


def _commands_with(option: str) -> list[str]:
    import typer.main

    group = typer.main.get_command(app)
    names = []
    for name, command in group.commands.items():  # type: ignore[attr-defined]
        if any(option in getattr(p, "opts", ()) for p in command.params):
            names.append(name)
    return sorted(names)


def test_every_seed_and_noise_option_is_the_same_option():
    assert _commands_with("--seed") == [
        "course",
        "eval",
        "fit",
        "ope",
        "reps-eval",
        "run",
        "serve",
        "sim",
        "train",
        "tui",
    ]
    assert _commands_with("--noise-sd") == ["eval", "sim"]
    assert _commands_with("--plan") == []
    assert _commands_with("--n") == []


@pytest.mark.parametrize(
    "argv",
    [
        ["sim", PLAN],
        ["eval", PLAN, "--policy", "fixed"],
        ["run", PLAN],
        ["train", CONFIG],
        ["tui", PLAN],
        ["reps-eval"],
    ],
    ids=lambda argv: argv[0],
)
def test_a_negative_seed_is_a_usage_error_everywhere(argv, capsys):
    assert main([*argv, "--seed", "-1"]) == 2
    err = capsys.readouterr().err
    assert "--seed" in err and "Traceback" not in err


@pytest.mark.parametrize("bad", ["-0.5", str(NOISE_SD_MAX + 0.5), "lots"])
@pytest.mark.parametrize(
    "argv", [["sim", PLAN], ["eval", PLAN, "--policy", "fixed"]], ids=lambda a: a[0]
)
def test_noise_sd_has_one_range_everywhere(argv, bad, capsys):
    assert main([*argv, "--noise-sd", bad]) == 2
    err = capsys.readouterr().err
    assert "--noise-sd" in err and "Traceback" not in err


def test_the_noise_range_is_the_documents_range():
    from physio_dsl.schema import EvaluateSpec, PatientProfile
    from physio_dsl.schema.policy import TrainSpec

    for model in (PatientProfile, EvaluateSpec, TrainSpec):
        bounds = {type(m).__name__: m for m in model.model_fields["noise_sd"].metadata}
        assert bounds["Ge"].ge == 0.0 and bounds["Le"].le == NOISE_SD_MAX, model.__name__
