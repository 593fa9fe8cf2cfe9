"""Every ``physio`` command's options and help, registered on the app without the work.

Each command here only declares its arguments; its body imports the module that does the
work (``cli/<command>.py``) when the command runs. ``physio --help`` and ``physio CMD --help``
therefore import nothing but typer (and the standard-library module of ``physio serve``'s
network defaults), and ``physio validate`` never loads the simulator.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from ..runtime.network import DEFAULT_HEARTBEAT, DEFAULT_HOST
from .application import app
from .options import (
    cohort_option,
    episodes_option,
    json_option,
    noise_sd_option,
    plan_argument,
    seed_option,
    sessions_option,
)

POLICY_HELP = (
    "fixed, random, heuristic, oracle, belief, a trained policy folder, or the config name of "
    "a trained policy in the policy store (the newest)."
)
CATALOGUE_HELP = "Exercise catalogue YAML (default: the built-in one)."
INTERPRETER_HELP = (
    "offline (the rules, with the wordllama embedding when installed; no network), "
    "rules, embed or llm."
)
BACKEND_HELP = (
    "local (this machine) or ray: Ray tasks on the cluster --address or $RAY_ADDRESS names, "
    "else on a local Ray instance started for the run (needs the research extra)."
)
ADDRESS_HELP = "Ray cluster address (default: $RAY_ADDRESS, else a local instance)."
LAST_PE_HELP = (
    "Mean PE heard in the patient's previous session, for a policy with a last_session_pe "
    "feature (default: no previous session)."
)
AFTER_HELP = "The patient's previous session log folder (a --log of physio serve): its mean PE."
EXPLORE_HELP = (
    "Explore with this chance per set (epsilon) among the adjustments the safety limits allow, "
    "logging each action's probability for off-policy evaluation (default: the plan's explore)."
)


def _explore_option() -> Any:
    return typer.Option(None, "--explore", min=0.0, max=1.0, help=EXPLORE_HELP, metavar="EPS")


def _last_pe_option() -> Any:
    return typer.Option(None, "--last-pe", min=0.0, max=10.0, help=LAST_PE_HELP)


def _after_option() -> Any:
    return typer.Option(None, "--after", help=AFTER_HELP, metavar="LOG")


def _interpreter_option() -> Any:
    return typer.Option("offline", "--interpreter", "-i", help=INTERPRETER_HELP)


def _catalogue_option() -> Any:
    return typer.Option(None, "--catalogue", help=CATALOGUE_HELP)


def _backend_option() -> Any:
    return typer.Option("local", "--backend", help=BACKEND_HELP)


def _address_option() -> Any:
    return typer.Option(None, "--address", help=ADDRESS_HELP, show_default=False)


@app.command()
def validate(
    paths: list[Path] = typer.Argument(
        ..., help="YAML files or folders (searched recursively).", metavar="PATH"
    ),
    json_out: bool = json_option("the report"),
    strict: bool = typer.Option(
        False, "--strict", help="Count warnings as problems (exit 1); for hooks and CI."
    ),
) -> None:
    """Validate plans, patients, patterns, rewards and policy configs.

    Exit 0 when every file is valid, 1 when any is not. Each problem is one line on stderr:
    FILE:LINE:COL: LOC: MESSAGE. A valid plan's limits that would not do what a clinician
    means (a percentage that rounds to no rep, max_reps below a goal, a rest that cannot
    happen) are FILE:LINE:COL: warning: LOC: MESSAGE lines; --strict makes them problems.
    """
    from . import validate as impl

    impl.validate(paths, json_out, strict)


@app.command()
def show(
    plan: Path = plan_argument("Plan to preview."),
    json_out: bool = json_option("the view"),
    markdown: bool = typer.Option(False, "--markdown", help="Print the view as Markdown."),
) -> None:
    """Show a plan's session as a clinician reads it: every set, limits, cohort, policies."""
    from . import show as impl

    impl.show(plan, json_out, markdown)


@app.command()
def init(
    folder: Path = typer.Argument(
        ..., help="Folder to create the plan repository in.", metavar="DIR"
    ),
    hook_repo: str | None = typer.Option(
        None,
        "--hook-repo",
        help="Where pre-commit and CI get physio (default: this install's source).",
    ),
    hook_rev: str | None = typer.Option(
        None, "--hook-rev", help="The revision of --hook-repo to use (default: its current commit)."
    ),
) -> None:
    """Start a plan repository: a starter plan, patients, patterns, schemas, pre-commit and CI."""
    from . import init_cmd as impl

    impl.init(folder, hook_repo, hook_rev)


