"""``physio sweep``: an Optuna study over a policy config's declared fields.

The study lives in an SQLite file in the output folder (``sweep.db``): a sweep killed at
any point and run again resumes. Every trial has a *slot* (0 .. trials-1, kept as a user
attribute); a slot whose trial finished (complete, pruned, or failed on its own config) is
never run again, and a trial that was running when the sweep died is marked failed
(``interrupted``) and its values queued again for its slot.

Reproducible: the sampler is reseeded from (sampler seed, slot) before each proposal, so
the proposals depend only on the sweep file and the finished trials, not on how often
the sweep was interrupted. Trials are proposed ``parallel`` at a time; each trial is then
run stage by stage (an optional short first training, then one stage per seed), every
stage of the batch together (on Ray, in parallel), and pruning is decided after each stage
in slot order against finished trials only. So the local and the Ray backend, and an
interrupted and an uninterrupted run, give the same trials and numbers.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import PhysioError
from ..loader.sweep import SweepBundle, apply_overrides
from ..schema.sweep import CategoricalParam, FloatParam, SweepSpec, decode_params
from .backend import Backend
from .outputs import write_outputs
from .trial import StageTask, run_stage

__all__ = ["SweepResult", "run_sweep", "DB_FILE", "sweep_fingerprint"]

DB_FILE = "sweep.db"
_SLOT = "slot"


@dataclass(frozen=True)
class SweepResult:
    """What a sweep produced."""

    out: Path
    rows: list[dict[str, Any]]
    best: dict[str, Any] | None
    files: list[Path]
    ran: int
    resumed: int


def _optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise PhysioError("physio sweep needs Optuna: pip install 'physio-dsl[research]'") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _distributions(spec: SweepSpec) -> dict[str, Any]:
    from optuna.distributions import (
        CategoricalDistribution,
        FloatDistribution,
        IntDistribution,
    )

    out: dict[str, Any] = {}
    for p in spec.space:
        if isinstance(p, CategoricalParam):
            out[p.path] = CategoricalDistribution(p.encoded())
        elif isinstance(p, FloatParam):
            out[p.path] = FloatDistribution(p.low, p.high, log=p.log, step=p.step)
        else:
            out[p.path] = IntDistribution(p.low, p.high, log=p.log, step=p.step)
    return out


def _sampler(spec: SweepSpec, slot: int) -> Any:
    optuna = _optuna()
    digest = hashlib.blake2b(f"{spec.sampler.seed}:{slot}".encode(), digest_size=4).digest()
    seed = int.from_bytes(digest, "little") & 0x7FFFFFFF
    if spec.sampler.kind == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    return optuna.samplers.TPESampler(seed=seed, n_startup_trials=spec.sampler.startup_trials)


def _pruner(spec: SweepSpec) -> Any:
    optuna = _optuna()
    if spec.pruning.kind == "none":
        return optuna.pruners.NopPruner()
    return optuna.pruners.MedianPruner(
        n_startup_trials=spec.pruning.startup_trials, n_warmup_steps=spec.pruning.warmup_steps
    )


def sweep_fingerprint(bundle: SweepBundle) -> str:
    """Hash of what decides the trials: the sweep spec and the base config's data."""
    data = {
        "spec": bundle.spec.model_dump(mode="json", exclude={"trials", "description"}),
        "base": bundle.base_data,
        "plan": str(bundle.plan_path.resolve()),
    }
    text = json.dumps(data, sort_keys=True)
    return hashlib.blake2b(text.encode(), digest_size=12).hexdigest()


@contextmanager
def _locked(out: Path) -> Iterator[None]:
    out.mkdir(parents=True, exist_ok=True)
    with (out / ".sweep.lock").open("w") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise PhysioError(
                f"another physio sweep is running on {out} (one sweep per output folder)"
            ) from None
        yield


def _stages(spec: SweepSpec) -> list[tuple[int, float]]:
    """(seed, fraction of steps) of each stage of a trial."""
    return [(spec.seeds[0], f) for f in spec.pruning.fractions] + [(s, 1.0) for s in spec.seeds]


def _slot(trial: Any) -> int | None:
    value = trial.user_attrs.get(_SLOT)
    return int(value) if value is not None else None


