"""Dialogs of the walkthrough: choosing a session, wizard and role-play inputs.

Each dialog dismisses with plain values (or None when cancelled) and leaves the session
alone: the app applies the result to its runner.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from rich.markup import escape
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen, Screen
from textual.widgets import Footer, Input, Label, OptionList
from textual.widgets.option_list import Option

from physio_dsl.agents.policies import BUILTIN_DESCRIPTIONS
from physio_dsl.agents.store import locate
from physio_dsl.errors import PhysioError
from physio_dsl.loader import PlanBundle
from physio_dsl.schema.borg import EXERTION_QUESTIONS
from physio_dsl.session.engine import MAX_INSTRUCTED_REPS
from physio_dsl.walkthrough.runner import trained_policies

# List titles in the words of the CLI and report.md.
_TITLE = {"pattern": "Daily pattern"}

__all__ = [
    "Choice",
    "PickerScreen",
    "WizardScreen",
    "RoleplayScreen",
    "RoleplayInput",
    "policy_options",
]


@dataclass(frozen=True)
class Choice:
    """The session picked in :class:`PickerScreen`."""

    patient: str
    pattern: str
    policy: str


def policy_options(
    bundle: PlanBundle, given: str | None, roots: Sequence[Path] | None = None
) -> tuple[list[tuple[str, str, str]], str | None]:
    """The policy list: built-ins, then the trained policies that fit the plan (from the
    policy stores ``roots``, see :func:`~physio_dsl.walkthrough.runner.trained_policies`);
    and ``given`` (a folder or a stored policy's name) as its entry.

    A ``given`` policy that is not listed comes first, so the command line's choice is kept.
    """
    items = [(key, key, desc) for key, desc in BUILTIN_DESCRIPTIONS.items()]
    trained = [
        (str(t.path), t.name, f"trained {t.algorithm_label} · {t.path}")
        for t in trained_policies(bundle, roots)
    ]
    items += trained
    if given and given not in BUILTIN_DESCRIPTIONS:
        folder = locate(given) or Path(given)
        same = [key for key, _, _ in trained if Path(key).resolve() == folder.resolve()]
        if same:
            given = same[0]
        else:
            items.insert(0, (given, given, "trained policy"))
    return items, given


class PickerScreen(Screen[Choice]):
    """Pick the patient, the performance pattern and the policy, one list after another."""

    BINDINGS = [Binding("escape", "app.quit", "Quit"), Binding("tab", "focus_next", "Next list")]

    def __init__(
        self,
        options: dict[str, list[tuple[str, str, str]]],
        chosen: dict[str, str | None],
    ) -> None:
        super().__init__()
        self.options = options  # list name -> [(id, label, description)]
        self.chosen = dict(chosen)

    def compose(self) -> ComposeResult:
        """Three lists side by side, with any value given on the command line highlighted."""
        yield Label("Choose a session: Enter picks and moves on; Esc quits.", id="picker-help")
        with Horizontal(id="picker"):
            for name, items in self.options.items():
                with Vertical(classes="pick"):
                    yield Label(_TITLE.get(name, name.capitalize()), classes="pick-title")
                    ol = OptionList(
                        *(
                            Option(f"{escape(label)}  [dim]{escape(desc)}[/dim]", id=key)
                            for key, label, desc in items
                        ),
                        id=f"pick-{name}",
                    )
                    keys = [k for k, _, _ in items]
                    given = self.chosen.get(name)
                    ol.highlighted = keys.index(given) if given in keys else 0
                    yield ol
        yield Footer()

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        """Record the pick; after the last list, start the session."""
        name = (event.option_list.id or "").removeprefix("pick-")
        self.chosen[name] = event.option.id
        names = list(self.options)
        if name != names[-1]:
            self.query_one(f"#pick-{names[names.index(name) + 1]}", OptionList).focus()
            return
        for n in names:
            if self.chosen.get(n) is None:
                ol = self.query_one(f"#pick-{n}", OptionList)
                self.chosen[n] = ol.get_option_at_index(ol.highlighted or 0).id
        self.dismiss(
            Choice(
                str(self.chosen["patient"]), str(self.chosen["pattern"]), str(self.chosen["policy"])
            )
        )


class _Dialog(ModalScreen[object]):
    """A small centred form; Enter in the last field submits, Esc cancels."""

    BINDINGS = [Binding("escape", "cancel", "Cancel")]
    TITLE_TEXT = ""
    HELP_TEXT = ""

    def fields(self) -> ComposeResult:
        """The form's inputs."""
        raise NotImplementedError

    def compose(self) -> ComposeResult:
        """Title, help, fields and an error line."""
        with Vertical(classes="dialog"):
            yield Label(self.TITLE_TEXT, classes="dialog-title")
            yield Label(self.HELP_TEXT, classes="dialog-help")
            yield from self.fields()
            yield Label("", id="dialog-error")

    def action_cancel(self) -> None:
        """Close without a result."""
        self.dismiss(None)

    def error(self, message: str) -> None:
        """Show why the form cannot be submitted."""
        self.query_one("#dialog-error", Label).update(message)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        """Move to the next field, or submit from the last one."""
        inputs = list(self.query(Input))
        if event.input is not inputs[-1]:
            inputs[inputs.index(event.input) + 1].focus()
            return
        self.submit()

    def submit(self) -> None:
        """Validate and dismiss with the form's value."""
        raise NotImplementedError


def _int(text: str) -> int | None:
    try:
        return int(text.strip())
    except ValueError:
        return None


@dataclass(frozen=True)
class WizardInput:
    """The reps a wizard typed, and whether they confirmed them outside the safety limits."""

    reps: int
    confirmed: bool


class WizardScreen(_Dialog):
    """Type the reps the robot instructs for the next set (Wizard of Oz).

    Reps outside the plan's safety limits are not sent at once: the dialog says which
    rule they break, and Enter again on the same number confirms them (logged as a
    ``confirmed_override``).
    """

    TITLE_TEXT = "Wizard: instruct the next set yourself"

    def __init__(
        self, suggested: int, check: Callable[[int], tuple[int, str | None]] | None = None
    ) -> None:
        super().__init__()
        self.HELP_TEXT = f"The policy would instruct {suggested} reps."
        self.check = check
        self._warned: int | None = None

    def fields(self) -> ComposeResult:
        """One number."""
        yield Input(placeholder="reps to instruct (1-100)", type="integer", id="wizard-reps")

    def submit(self) -> None:
        """Dismiss with the typed reps (asking for confirmation outside the limits)."""
        reps = _int(self.query_one("#wizard-reps", Input).value)
        if reps is None or not 1 <= reps <= 100:
            self.error("Type a whole number of reps between 1 and 100.")
            return
        allowed, rule = self.check(reps) if self.check is not None else (reps, None)
        if allowed != reps and self._warned != reps:
            self._warned = reps
            what = "skips this set" if allowed == 0 else f"allows {allowed}"
            self.error(
                f"{reps} reps is outside the safety limits ({rule} {what}). "
                "Press Enter again to confirm, or change the number."
            )
            return
        self.dismiss(WizardInput(reps, allowed != reps))


@dataclass(frozen=True)
class RoleplayInput:
    """What the role-playing patient typed."""

    achieved: int
    answer: str
    pe: float


class RoleplayScreen(_Dialog):
    """Play the patient for the next set: the reps you managed and how it felt."""

    TITLE_TEXT = "Role-play: you are the patient"

    def __init__(
        self,
        instructed: int,
        spoken: str,
        read_pe: Callable[[str], float],
        question: str = EXERTION_QUESTIONS[0],
    ) -> None:
        super().__init__()
        self.read_pe = read_pe
        self.question = question
        self.HELP_TEXT = (
            f"Robot: “{spoken}” Type the reps you did, then say how it felt (or a PE score 0-10)."
        )
        self.instructed = instructed

    def fields(self) -> ComposeResult:
        """Achieved reps and the answer."""
        yield Input(
            placeholder=f"reps you did (0-{MAX_INSTRUCTED_REPS}, asked {self.instructed})",
            type="integer",
            id="roleplay-reps",
        )
        yield Input(placeholder=self.question, id="roleplay-answer")

    def submit(self) -> None:
        """Dismiss with the reps and answer (the app turns the answer into a PE)."""
        reps = _int(self.query_one("#roleplay-reps", Input).value)
        answer = self.query_one("#roleplay-answer", Input).value.strip()
        if reps is None or not 0 <= reps <= MAX_INSTRUCTED_REPS:
            self.error(f"Type the reps you did: a whole number 0-{MAX_INSTRUCTED_REPS}.")
            return
        if not answer:
            self.error("Type an answer, or a PE score 0-10.")
            return
        try:
            pe = self.read_pe(answer)
        except PhysioError as exc:
            self.error(str(exc))
            return
        self.dismiss(RoleplayInput(reps, answer, pe))