@app.command()
def schema(
    out: Path = typer.Option(Path("schemas"), "--out", help="Folder to write the schemas to."),
    check: bool = typer.Option(
        False, "--check", help="Write nothing; exit 1 if the files differ from the models."
    ),
) -> None:
    """Write plan, patient, pattern, reward and policy JSON Schemas (for editors and CI)."""
    from . import schema_cmd as impl

    impl.schema(out, check)


@app.command()
def sim(
    plan: Path = plan_argument(),
    patient: str | None = cohort_option("patient", "all"),
    pattern: str | None = cohort_option("pattern", "all"),
    policy: str = typer.Option("heuristic", "--policy", help=POLICY_HELP),
    episodes: int = episodes_option(),
    seed: int | None = seed_option("Run seed"),
    noise_sd: float | None = noise_sd_option(),
    reward: Path | None = typer.Option(None, "--reward", help="Reward file (default: Eq. 2)."),
    out: Path | None = typer.Option(None, "--out", help="JSONL file to write (default: stdout)."),
    explore: float | None = _explore_option(),
) -> None:
    """Simulate sessions and write JSONL: one object per set (Eq. 1, PE, Eq. 2 per record)."""
    from . import sim as impl

    impl.sim(plan, patient, pattern, policy, episodes, seed, noise_sd, reward, out, explore)


@app.command()
def train(
    config: Path = typer.Argument(..., help="Policy config YAML (kind: policy).", metavar="CONFIG"),
    plan: Path | None = typer.Argument(
        None,
        help="Plan to train on (default: the config's train.plan).",
        metavar="PLAN",
        show_default=False,
    ),
    steps: int | None = typer.Option(
        None, "--steps", min=1, help="Training steps (default: the config's)."
    ),
    seed: int | None = seed_option("Training seed", "the config's train.seed"),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="Policy folder to write (default: the policy store's <name>-<config hash>, "
        "in $PHYSIO_POLICY_DIR or policies/trained).",
    ),
    eval_freq: int | None = typer.Option(
        None, "--eval-freq", min=1, help="PPO only: evaluate every N timesteps while training."
    ),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="PPO progress bar."),
    json_out: bool = typer.Option(
        False, "--json", help="Print the artifact's meta.json on stdout."
    ),
    from_logs: list[Path] = typer.Option(
        [],
        "--from-logs",
        help="Learn from these logged sessions instead of the simulator (physio sim JSONL): "
        "a table of the config's state, pessimistic where data is thin, saved only if ope "
        "finds its lower bound at least the logged policy's (docs/ope.md).",
        metavar="LOGS",
    ),
    penalty: float = typer.Option(
        1.0,
        "--penalty",
        min=0.0,
        max=100.0,
        help="With --from-logs: the value taken off a (state, action) seen n times, over sqrt(n).",
    ),
    force: bool = typer.Option(
        False, "--force", help="With --from-logs: save the table even if the ope gate fails."
    ),
) -> None:
    """Train tabular Q-learning or PPO (or let `auto` choose) and save the policy.

    The folder holds the policy (q_table.npz or ppo_model.zip), config.resolved.yaml and
    meta.json (config hash, command, versions, seed, time, learner and why, final reward).
    With --from-logs, a table learned from logged sessions (no simulator), gated by ope.
    """
    from . import train as impl

    if from_logs:
        impl.train_offline(config, plan, list(from_logs), out, penalty, force, seed, json_out)
        return
    impl.train(config, plan, steps, seed, out, eval_freq, progress, json_out)


@app.command("eval")
def eval_cmd(
    plan: Path = plan_argument("Plan whose cohort is evaluated."),
    policy: str = typer.Option(..., "--policy", help=POLICY_HELP),
    episodes: int | None = episodes_option("the plan's evaluate.episodes, 500"),
    seed: int | None = seed_option("Evaluation seed"),
    noise_sd: float | None = noise_sd_option(),
    perception_off: bool = typer.Option(
        False,
        "--perception-off",
        help="Perfect perception, ignoring the plan's evaluate.perception (to compare).",
    ),
    json_out: bool = json_option("the evaluation"),
    backend: str = _backend_option(),
    address: str | None = _address_option(),
    sessions: int | None = sessions_option(
        "A cohort of N sessions in all (spread evenly over the cells), simulated in "
        "chunks with bounded memory; keeps the summary only unless --logs is given."
    ),
    logs: Path | None = typer.Option(
        None, "--logs", help="With --sessions: stream every set's record to this Parquet file."
    ),
) -> None:
    """Evaluate a policy: reward, instructed − baseline reps, PE per patient and daily pattern."""
    from . import eval_cmd as impl

    request = impl.EvalRequest(plan, policy, episodes, seed, noise_sd, perception_off, json_out)
    if sessions is not None or logs is not None or backend != "local":
        from . import eval_chunks

        eval_chunks.evaluate(request, backend, address, sessions, logs)
        return
    impl.evaluate(request)