def run_sweep(
    bundle: SweepBundle,
    out: Path,
    backend: Backend,
    trials: int | None = None,
    log: Callable[[str], None] = print,
    storage: str | None = None,
) -> SweepResult:
    """Run (or resume) the sweep into ``out`` and write its results.

    ``storage`` is an SQLAlchemy database URL for the Optuna study (default: the SQLite
    file ``out/sweep.db``)."""
    optuna = _optuna()
    from optuna.trial import TrialState

    spec = bundle.spec
    n_trials = spec.trials if trials is None else trials
    with _locked(out):
        url = storage or f"sqlite:///{(out / DB_FILE).resolve()}"
        try:
            rdb = optuna.storages.RDBStorage(url)
        except Exception as exc:  # a bad URL, a missing driver, an unreachable server
            raise PhysioError(f"cannot open the study storage {url}: {exc}") from None
        study = optuna.create_study(
            study_name=spec.name,
            storage=rdb,
            load_if_exists=True,
            direction=spec.objective.direction,
            pruner=_pruner(spec),
        )
        fingerprint = sweep_fingerprint(bundle)
        known = study.user_attrs.get("fingerprint")
        if known is None:
            study.set_user_attr("fingerprint", fingerprint)
        elif known != fingerprint:
            raise PhysioError(
                f"{out} holds another sweep (or this sweep file, its base config or plan "
                "changed since); use another --out folder"
            )
        distributions = _distributions(spec)
        resumed = _recover(study, TrialState, len(distributions))
        if resumed:
            log(f"resuming: {resumed} interrupted trial(s) queued again")
        done = _done_slots(study, TrialState)
        if done:
            where = storage or out / DB_FILE
            log(f"{len(done)} of {n_trials} trial(s) already finished in {where}")
        ran = 0
        for start in range(0, n_trials, spec.parallel):
            batch = [s for s in range(start, min(n_trials, start + spec.parallel)) if s not in done]
            if batch:
                ran += _run_batch(study, bundle, batch, distributions, backend, log, TrialState)
        rows = result_rows(study, spec, n_trials)
    best, files = write_outputs(study, bundle, out, rows, log)
    return SweepResult(out, rows, best, files, ran, resumed)


def _recover(study: Any, states: Any, n_params: int) -> int:
    """Mark trials left running by a killed sweep as failed; queue their values again.

    A trial killed while its values were being drawn is not queued: its slot is proposed
    afresh, from the same reseeded sampler, which draws the same values."""
    trials = study.get_trials(deepcopy=False)
    waiting = {_slot(t) for t in trials if t.state == states.WAITING}
    count = 0
    for t in sorted(trials, key=lambda t: t.number):
        if t.state != states.RUNNING:
            continue
        slot = _slot(t)
        # Queue first, then mark: killed in between, the next run only marks (the slot
        # already has its queued trial).
        if slot is not None and slot not in waiting and len(t.params) == n_params:
            study.enqueue_trial(dict(t.params), user_attrs={_SLOT: slot}, skip_if_exists=False)
            waiting.add(slot)
            count += 1
        study._storage.set_trial_user_attr(t._trial_id, "interrupted", True)
        study.tell(t.number, state=states.FAIL)
    return count


def _done_slots(study: Any, states: Any) -> set[int]:
    done = set()
    for t in study.get_trials(deepcopy=False):
        slot = _slot(t)
        if slot is None:
            continue
        if t.state in (states.COMPLETE, states.PRUNED) or (
            t.state == states.FAIL and not t.user_attrs.get("interrupted")
        ):
            done.add(slot)
    return done


def _ask(study: Any, spec: SweepSpec, slot: int, distributions: dict[str, Any], states: Any) -> Any:
    waiting = [
        t for t in study.get_trials(deepcopy=False, states=(states.WAITING,)) if _slot(t) == slot
    ]
    study.sampler = _sampler(spec, slot)
    if waiting:
        # ask() takes the oldest waiting trial; queued trials are this batch's, in slot order.
        trial = study.ask(distributions)
        if _slot(trial) != slot:
            raise PhysioError(f"the study in the sweep database is inconsistent (slot {slot})")
        return trial
    trial = study.ask(distributions)
    trial.set_user_attr(_SLOT, slot)
    return trial


