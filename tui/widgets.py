"""The walkthrough's panels: thin widgets that render a runner through :mod:`tui.render`.

Each panel re-renders from the runner on :meth:`refresh` and on every resize, so a panel
never holds state of its own besides the animation frame.
"""

from __future__ import annotations

from rich.console import RenderableType
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from physio_dsl.walkthrough.runner import SessionRunner

from . import render

__all__ = ["Panel", "ProgressPanel", "RobotPanel", "PatientPanel", "AgentPanel", "ChartsPanel"]


class Panel(Widget):
    """A bordered panel showing one view of the session (empty until a runner is set)."""

    TITLE = ""
    runner: SessionRunner | None = None

    def on_mount(self) -> None:
        """Title the border."""
        self.border_title = self.TITLE

    def show(self, runner: SessionRunner | None) -> None:
        """Render ``runner`` from now on."""
        self.runner = runner
        if runner is not None:
            self.border_title, self.border_subtitle = self.titles(runner)
        self.refresh(layout=True)

    def titles(self, runner: SessionRunner) -> tuple[str, str]:
        """The border's title and subtitle."""
        return self.TITLE, ""

    def render(self) -> RenderableType:
        """The panel's text, or a hint while no session is loaded."""
        if self.runner is None:
            return Text("Choose a patient, pattern and policy.", style="dim")
        size = self.content_size
        return self.draw(self.runner, max(size.width, 1), max(size.height, 1))

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """The panel's text for a content area of ``width`` × ``height``."""
        raise NotImplementedError


class ProgressPanel(Panel):
    """Where the session is: phase → block → set."""

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """The structure line and the current set."""
        return render.progress_text(runner, width)


class RobotPanel(Panel):
    """What the robot says, shows and demonstrates for the next set."""

    TITLE = "Robot"
    frame: reactive[int] = reactive(0)

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """Instruction, caption, animation frame, arm demonstration and action string."""
        return render.robot_text(runner, width, height, self.frame)


class PatientPanel(Panel):
    """What the patient did and answered in the last set."""

    TITLE = "Patient"

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """Achieved reps, PE, the question and answer, the baseline."""
        return render.patient_text(runner, width, height)

    def titles(self, runner: SessionRunner) -> tuple[str, str]:
        """Who the patient is; the baseline (hidden until revealed)."""
        return render.patient_titles(runner)


class AgentPanel(Panel):
    """What the robot asks for next and why; with ``research`` on, the agent's state
    features, chosen action, action values and reward terms."""

    TITLE = "Robot's choice"
    research = False

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """The clinical view, or state, choice, value bars and the last reward's terms."""
        return render.agent_text(runner, width, height, self.research)

    def titles(self, runner: SessionRunner) -> tuple[str, str]:
        """The policy (and, in the research view, its state code and total reward)."""
        return render.agent_titles(runner, self.research)


class ChartsPanel(Panel):
    """Per-set history: instructed vs baseline, PE and cumulative reward."""

    TITLE = "History"

    def draw(self, runner: SessionRunner, width: int, height: int) -> Text:
        """Sparklines, one set per cell."""
        return render.charts_text(runner, width)