@app.command()
def run(
    plans: list[Path] = typer.Argument(
        ..., help="Exercise plan files (e.g. plans/*.yaml).", metavar="PLAN"
    ),
    out: Path = typer.Option(Path("reports"), "--out", help="Folder for the report folders."),
    jobs: int = typer.Option(
        0, "--jobs", min=0, max=64, help="Plans evaluated in parallel (0: one per core)."
    ),
    seed: int | None = seed_option("Seed of every plan", "each plan's evaluate.seed"),
    episodes: int | None = episodes_option("each plan's evaluate.episodes"),
    force: bool = typer.Option(False, "--force", help="Retrain learned policies even if cached."),
    policies: Path | None = typer.Option(
        None,
        "--policies",
        help="Policy store to reuse and train learned policies in "
        "(default: $PHYSIO_POLICY_DIR, else policies/trained).",
    ),
    backend: str = _backend_option(),
    address: str | None = _address_option(),
    logs: str | None = typer.Option(
        None,
        "--logs",
        help="Per-set log formats to write, comma-separated: parquet, csv, jsonl (default: "
        "parquet; with --sessions none unless --logs parquet: one streamed file per policy).",
        show_default=False,
    ),
    check: bool = typer.Option(
        False,
        "--check",
        help="Only validate and compile every plan and its policies (no simulation; for CI).",
    ),
    sessions: int | None = sessions_option(
        "Each policy on a cohort of N sessions in all, streamed in chunks with bounded "
        "memory (as physio eval --sessions): a summary per plan, no per-set figures."
    ),
) -> None:
    """Evaluate every plan's policies over its cohort and write DIR/<plan>/ reports.

    Learned policies are trained once and kept in the policy store as <name>-<config hash>
    (policies/trained/ unless --policies or $PHYSIO_POLICY_DIR say otherwise); a stored
    policy whose config hash matches is reused.
    A broken plan is reported (file, line, message) and the others still complete;
    the exit code is 1 when any plan failed. With --sessions N each policy is evaluated
    on N sessions in all, in chunks, and DIR/<plan>/ gets summary.json and summary.md.
    """
    from . import run as impl

    if check:
        impl.check_plans(plans)
        return
    from ..report.exports import DEFAULT_LOGS, log_formats

    formats = None if logs is None else log_formats(logs)
    if sessions is not None:
        keep = impl.check_sessions(sessions, episodes, jobs, formats)
        impl.run_sessions(plans, out, sessions, seed, force, policies, backend, address, keep)
        return
    if backend != "local":
        from .eval_chunks import check_backend

        check_backend(backend)
    options = impl.RunOptions(seed=seed, episodes=episodes, logs=formats or DEFAULT_LOGS)
    impl.run(plans, out, options, jobs, force, policies, backend, address)


@app.command()
def sweep(
    file: Path = typer.Argument(..., help="Sweep YAML (kind: sweep).", metavar="SWEEP"),
    out: Path | None = typer.Option(
        None, "--out", help="Output folder (default: sweeps/<name>); an existing one resumes."
    ),
    backend: str = _backend_option(),
    address: str | None = _address_option(),
    trials: int | None = typer.Option(
        None, "--trials", min=1, max=100_000, help="Number of trials (default: the sweep's)."
    ),
    storage: str | None = typer.Option(
        None,
        "--storage",
        help="Database URL of the Optuna study (default: sqlite:///DIR/sweep.db).",
        show_default=False,
    ),
) -> None:
    """Search a policy config's declared fields with Optuna; resumable, reproducible.

    Writes DIR/sweep.db (the Optuna study, SQLite), trials.csv and trials.parquet,
    optimisation_history.png, param_importances.png and best_policy.yaml (a policy config
    for physio train, its score and seeds in the header). Killed and run again on the
    same DIR, it resumes: finished trials are kept, interrupted ones run again.
    """
    from . import sweep as impl

    impl.sweep(file, out, backend, address, trials, storage)


