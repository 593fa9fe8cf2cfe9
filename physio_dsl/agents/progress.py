"""A rich progress bar for SB3 training (SB3's own bar would need tqdm)."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from stable_baselines3.common.callbacks import BaseCallback

__all__ = ["RichProgressCallback"]


class RichProgressCallback(BaseCallback):
    """Shows timesteps done and the mean return of recent episodes on stderr."""

    def __init__(self, total: int, console: Console | None = None, label: str = "PPO") -> None:
        super().__init__()
        self.total = total
        self.console = console or Console(stderr=True)
        self.label = label
        self._progress: Progress | None = None
        self._task: Any = None

    def _on_training_start(self) -> None:
        self._progress = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[reward]}"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            console=self.console,
            transient=False,
        )
        self._progress.start()
        self._task = self._progress.add_task(self.label, total=self.total, reward="")

    def _on_step(self) -> bool:
        if self._progress is not None:
            buf = self.model.ep_info_buffer
            reward = f"ep reward {sum(e['r'] for e in buf) / len(buf):6.2f}" if buf else ""
            self._progress.update(self._task, completed=self.num_timesteps, reward=reward)
        return True

    def _on_training_end(self) -> None:
        if self._progress is not None:
            self._progress.update(self._task, completed=min(self.num_timesteps, self.total))
            self._progress.stop()
            self._progress = None
