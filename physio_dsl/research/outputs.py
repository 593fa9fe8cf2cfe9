"""A sweep's outputs: the results table (CSV, Parquet), two figures, the best config YAML."""

from __future__ import annotations

import copy
import csv
import io
import json
import math
import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from ..atomic import write_file_atomic, write_text_atomic
from ..loader.shipped import content_root
from ..loader.sweep import SweepBundle, apply_overrides
from ..schema import PolicyConfig
from ..schema.sweep import decode_params

__all__ = ["write_outputs", "table_csv", "best_row", "BEST_FILE", "TABLE_STEM"]

BEST_FILE = "best_policy.yaml"
TABLE_STEM = "trials"
HISTORY_PNG = "optimisation_history.png"
IMPORTANCE_PNG = "param_importances.png"


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)


def table_csv(rows: list[dict[str, Any]]) -> str:
    """The results as CSV text (floats written exactly)."""
    if not rows:
        return ""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(list(rows[0]))
    for row in rows:
        writer.writerow([_cell(v) for v in row.values()])
    return buf.getvalue()


def _is_better(a: float, b: float, direction: str) -> bool:
    return a > b if direction == "maximize" else a < b


def best_row(rows: list[dict[str, Any]], direction: str) -> dict[str, Any] | None:
    """The best complete trial (the lowest slot on ties)."""
    best = None
    for row in rows:
        if row["state"] != "complete" or row["objective_mean"] != row["objective_mean"]:
            continue
        if best is None or _is_better(row["objective_mean"], best["objective_mean"], direction):
            best = row
    return best


def _write_parquet(path: Path, rows: list[dict[str, Any]]) -> bool:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    if not rows:
        return False
    columns: dict[str, list[Any]] = {k: [] for k in rows[0]}
    for row in rows:
        for k in columns:
            columns[k].append(row.get(k))
    arrays = {}
    for k, vals in columns.items():
        kinds = {type(v) for v in vals if v is not None}
        if len(kinds) > 1:  # a categorical mixing numbers and text: keep it as text
            vals = [None if v is None else str(v) for v in vals]
        arrays[k] = pa.array(vals)
    write_file_atomic(path, lambda tmp: pq.write_table(pa.table(arrays), tmp))
    return True


def _rel(path: Path, start: Path) -> str:
    return Path(os.path.relpath(path.resolve(), start.resolve())).as_posix()


def best_config(bundle: SweepBundle, params: dict[str, Any], out: Path) -> dict[str, Any]:
    """The base config with ``params`` applied, paths relative to ``out``, the seed and
    steps as swept: a valid policy config for ``physio train``."""
    spec = bundle.spec
    data = copy.deepcopy(apply_overrides(bundle.base_data, params))  # edited below
    base_name = data["name"]
    data["name"] = f"{spec.name}_best"[:64]
    data["description"] = (
        f"Best trial of sweep '{spec.name}' over '{base_name}': {data['description']}"
    )[:4000]
    train = data["train"]
    base = bundle.base_dir
    if train.get("plan"):
        train["plan"] = _rel(base / train["plan"], out)
    train["patients"] = [_rel(base / p, out) for p in train.get("patients", [])]
    train["patterns"] = [_rel(base / p, out) for p in train.get("patterns", [])]
    train["seed"] = spec.seeds[0]
    if spec.steps is not None:
        algorithm = data["algorithm"]
        if algorithm["kind"] == "auto":
            algorithm["q_learning"]["steps"] = spec.steps
            algorithm["ppo"]["steps"] = spec.steps
        else:
            algorithm["steps"] = spec.steps
    data = _tidy(data)  # None is every field's default: leave it out
    PolicyConfig.model_validate(data)
    return data


def _tidy(node: Any) -> Any:
    """Mappings without None values and with ``kind`` first, recursively."""
    if isinstance(node, dict):
        items = [(k, _tidy(v)) for k, v in node.items() if v is not None]
        items.sort(key=lambda kv: kv[0] != "kind")
        return dict(items)
    if isinstance(node, list):
        return [_tidy(v) for v in node]
    return node