@app.command()
def bench(
    plan: Path | None = typer.Argument(
        None, help="Plan to simulate (default: paper_uniform_10).", metavar="PLAN"
    ),
    seconds: float = typer.Option(
        1.5, "--seconds", min=0.1, max=60.0, help="Time per measurement."
    ),
    json_out: bool = json_option("the figures"),
    train: bool = typer.Option(
        True, "--train/--no-train", help="Also time Q-learning against PPO (needs torch)."
    ),
) -> None:
    """Simulator speed against a plain Python env and a plain numba kernel, JIT times, learners."""
    from . import bench as impl

    impl.bench(plan, seconds, json_out, train)


@app.command()
def tui(
    plan: Path = plan_argument(),
    patient: str | None = cohort_option("patient"),
    pattern: str | None = cohort_option("pattern"),
    policy: str | None = typer.Option(None, "--policy", help=POLICY_HELP),
    seed: int | None = seed_option("Seed of the session (r in the app moves to the next)"),
    last_pe: float | None = _last_pe_option(),
    after: Path | None = _after_option(),
) -> None:
    """Open the session walkthrough: what the robot says, shows and demonstrates each set.

    Without --patient, --pattern and --policy it asks for them first. Press ? in the app for
    the keys.
    """
    from . import tui as impl

    impl.tui(plan, patient, pattern, policy, seed, last_pe, after)


@app.command()
def reps(
    path: Path = typer.Argument(
        ..., help="An x-IMU3 Inertial.csv, or a logged-data folder (a folder per device)."
    ),
    exercise: str = typer.Option(..., "--exercise", "-e", help="Exercise id, e.g. abduction."),
    catalogue: Path | None = _catalogue_option(),
    json_out: bool = json_option("the count"),
) -> None:
    """Count the repetitions of one exercise set from its IMU recording."""
    from . import perception as impl

    impl.reps(path, exercise, catalogue, json_out)


@app.command("reps-eval")
def reps_eval(
    folder: Path | None = typer.Argument(
        None,
        help="A folder with labels.csv (file, exercise, true_reps) and the recordings it "
        "names; without it, synthetic sets are generated.",
        metavar="[DIR]",
    ),
    count: int = typer.Option(
        200, "--count", "-n", min=1, max=100_000, help="Number of synthetic sets."
    ),
    seed: int = seed_option("Seed of the synthetic sets", default=None),
    catalogue: Path | None = _catalogue_option(),
    min_accuracy: float | None = typer.Option(
        None, "--min-accuracy", min=0.0, max=1.0, help="Exit 1 below this exact-count accuracy."
    ),
    json_out: bool = json_option("the results"),
) -> None:
    """Measure the repetition counter: on a labelled folder (exact, within 1, mean |error| per
    exercise), or on synthetic x-IMU3 recordings with known counts."""
    from . import perception as impl

    impl.reps_eval(folder, count, seed, catalogue, min_accuracy, json_out)


@app.command()
def pe(
    texts: list[str] = typer.Argument(..., help="Patient answers, one argument each."),
    interpreter: str = _interpreter_option(),
    json_out: bool = typer.Option(False, "--json", help="Print a JSON list on stdout."),
) -> None:
    """Read Borg CR10 perceived exertion (0-10) from patient answers; null when off-topic."""
    from . import perception as impl

    impl.pe(texts, interpreter, json_out)


@app.command("pe-eval")
def pe_eval(
    answers: Path | None = typer.Option(
        None, "--answers", help="Labelled answers CSV (default: perception/pe_answers.csv)."
    ),
    interpreter: str = _interpreter_option(),
    json_out: bool = json_option("the results"),
) -> None:
    """Measure exertion agreement with the labels: exact, within 1, off-topic recall."""
    from . import perception as impl

    impl.pe_eval(answers, interpreter, json_out)


