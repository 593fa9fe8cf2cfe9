"""Figures (PNG, matplotlib): each policy's reps and PE per set (a panel per daily pattern,
as the paper plots them) and the reward of every policy across cells."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..atomic import write_bytes_atomic

__all__ = ["policy_figure", "PolicyFigures", "reward_figure"]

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


def _save(fig: Any, path: Path, tight: bool = True) -> None:
    """``tight``: crop to what was drawn (one more layout pass and draw; a figure whose
    margins are set by hand does without)."""
    import io

    buffer = io.BytesIO()
    crop = {"bbox_inches": "tight"} if tight else {}
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None}, **crop)
    write_bytes_atomic(path, buffer.getvalue())


def _gaps(values: list[float | None]) -> list[float]:
    """A curve with no value (no session played that set) as gaps in the line."""
    return [float("nan") if v is None else v for v in values]


def policy_figure(
    path: Path,
    title: str,
    per_pattern: dict[str, dict[str, dict[str, list[float | None]]]],
    goal: list[int],
    day_titles: dict[str, str] | None = None,
) -> None:
    """One policy on every daily pattern: a column per pattern (titled by ``day_titles``),
    instructed vs baseline reps (top row) and PE (bottom row) per set, one line per
    tolerance group. Means are over the sessions that played each set; a set some sessions
    skipped is marked with an open circle on the goal line (the share played beside it)."""
    with PolicyFigures(goal, day_titles) as figures:
        figures.draw(path, title, per_pattern)


class PolicyFigures:
    """The :func:`policy_figure` of each of a plan's policies, drawn on one matplotlib
    figure: its panels, ticks and margins are made once, and each policy's lines replace
    the previous policy's (making the panels and their ticks again was about half of each
    figure's time). Every file is the one :func:`policy_figure` draws on its own."""

    def __init__(self, goal: list[int], day_titles: dict[str, str] | None = None) -> None:
        self.goal = goal
        self.titles = day_titles or {}
        self._fig: Any = None
        self._axes: Any = None
        self._patterns: list[str] = []

    def __enter__(self) -> PolicyFigures:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Free the figure."""
        if self._fig is not None:
            _pyplot().close(self._fig)
        self._fig = None

    def draw(
        self,
        path: Path,
        title: str,
        per_pattern: dict[str, dict[str, dict[str, list[float | None]]]],
    ) -> None:
        """Draw one policy's figure (see :func:`policy_figure`) into ``path``."""
        patterns = list(per_pattern)
        if self._fig is None or patterns != self._patterns:
            self.close()
            self._panels(patterns)
        fig, axes, goal = self._fig, self._axes, self.goal
        sets = list(range(1, len(goal) + 1))
        # The last policy's lines out, and their data limits with them (relim over no
        # lines), before any line goes in: the panels are then as new ones.
        for ax in fig.axes:
            for line in list(ax.lines):
                line.remove()
            ax.relim()
        for j, pattern in enumerate(patterns):
            top, bottom = axes[0][j], axes[1][j]
            top.step(sets, goal, where="mid", color="#999999", linewidth=1, label="goal reps")
            skipped: set[int] = set()
            for tol, data in per_pattern[pattern].items():
                colour = _COLOURS.get(tol, "black")
                for reps, style in _REPS_STYLES.items():
                    top.plot(sets, _gaps(data[reps]), color=colour, label=f"{tol}: {reps}", **style)
                bottom.plot(
                    sets, _gaps(data["pe"]), color=colour, marker="o", markersize=2, label=tol
                )
                shares = data.get("played", [])
                skipped |= {i for i, share in enumerate(shares) if share is not None and share < 1}
            if skipped:
                marks = sorted(skipped)
                top.plot(
                    [sets[i] for i in marks],
                    [goal[i] for i in marks],
                    linestyle="none",
                    marker="o",
                    markersize=6,
                    markerfacecolor="none",
                    color="#555555",
                    label="set skipped in some sessions",
                )
            bottom.axhline(3.0, color="#999999", linewidth=1, linestyle=":")
        seen: dict[str, Any] = {}
        for ax in axes[0]:
            for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
                seen.setdefault(label, handle)
        for legend in list(fig.legends):
            legend.remove()
        fig.legend(
            list(seen.values()), list(seen), loc="lower center", ncol=min(7, len(seen)), fontsize=7
        )
        fig.suptitle(title)
        _save(fig, path, tight=False)

    def _panels(self, patterns: list[str]) -> None:
        """The figure's panels, a column per pattern, with all that no policy changes."""
        plt = _pyplot()
        n = max(1, len(patterns))
        fig, axes = plt.subplots(
            2, n, figsize=(3.1 * n + 1.0, 5.6), sharex=True, sharey="row", squeeze=False
        )
        for j, pattern in enumerate(patterns):
            top, bottom = axes[0][j], axes[1][j]
            # A fixed title height: placing it automatically measures the axes again at draw.
            top.set_title(self.titles.get(pattern, pattern), fontsize=9, y=1.0, pad=4)
            top.grid(alpha=0.3)
            bottom.set_ylim(0, 10)
            bottom.set_xlabel("set")
            bottom.grid(alpha=0.3)
        axes[0][0].set_ylabel("reps (mean)")
        axes[1][0].set_ylabel("PE, Borg CR10 (mean)")
        # Margins in inches, set by hand: matplotlib's automatic layout (tight_layout and a
        # tight crop) measured every tick label again and cost two thirds of this figure's
        # time, and a report draws one per policy.
        width, height = fig.get_size_inches()
        fig.subplots_adjust(
            left=0.75 / width,
            right=1 - 0.15 / width,
            bottom=0.95 / height,
            top=1 - 0.65 / height,
            wspace=0.06,
            hspace=0.08,
        )
        self._fig, self._axes, self._patterns = fig, axes, patterns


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
