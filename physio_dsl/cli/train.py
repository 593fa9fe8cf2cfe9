"""``physio train``: train a policy config and write its policy folder."""

from __future__ import annotations

from pathlib import Path

from ..agents.training import train_policy
from .console import print_json, say


def train(
    config: Path,
    plan: Path | None,
    steps: int | None,
    seed: int | None,
    out: Path | None,
    eval_freq: int | None,
    progress: bool,
    json_out: bool,
) -> None:
    """Train ``config`` (on ``plan`` when given) and save the policy folder."""
    # The command as it was given, rebuilt from the parsed options (``main(argv)`` may be
    # called from Python, where sys.argv belongs to someone else).
    command = ["physio", "train", str(config)]
    if plan is not None:
        command.append(str(plan))
    for flag, value in (
        ("--steps", steps),
        ("--seed", seed),
        ("--out", out),
        ("--eval-freq", eval_freq),
    ):
        if value is not None:
            command += [flag, str(value)]
    outcome = train_policy(
        config,
        plan=plan,
        steps=steps,
        seed=seed,
        out=out,
        command=command,
        progress=progress,
        eval_freq=eval_freq,
        log=say,
    )
    meta = outcome.meta
    say(
        ("trained", "green"),
        f" {meta['name']}: {meta['steps']:,} steps in {meta['training_seconds']:.2f} s, final "
        f"training reward {meta['final_training_reward']}, seed {meta['seed']} -> {outcome.path}",
    )
    if json_out:
        print_json(meta)


def train_offline(
    config: Path,
    plan: Path | None,
    logs: list[Path],
    out: Path | None,
    penalty: float,
    force: bool,
    seed: int | None,
    json_out: bool,
) -> None:
    """Learn ``config``'s table from logged sessions; save it if the ope gate passes."""
    from ..ope.offline import train_from_logs

    command = ["physio", "train", str(config), *([str(plan)] if plan else [])]
    command += [arg for p in logs for arg in ("--from-logs", str(p))]
    command += ["--penalty", str(penalty), *(["--force"] if force else [])]
    outcome = train_from_logs(
        config,
        logs,
        plan=plan,
        out=out,
        penalty=penalty,
        force=force,
        seed=0 if seed is None else seed,
        command=command,
        log=say,
    )
    verdict = "passed" if outcome.passed else "failed, saved with --force"
    say(
        ("trained", "green"),
        f" {outcome.meta['name']} from logs (gate {verdict}) -> {outcome.path}",
    )
    if json_out:
        print_json(outcome.meta)