@app.command()
def serve(
    plan: Path = plan_argument(),
    patient_id: str | None = typer.Option(
        None,
        "--patient-id",
        help="The patient's pseudonymous id (e.g. P017; never a name). Needed unless --simulate.",
    ),
    profile: str | None = typer.Option(
        None,
        "--profile",
        help="The tolerance profile the policy assumes: a patient id of the plan's cohort "
        "(low_performer) or a profile file (one physio fit wrote). Default: the plan's first.",
    ),
    patient: str | None = typer.Option(None, "--patient", hidden=True),
    pattern: str | None = typer.Option(
        None,
        "--pattern",
        help="With --simulate: the simulated patient's daily pattern (a cohort id or a file).",
    ),
    policy: str = typer.Option("heuristic", "--policy", help=POLICY_HELP),
    log: Path = typer.Option(
        ..., "--log", help="Session log folder (created; an existing one is resumed)."
    ),
    stdio: bool = typer.Option(False, "--stdio", help="Messages on stdin/stdout (the default)."),
    port: int | None = typer.Option(
        None,
        "--port",
        min=0,
        max=65535,
        help="Serve the WebSocket and the operator page on --host:N (0: any free port).",
    ),
    host: str = typer.Option(
        DEFAULT_HOST,
        "--host",
        help="The address to listen on with --port; a non-loopback one needs TLS "
        "(--certfile/--keyfile) or --insecure-lan.",
    ),
    certfile: Path | None = typer.Option(None, "--certfile", help="TLS certificate (PEM)."),
    keyfile: Path | None = typer.Option(None, "--keyfile", help="TLS private key (PEM)."),
    insecure_lan: bool = typer.Option(
        False, "--insecure-lan", help="Serve a non-loopback host without TLS (a trusted network)."
    ),
    heartbeat: float = typer.Option(
        DEFAULT_HEARTBEAT,
        "--heartbeat",
        min=0.0,
        help="Seconds between heartbeats to WebSocket clients (0: none).",
    ),
    ros: bool = typer.Option(
        False,
        "--ros",
        help="Bridge the session to ROS 1 topics (/physio/...; rospy from Debian's "
        "python3-rospy, see docs/runtime.md).",
    ),
    seed: int | None = seed_option("Seed of the session"),
    simulate: bool = typer.Option(
        False, "--simulate", help="Play the patient from the profile and pattern (no robot)."
    ),
    last_pe: float | None = _last_pe_option(),
    after: Path | None = _after_option(),
    interpreter: str = _interpreter_option(),
    remind_after: float | None = typer.Option(
        None,
        "--remind-after",
        min=1.0,
        help="Seconds without an observation or answer before a reminder (then an operator "
        "prompt). Default: three times the set's expected length, at least 60.",
    ),
    min_confidence: float = typer.Option(
        0.5,
        "--min-confidence",
        min=0.0,
        max=1.0,
        help="A recognised answer below this confidence is asked again (then the 0-10 scale).",
    ),
    robot: Path | None = typer.Option(
        None, "--robot", help="The robot's motion table (kind: robot): its motion per animation."
    ),
    say_with: str | None = typer.Option(
        None,
        "--say",
        help="Speak what the robot says: 'espeak' (espeak-ng, a WAV per utterance in the log "
        "folder) or a command that reads the text on stdin.",
    ),
    explore: float | None = _explore_option(),
) -> None:
    """Run one live session driven by JSON-Lines messages (see docs/runtime.md).

    Over stdio, or with --port a WebSocket at ws://HOST:N/ws (wss:// with TLS) and the
    operator page at http://HOST:N/ (the first stdout line says where, with a token per
    role). Each finished set is appended to DIR/session.jsonl, each message received to
    DIR/events.jsonl; started again on the same --log, the session resumes at the next set.
    """
    from . import serve as impl

    impl.serve(
        impl.ServeOptions(
            plan=plan,
            patient_id=patient_id,
            profile=profile,
            patient=patient,
            pattern=pattern,
            policy=policy,
            log=log,
            stdio=stdio,
            port=port,
            host=host,
            certfile=certfile,
            keyfile=keyfile,
            insecure_lan=insecure_lan,
            heartbeat=heartbeat,
            ros=ros,
            seed=seed,
            simulate=simulate,
            last_pe=last_pe,
            after=after,
            interpreter=interpreter,
            remind_after=remind_after,
            min_confidence=min_confidence,
            robot=robot,
            say_with=say_with,
            explore=explore,
        )
    )


from . import fit as _fit  # noqa: E402, F401  (physio fit declares itself in cli/fit.py)
from . import ope as _ope  # noqa: E402, F401  (physio ope declares itself in cli/ope.py)
from . import progress as _progress  # noqa: E402, F401  (declared in cli/progress.py)


@app.command()
def course(
    path: Path = typer.Argument(..., help="Course YAML file (kind: course).", metavar="COURSE"),
    out: Path = typer.Option(Path("reports"), "--out", help="Folder for the course report."),
    courses: int | None = typer.Option(
        None, "--courses", min=1, max=100_000, help="Simulated patients (default: the file's)."
    ),
    seed: int | None = seed_option("Seed of the course", "the course's evaluate.seed"),
    policy: str | None = typer.Option(
        None, "--policy", help="Policy for every session (default: the file's)."
    ),
    sets: bool = typer.Option(
        False,
        "--sets",
        help="Also write sets.jsonl: every attended session's per-set records (what physio "
        "progress reads).",
    ),
) -> None:
    """Simulate a rehabilitation course (sessions over weeks) and write its report."""
    from . import course as impl

    impl.course(path, out, courses, seed, policy, sets)