def _run_batch(
    study: Any,
    bundle: SweepBundle,
    slots: list[int],
    distributions: dict[str, Any],
    backend: Backend,
    log: Callable[[str], None],
    states: Any,
) -> int:
    spec = bundle.spec
    alive: dict[int, tuple[Any, dict[str, Any]]] = {}
    for slot in slots:
        trial = _ask(study, spec, slot, distributions, states)
        params = dict(trial.params)
        trial.set_user_attr("seeds", list(spec.seeds))
        try:
            config = apply_overrides(bundle.base_data, decode_params(spec.space, params))
            from ..schema import PolicyConfig

            PolicyConfig.model_validate(config)
        except Exception as exc:  # an invalid combination of values: the trial fails
            message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            _fail(study, trial, f"invalid config: {message}", states, log, slot)
            continue
        alive[slot] = (trial, config)
    stages = _stages(spec)
    values: dict[int, list[float]] = {slot: [] for slot in alive}
    measures: dict[int, list[dict[str, Any]]] = {slot: [] for slot in alive}
    for j, (seed, fraction) in enumerate(stages):
        if not alive:
            break
        order = sorted(alive)
        tasks = [
            StageTask(
                config=alive[slot][1],
                base_dir=str(bundle.base_dir),
                plan=str(bundle.plan_path.resolve()),
                seed=seed,
                steps=spec.steps,
                fraction=fraction,
                episodes=spec.objective.episodes,
                eval_seed=spec.objective.seed,
            )
            for slot in order
        ]
        results = backend.map(run_stage, tasks)
        for slot, result in zip(order, results, strict=True):
            trial = alive[slot][0]
            if "error" in result:
                _fail(study, trial, str(result["error"]), states, log, slot)
                del alive[slot]
                continue
            kept = {k: v for k, v in result.items() if k != "seconds"}
            trial.set_user_attr(f"stage_{j}", {"seed": seed, "fraction": fraction, **kept})
            value = float(result[spec.objective.measure])
            if fraction == 1.0:
                measures[slot].append(result)
                values[slot].append(value)
                reported = sum(values[slot]) / len(values[slot])
            else:
                reported = value
            trial.report(reported, j)
            if trial.should_prune():
                _summarise(trial, spec, measures[slot])
                study.tell(trial, state=states.PRUNED)
                log(f"trial {slot}: pruned after stage {j + 1} of {len(stages)} ({reported:.3f})")
                del alive[slot]
    for slot in sorted(alive):
        trial = alive[slot][0]
        mean = _summarise(trial, spec, measures[slot])
        study.tell(trial, mean)
        seconds = sum(m.get("seconds", 0.0) for m in measures[slot])
        log(
            f"trial {slot}: {spec.objective.measure} {mean:.3f} "
            f"(Eq. 2 {trial.user_attrs['eq2_mean']:.3f}) {_params_text(trial.params)} "
            f"[{seconds:.1f} s]"
        )
    return len(slots)


def _params_text(params: dict[str, Any]) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in params.items())


def _fmt(value: Any) -> str:
    text = f"{value:.4g}" if isinstance(value, float) else str(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _mean_sd(xs: list[float]) -> tuple[float, float]:
    if not xs:
        return float("nan"), float("nan")
    mean = math.fsum(xs) / len(xs)
    if len(xs) < 2:
        return mean, 0.0
    var = math.fsum((x - mean) ** 2 for x in xs) / (len(xs) - 1)
    return mean, math.sqrt(var)


def _summarise(trial: Any, spec: SweepSpec, measures: list[dict[str, Any]]) -> float:
    obj = [float(m[spec.objective.measure]) for m in measures]
    eq2 = [float(m["eq2_reward"]) for m in measures]
    mean, sd = _mean_sd(obj)
    eq2_mean, eq2_sd = _mean_sd(eq2)
    trial.set_user_attr("objective_mean", mean)
    trial.set_user_attr("objective_sd", sd)
    trial.set_user_attr("eq2_mean", eq2_mean)
    trial.set_user_attr("eq2_sd", eq2_sd)
    trial.set_user_attr("seeds_done", len(measures))
    return mean


def _fail(
    study: Any, trial: Any, message: str, states: Any, log: Callable[[str], None], slot: int
) -> None:
    trial.set_user_attr("error", message)
    study.tell(trial, state=states.FAIL)
    log(f"trial {slot}: failed: {message}")


def result_rows(study: Any, spec: SweepSpec, n_trials: int) -> list[dict[str, Any]]:
    """One row per slot: its last finished trial (an interrupted attempt is not a row)."""
    from optuna.trial import TrialState

    by_slot: dict[int, Any] = {}
    for t in sorted(study.get_trials(deepcopy=False), key=lambda t: t.number):
        slot = _slot(t)
        if slot is None or slot >= n_trials or t.user_attrs.get("interrupted"):
            continue
        if t.state in (TrialState.RUNNING, TrialState.WAITING):
            continue
        by_slot[slot] = t
    rows = []
    for slot in sorted(by_slot):
        t = by_slot[slot]
        row: dict[str, Any] = {"trial": slot, "state": t.state.name.lower()}
        for p in spec.space:
            row[p.path] = t.params.get(p.path)
        row["seeds"] = " ".join(str(s) for s in spec.seeds)
        row["seeds_done"] = int(t.user_attrs.get("seeds_done", 0))
        row["objective"] = spec.objective.measure
        row["objective_mean"] = t.user_attrs.get("objective_mean", float("nan"))
        row["objective_sd"] = t.user_attrs.get("objective_sd", float("nan"))
        row["eq2_reward_mean"] = t.user_attrs.get("eq2_mean", float("nan"))
        row["eq2_reward_sd"] = t.user_attrs.get("eq2_sd", float("nan"))
        by_seed = {
            int(v["seed"]): v.get(spec.objective.measure)
            for k, v in sorted(t.user_attrs.items())
            if k.startswith("stage_") and v.get("fraction") == 1.0
        }
        for s in spec.seeds:
            row[f"objective_seed_{s}"] = by_seed.get(s, float("nan"))
        row["error"] = t.user_attrs.get("error", "")
        rows.append(row)
    return rows