def _best_yaml(bundle: SweepBundle, best: dict[str, Any], out: Path, params: dict[str, Any]) -> str:
    spec = bundle.spec
    data = best_config(bundle, params, out)
    schema = _rel(content_root() / "schemas" / "policy.schema.json", out)
    measure = spec.objective.measure
    ev_plan = _rel(bundle.plan_path, out)
    episodes = spec.objective.episodes or "the plan's evaluate.episodes"
    seed = spec.objective.seed if spec.objective.seed is not None else "the plan's"
    mean, sd = best["objective_mean"], best["objective_sd"]
    seeds = ", ".join(str(s) for s in spec.seeds)
    lines = [
        f"# yaml-language-server: $schema={schema}",
        "#",
        f"# Best trial ({best['trial']}) of sweep '{spec.name}' ({bundle.source.display}),",
        f"# written by physio sweep. Measured on {ev_plan}, {episodes} sessions per cell,",
        f"# evaluation seed {seed}:",
        f"#   {measure}: {mean:.4f} +- {sd:.4f} (sd over the training seeds)",
        f"#   paper Eq. 2 reward: {best['eq2_reward_mean']:.4f} +- {best['eq2_reward_sd']:.4f}",
        f"#   training seeds: {seeds} (train.seed below is the first)",
        "# Searched values:",
        *[f"#   {k}: {json.dumps(v)}" for k, v in params.items()],
        "# Reproduce: physio train THIS_FILE, then physio eval PLAN --policy <the folder>.",
    ]
    body = yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=96)
    return "\n".join(lines) + "\n" + body


def _history_figure(
    path: Path, rows: list[dict[str, Any]], title: str, measure: str, direction: str
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    colors = {"complete": "tab:blue", "pruned": "tab:orange", "fail": "tab:red"}
    best_x: list[int] = []
    best_y: list[float] = []
    best: float | None = None
    for row in rows:
        y = row["objective_mean"]
        if y is None or y != y:
            continue
        ax.scatter([row["trial"]], [y], color=colors.get(row["state"], "grey"), s=18)
        if row["state"] == "complete":
            if best is None or (y > best if direction == "maximize" else y < best):
                best = float(y)
            best_x.append(row["trial"])
            best_y.append(best)
    if best_x:
        ax.step(best_x, best_y, where="post", color="black", lw=1.2, label="best so far")
    for state, color in colors.items():
        ax.scatter([], [], color=color, s=18, label=state)
    ax.set_xlabel("trial")
    ax.set_ylabel(f"{measure} (mean over seeds)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    write_file_atomic(path, lambda tmp: fig.savefig(tmp, format="png"))
    plt.close(fig)


def _importance_figure(path: Path, study: Any, title: str) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import optuna
    from optuna.importance import PedAnovaImportanceEvaluator

    fig, ax = plt.subplots(figsize=(7, 3.5), dpi=110)
    note = ""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "too few trials": the figure says so instead
            imp = optuna.importance.get_param_importances(
                study, evaluator=PedAnovaImportanceEvaluator()
            )
    except (ValueError, RuntimeError, ZeroDivisionError) as exc:
        imp = {}
        note = f"no importances: {exc}"
    if imp:
        names = list(imp)[::-1]
        ax.barh(names, [imp[n] for n in names], color="tab:blue")
        ax.set_xlabel("importance (PED-ANOVA)")
    else:
        ax.text(0.5, 0.5, note or "not enough finished trials", ha="center", va="center")
        ax.set_axis_off()
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    write_file_atomic(path, lambda tmp: fig.savefig(tmp, format="png"))
    plt.close(fig)
    return note


def write_outputs(
    study: Any,
    bundle: SweepBundle,
    out: Path,
    rows: list[dict[str, Any]],
    log: Callable[[str], None],
) -> tuple[dict[str, Any] | None, list[Path]]:
    """Write trials.csv, trials.parquet, the two figures and the best config."""
    spec = bundle.spec
    files = [out / f"{TABLE_STEM}.csv"]
    write_text_atomic(files[0], table_csv(rows))
    if _write_parquet(out / f"{TABLE_STEM}.parquet", rows):
        files.append(out / f"{TABLE_STEM}.parquet")
    title = f"sweep {spec.name}: {spec.objective.measure} on {bundle.plan_path.stem}"
    _history_figure(
        out / HISTORY_PNG, rows, title, spec.objective.measure, spec.objective.direction
    )
    files.append(out / HISTORY_PNG)
    _importance_figure(out / IMPORTANCE_PNG, study, f"sweep {spec.name}: parameter importances")
    files.append(out / IMPORTANCE_PNG)
    best = best_row(rows, spec.objective.direction)
    if best is not None:
        params = decode_params(spec.space, {p.path: best[p.path] for p in spec.space})
        write_text_atomic(out / BEST_FILE, _best_yaml(bundle, best, out, params))
        files.append(out / BEST_FILE)
    else:
        log("no trial completed: no best config written")
    return best, files
