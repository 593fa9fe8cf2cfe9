"""Figures (PNG, matplotlib): each policy's reps and PE per set (a panel per daily pattern,
as the paper plots them) and the reward of every policy across cells."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..atomic import write_bytes_atomic

__all__ = ["policy_figure", "reward_figure"]

_COLOURS = {"low": "#d62728", "average": "#1f77b4", "high": "#2ca02c"}
# Instructed reps solid with markers, baseline reps dashed (the paper's per-pattern plots).
_REPS_STYLES: dict[str, dict[str, Any]] = {
    "instructed": {"marker": "o", "markersize": 3},
    "baseline": {"linestyle": "--", "linewidth": 1},
}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")  # no display here; never pick an interactive backend
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> None:
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    write_bytes_atomic(path, buffer.getvalue())


def policy_figure(
    path: Path,
    title: str,
    per_pattern: dict[str, dict[str, dict[str, list[float]]]],
    goal: list[int],
) -> None:
    """One policy on every daily pattern: a column per pattern, instructed vs baseline reps
    (top row) and PE (bottom row) per set, one line per tolerance group."""
    plt = _pyplot()
    patterns = list(per_pattern)
    n = max(1, len(patterns))
    fig, axes = plt.subplots(
        2, n, figsize=(3.1 * n + 1.0, 5.6), sharex=True, sharey="row", squeeze=False
    )
    sets = list(range(1, len(goal) + 1))
    for j, pattern in enumerate(patterns):
        top, bottom = axes[0][j], axes[1][j]
        top.step(sets, goal, where="mid", color="#999999", linewidth=1, label="goal reps")
        for tol, data in per_pattern[pattern].items():
            colour = _COLOURS.get(tol, "black")
            for reps, style in _REPS_STYLES.items():
                top.plot(sets, data[reps], color=colour, label=f"{tol}: {reps}", **style)
            bottom.plot(sets, data["pe"], color=colour, marker="o", markersize=2, label=tol)
        top.set_title(pattern, fontsize=9)
        top.grid(alpha=0.3)
        bottom.axhline(3.0, color="#999999", linewidth=1, linestyle=":")
        bottom.set_ylim(0, 10)
        bottom.set_xlabel("set")
        bottom.grid(alpha=0.3)
    axes[0][0].set_ylabel("reps (mean)")
    axes[1][0].set_ylabel("PE, Borg CR10 (mean)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(7, len(labels)), fontsize=7)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    _save(fig, path)
    plt.close(fig)


def reward_figure(
    path: Path,
    title: str,
    policies: list[str],
    cells: list[str],
    values: list[list[float]],
    n_sets: int,
) -> None:
    """Mean episode reward of every policy in every (tolerance x pattern) cell, as a heatmap."""
    plt = _pyplot()
    width = max(6.0, 0.55 * len(cells) + 2.5)
    fig, ax = plt.subplots(figsize=(width, 0.55 * len(policies) + 2.2))
    image = ax.imshow(
        values, cmap="viridis", vmin=min(0.0, min(map(min, values))), vmax=n_sets, aspect="auto"
    )
    ax.set_xticks(range(len(cells)), cells, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(policies)), policies, fontsize=8)
    for i, row in enumerate(values):
        for j, value in enumerate(row):
            ax.text(
                j,
                i,
                f"{value:.1f}",
                ha="center",
                va="center",
                fontsize=6,
                color="white" if value < 0.6 * n_sets else "black",
            )
    ax.set_title(title)
    fig.colorbar(image, ax=ax, label=f"mean episode reward (of {n_sets})")
    _save(fig, path)
    plt.close(fig)
