"""The walkthrough's front end over the session engine: one key press, one set.

:class:`SessionRunner` is a :class:`~physio_dsl.session.SessionEngine` with what a
walkthrough adds: the hidden baseline shown on request, the robot's on-screen pictures, and
the ways a person at the keyboard plays a set (next set as the policy instructs, a wizard's
reps, a role-played patient's reps and words). It has no user-interface code: the Textual
app in ``tui/`` only renders it and binds keys to it. Its public names (and the engine's
records it shows) are importable from here, as the app does.
"""

from __future__ import annotations

from ..agents.trained_catalog import TrainedPolicy, trained_policies
from ..session import MAX_INSTRUCTED_REPS, UNVISITED_NOTE, SessionEngine, find_patient, find_pattern
from ..session.engine import check_reps, check_score
from ..session.slots import SetSlot
from ..session.views import (
    AgentView,
    Feature,
    History,
    Instruction,
    PatientReply,
    Perceived,
    SafetyEvent,
    SetRecord,
)
from ..session.wording import BORG_CR10, borg_label
from .media import animation_frames
from .presentation import IllustratedInstruction, illustrate
from .roleplay import exertion_from_answer, pain_from_answer

__all__ = [
    "BORG_CR10",
    "UNVISITED_NOTE",
    "AgentView",
    "Feature",
    "History",
    "IllustratedInstruction",
    "Instruction",
    "PatientReply",
    "Perceived",
    "SafetyEvent",
    "SetRecord",
    "SetSlot",
    "SessionRunner",
    "TrainedPolicy",
    "animation_frames",
    "borg_label",
    "exertion_from_answer",
    "find_pattern",
    "find_patient",
    "trained_policies",
]


class SessionRunner(SessionEngine):
    """One walkthrough session: a patient, a pattern and a policy, stepped set by set."""

    baseline_revealed = False

    @property
    def instruction(self) -> IllustratedInstruction | None:
        """What the robot instructs for the next set, with its on-screen pictures."""
        words = super().instruction
        return None if words is None else illustrate(words)

    def toggle_baseline(self) -> bool:
        """Show or hide the hidden baseline reps; returns whether they are now shown."""
        self.baseline_revealed = not self.baseline_revealed
        return self.baseline_revealed

    def current_baseline(self) -> int | None:
        """The baseline reps of the next set, or None when hidden or done."""
        if not self.baseline_revealed or self.done:
            return None
        return int(self.core.baseline[self.core.t])

    def step(self) -> SetRecord:
        """Do the next set as the policy instructs, with the simulated patient."""
        return self.play_model()

    def step_wizard(self, reps: int, confirmed: bool = False) -> SetRecord:
        """Do the next set with ``reps`` typed in by a human (Wizard of Oz).

        Reps outside the plan's safety limits need ``confirmed``; the set is then logged
        with the ``confirmed_override`` rule.
        """
        self.override(reps, confirmed)
        return self.play_model()

    def step_live(
        self,
        counted: int,
        pe: float | None,
        answer: str | None,
        override: int | None = None,
        confirmed: bool = False,
    ) -> SetRecord:
        """Do the next set as a live session does: the reps the robot counted and, when it
        asked, the exertion score it heard (``answer`` is what the patient said). An
        ``override`` (the operator's reps) outside the limits needs ``confirmed``."""
        check_reps(counted, "counted reps")
        if pe is not None:
            check_score(pe)
        if override is not None:
            self.override(override, confirmed)
        self.observe(counted)
        return self.answer(pe, answer)

    def step_roleplay(
        self, achieved: int, answer: str, pe: float | None = None, wizard_reps: int | None = None
    ) -> SetRecord:
        """Do the next set with a role-played patient: achieved reps and a typed answer.

        The PE is ``pe`` if given, else the answer read as a number or by the perception
        interpreter; ``wizard_reps`` also overrides the robot's instruction.
        """
        self._running()
        check_reps(achieved, "achieved reps", high=MAX_INSTRUCTED_REPS)
        if pe is None:
            pe = exertion_from_answer(answer)
        return self.play_roleplay(achieved, answer, pe, wizard_reps, pain_from_answer(answer))
