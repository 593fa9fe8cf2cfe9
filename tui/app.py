"""The session walkthrough app: binds keys to a :class:`SessionRunner` and renders it.

All session state lives in the runner (``physio_dsl.walkthrough.runner``); this class only turns key
presses into runner calls, keeps the timers for autoplay and the animation, and asks the
panels to re-render.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.timer import Timer
from textual.widgets import Footer, Header, HelpPanel

from physio_dsl.errors import PhysioError
from physio_dsl.loader import PlanBundle, load_plan
from physio_dsl.walkthrough.runner import (
    SessionRunner,
    exertion_from_answer,
    find_patient,
    find_pattern,
)

from .screens import (
    Choice,
    PickerScreen,
    RoleplayInput,
    RoleplayScreen,
    WizardInput,
    WizardScreen,
    policy_options,
)
from .widgets import AgentPanel, ChartsPanel, Panel, PatientPanel, ProgressPanel, RobotPanel

__all__ = ["PhysioApp", "SessionSpec", "make_app", "AUTOPLAY_DELAYS"]

# Seconds between sets in autoplay, slowest first; + and - move along this list.
AUTOPLAY_DELAYS: tuple[float, ...] = (3.0, 2.0, 1.0, 0.5, 0.25, 0.1)
ANIMATION_DELAY = 0.5


@dataclass
class SessionSpec:
    """What to open: the plan and, when known, the patient, pattern, policy and seed."""

    bundle: PlanBundle
    patient: str | None = None
    pattern: str | None = None
    policy: str | None = None
    seed: int = 0
    # The policy stores the picker lists trained policies from (None: the policy store and
    # the plan's project's; see physio_dsl.agents.store.search_roots).
    policy_roots: tuple[Path, ...] | None = None
    # The mean PE heard in the patient's previous session (None: none), for a policy with
    # a last_session_pe feature.
    last_pe: float | None = None


class PhysioApp(App[None]):
    """Step through a simulated session set by set and see what the robot does."""

    CSS_PATH = "app.tcss"
    TITLE = "physio"
    # Footer order: the keys a first-time user needs first (80 columns show about nine).
    BINDINGS = [
        Binding("space,n", "step", "Next", key_display="space"),
        Binding("a", "autoplay", "Auto"),
        Binding("w", "wizard", "Wizard"),
        Binding("p", "roleplay", "Role-play"),
        Binding("b", "baseline", "Reveal"),
        Binding("r", "restart", "Reseed"),
        Binding("e", "export", "Export"),
        Binding("question_mark", "help", "Help", key_display="?"),
        Binding("q", "quit", "Quit"),
        # The agent panel's subtitle names this key (the footer has no room at 80 columns).
        Binding("d", "details", "Research view"),
        Binding("plus,equals_sign", "faster", "Autoplay faster", key_display="+"),
        Binding("minus", "slower", "Autoplay slower", key_display="-"),
    ]

    def __init__(
        self,
        spec: SessionSpec,
        runner: SessionRunner | None = None,
        animate: bool = True,
        export_dir: Path | None = None,
    ) -> None:
        super().__init__()
        self.spec = spec
        self.runner = runner
        self.animated = animate
        self.export_dir = export_dir or Path.cwd()
        self.speed = 2  # index into AUTOPLAY_DELAYS
        self.autoplay_timer: Timer | None = None
        self.last_export: Path | None = None

    # -- layout ------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        """Progress on top, robot beside patient and agent, history below."""
        yield Header()
        yield ProgressPanel(id="progress")
        with Horizontal(id="main"):
            yield RobotPanel(id="robot")
            with Vertical(id="side"):
                yield PatientPanel(id="patient")
                yield AgentPanel(id="agent")
        yield ChartsPanel(id="charts")
        yield Footer(compact=True, show_command_palette=False)

    def on_mount(self) -> None:
        """Show the session, or the pickers first when something was not given."""
        if self.animated:
            self.set_interval(ANIMATION_DELAY, self._next_frame)
        if self.runner is None:
            self.push_screen(self._picker(), self._picked)
        else:
            self.redraw()

    def _picker(self) -> PickerScreen:
        b = self.spec.bundle
        policies, policy = policy_options(b, self.spec.policy, self.spec.policy_roots)
        options = {
            "patient": [(p.id, p.id, f"{p.tolerance} tolerance") for p in b.patients],
            "pattern": [(p.id, p.id, p.title) for p in b.patterns],
            "policy": policies,
        }
        chosen = {"patient": self.spec.patient, "pattern": self.spec.pattern, "policy": policy}
        return PickerScreen(options, chosen)

    def _picked(self, choice: Choice | None) -> None:
        if choice is None:
            self.exit()
            return
        try:
            self.runner = _runner(
                self.spec.bundle,
                choice.patient,
                choice.pattern,
                choice.policy,
                self.spec.seed,
                self.spec.last_pe,
            )
        except PhysioError as exc:
            self.notify(str(exc), title="Cannot start", severity="error")
            self.push_screen(self._picker(), self._picked)
            return
        self.redraw()

    def redraw(self) -> None:
        """Re-render every panel from the runner, and the title from the session."""
        r = self.runner
        if r is not None:
            self.sub_title = (
                f"{r.bundle.plan.name} · {r.patient.id} · {r.pattern.id} · "
                f"{r.policy.name} · seed {r.seed}" + self._mode_text()
            )
        for panel in self.query(Panel):
            panel.show(r)

    def _mode_text(self) -> str:
        if self.autoplay_timer is None:
            return ""
        return f" · autoplay {AUTOPLAY_DELAYS[self.speed]:g}s"

    def _next_frame(self) -> None:
        robot = self.query_one(RobotPanel)
        robot.frame = (robot.frame + 1) % 4

    # -- controls ----------------------------------------------------------------------

    def _live_runner(self) -> SessionRunner | None:
        """The runner if a set can be done now; otherwise say why and return None."""
        if self.runner is None:
            return None
        if self.runner.done:
            self.notify("The session is over: r restarts with a new seed, e exports the log.")
            self._stop_autoplay()
            return None
        return self.runner

    def _after_set(self) -> None:
        self.query_one(RobotPanel).frame = 0
        if self.runner is not None and self.runner.done:
            self._stop_autoplay()
        self.redraw()

    def action_step(self) -> None:
        """Do the next set as the policy instructs."""
        runner = self._live_runner()
        if runner is not None:
            runner.step()
            self._after_set()

    def action_autoplay(self) -> None:
        """Start or stop stepping automatically."""
        if self.autoplay_timer is not None:
            self._stop_autoplay()
        elif self._live_runner() is not None:
            self.autoplay_timer = self.set_interval(AUTOPLAY_DELAYS[self.speed], self.action_step)
        self.redraw()

    def _stop_autoplay(self) -> None:
        if self.autoplay_timer is not None:
            self.autoplay_timer.stop()
            self.autoplay_timer = None

    def _set_speed(self, delta: int) -> None:
        self.speed = min(max(self.speed + delta, 0), len(AUTOPLAY_DELAYS) - 1)
        if self.autoplay_timer is not None:
            self._stop_autoplay()
            self.autoplay_timer = self.set_interval(AUTOPLAY_DELAYS[self.speed], self.action_step)
        self.notify(f"Autoplay: one set every {AUTOPLAY_DELAYS[self.speed]:g} s", timeout=1.5)
        self.redraw()

    def action_faster(self) -> None:
        """Shorten the autoplay delay."""
        self._set_speed(+1)

    def action_slower(self) -> None:
        """Lengthen the autoplay delay."""
        self._set_speed(-1)

    def action_restart(self) -> None:
        """Start the session again with the next seed."""
        if self.runner is None:
            return
        self._stop_autoplay()
        self.runner.restart()
        self.notify(f"Restarted with seed {self.runner.seed}", timeout=2)
        self._after_set()

    def action_baseline(self) -> None:
        """Reveal or hide the hidden baseline reps."""
        if self.runner is not None:
            shown = self.runner.toggle_baseline()
            self.notify("Baseline revealed" if shown else "Baseline hidden", timeout=1.5)
            self.redraw()

    def action_details(self) -> None:
        """Switch the agent panel between the clinical and the research view."""
        panel = self.query_one(AgentPanel)
        panel.research = not panel.research
        self.notify(
            "Research view: state codes, action values, reward terms"
            if panel.research
            else "Clinical view",
            timeout=1.5,
        )
        self.redraw()

    def action_wizard(self) -> None:
        """Type the reps for the next set yourself."""
        runner = self._live_runner()
        if runner is None or runner.instruction is None:
            return
        self._stop_autoplay()

        def done(typed: object) -> None:
            if isinstance(typed, WizardInput) and self.runner is not None and not self.runner.done:
                self.runner.step_wizard(typed.reps, confirmed=typed.confirmed)
                self._after_set()

        screen = WizardScreen(runner.instruction.instructed_reps, runner.override_check)
        self.push_screen(screen, done)

    def action_roleplay(self) -> None:
        """Play the patient for the next set: type the reps done and an answer."""
        runner = self._live_runner()
        if runner is None or runner.instruction is None:
            return
        self._stop_autoplay()
        ins = runner.instruction

        def done(reply: object) -> None:
            if (
                isinstance(reply, RoleplayInput)
                and self.runner is not None
                and not self.runner.done
            ):
                self.runner.step_roleplay(reply.achieved, reply.answer, pe=reply.pe)
                self._after_set()

        screen = RoleplayScreen(
            ins.instructed_reps,
            ins.spoken,
            exertion_from_answer,
            question=runner.question(ins.set_number),
        )
        self.push_screen(screen, done)

    def action_export(self) -> None:
        """Write the session log as JSONL (the ``physio sim`` record format)."""
        r = self.runner
        if r is None:
            return
        if not r.sets:
            self.notify("Nothing to export yet: play a set first.", severity="warning")
            return
        name = f"session-{r.bundle.plan.name}-{r.patient.id}-{r.pattern.id}-{r.seed}.jsonl"
        try:
            self.last_export = r.export_jsonl(self.export_dir / name)
        except (PhysioError, OSError) as exc:
            self.notify(str(exc), title="Export failed", severity="error")
            return
        self.notify(f"{len(r.sets)} sets written to {self.last_export}", title="Exported")

    def action_help(self) -> None:
        """Show or hide the key list."""
        if self.screen.query(HelpPanel):
            self.action_hide_help_panel()
        else:
            self.action_show_help_panel()


def _runner(
    bundle: PlanBundle,
    patient: str | None,
    pattern: str | None,
    policy: str,
    seed: int,
    last_pe: float | None = None,
) -> SessionRunner:
    return SessionRunner(
        bundle, find_patient(bundle, patient), find_pattern(bundle, pattern), policy, seed, last_pe
    )


def make_app(
    plan: str | Path,
    patient: str | None = None,
    pattern: str | None = None,
    policy: str | None = None,
    seed: int = 0,
    animate: bool = True,
    export_dir: Path | None = None,
    policy_roots: Sequence[str | Path] | None = None,
    last_pe: float | None = None,
) -> PhysioApp:
    """The walkthrough app for ``plan``; with all of patient, pattern and policy given it
    opens on the session, otherwise on the pickers (the CLI and the tests both use this).
    ``policy_roots``: the policy stores the picker lists trained policies from (default:
    the policy store and the plan's project's, see :mod:`physio_dsl.agents.store`).

    Raises PhysioError (before any screen opens) for a bad plan, patient, pattern or policy.
    """
    bundle = load_plan(plan)
    if patient is not None:
        find_patient(bundle, patient)
    if pattern is not None:
        find_pattern(bundle, pattern)
    roots = None if policy_roots is None else tuple(Path(r) for r in policy_roots)
    spec = SessionSpec(bundle, patient, pattern, policy, seed, roots, last_pe)
    runner = None
    if patient is not None and pattern is not None and policy is not None:
        runner = _runner(bundle, patient, pattern, policy, seed, last_pe)
    return PhysioApp(spec, runner, animate=animate, export_dir=export_dir)
