"""``physio sweep``: run or resume a declared sweep and write its results."""

from __future__ import annotations

from pathlib import Path

from ..loader.sweep import load_sweep
from ..research.backend import open_backend
from ..research.sweep import run_sweep
from .console import say


def sweep(
    file: Path,
    out: Path | None,
    backend: str,
    address: str | None,
    trials: int | None,
    storage: str | None = None,
) -> None:
    """Run ``file``'s sweep into ``out`` (default ``sweeps/<name>``) on ``backend``."""
    bundle = load_sweep(file)
    spec = bundle.spec
    folder = out if out is not None else Path("sweeps") / spec.name
    n = spec.trials if trials is None else trials
    with open_backend(backend, address) as runner:
        where = "this process" if runner.name == "local" else f"Ray ({_ray_where(runner)})"
        say(
            ("sweep", "bold"),
            f" {spec.name}: {n} trial(s) x {len(spec.seeds)} seed(s), "
            f"{spec.objective.measure} ({spec.objective.direction}), {spec.parallel} at a time, "
            f"on {where} -> {folder}",
        )
        result = run_sweep(bundle, folder, runner, n, log=say, storage=storage)
    best = result.best
    if best is not None:
        say(
            ("best", "green"),
            f": trial {best['trial']}, {spec.objective.measure} {best['objective_mean']:.4f}"
            f" +- {best['objective_sd']:.4f}, Eq. 2 reward {best['eq2_reward_mean']:.4f}"
            f" (seeds {best['seeds']})",
        )
    states: dict[str, int] = {}
    for row in result.rows:
        states[row["state"]] = states.get(row["state"], 0) + 1
    say(
        f"{len(result.rows)} trial(s): "
        + ", ".join(f"{v} {k}" for k, v in sorted(states.items()))
        + f"; ran {result.ran} now"
    )
    for path in result.files:
        say(f"wrote {path}")


def _ray_where(runner: object) -> str:
    started = getattr(runner, "started_locally", False)
    return "a local instance started for this run" if started else getattr(runner, "address", "")
