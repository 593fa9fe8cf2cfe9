"""One live session driven by protocol messages, independent of the transport.

:class:`LiveSession` is the live runtime's front end over the session engine
(:class:`~physio_dsl.session.SessionEngine`): it translates protocol messages into engine
calls, and the engine's instructions, questions, feedback, rests and records into protocol
messages and log lines. A transport (stdio, WebSocket, the ROS bridge) hands it each raw
client message with :meth:`receive` (and the sender's role), calls :meth:`tick` a few times
a second (the server times rests and reminders), and sends back the messages they return;
:meth:`opening` is what a client that joins gets. Nothing a client sends can crash it or
end it, except ``quit``: every message it cannot use is answered with one ``error`` naming
the problem, then the prompt the session still waits on.

A set goes: ``instruction`` → ``observation`` (reps counted, or an IMU recording) →
``question`` and ``answer`` when the plan asks after the set → ``feedback`` → (``rest``,
timed, then ``rest_end``) → the next ``instruction``, or ``stop``/``end``. Sets the safety
shield skips are played by the simulated patient at once and announced with one ``rest`` or
``stop``. With ``simulate`` the patient model plays every set, through the same messages,
without waiting.

A live set's log line holds only what happened: what was instructed, counted (and by whom)
and heard (and how), with UTC times; never the patient model's baseline, PE or reward. Each
finished set is appended to the :class:`~physio_dsl.runtime.journal.Journal` before the next
message goes out; every message received is appended to its events file. :meth:`replay`
plays the logged sets of a resumed session through the same code paths with the logged
inputs (so the policy acts, the shield checks and the random streams advance as they did),
and checks that each replayed set equals its logged line (times aside).
"""

from __future__ import annotations

import base64
import binascii
import json
import re
import uuid
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, PhysioError, warn
from ..perception import (
    CounterUnavailable,
    ExertionInterpreter,
    interpret_exertion,
    make_interpreter,
)
from ..perception.pain import PainLevel
from ..schema.borg import BORG_CR10, on_borg_scale
from ..session import MAX_OBSERVED_REPS, SessionEngine, find_patient, find_pattern, wording
from ..session.views import SafetyEvent, SetRecord
from ..sim.records import LATER_LIVE_COLUMNS, LIVE_RECORD, WHEN_COLUMNS
from . import protocol as p
from .clock import Clock, SystemClock, iso
from .journal import (
    Journal,
    JournalError,
    file_sha256,
    open_journal,
    previous_session_pe,
)
from .speech import Speaker, utterances

__all__ = [
    "ROLES",
    "LiveSession",
    "Notices",
    "Pacing",
    "SessionInfo",
    "check_patient_id",
    "open_live_session",
]

Message = dict[str, Any]
ROLES = ("robot", "operator", "viewer")
# A patient id is a code, not a name: letters, digits, "-", "_", "." (e.g. P017).
_PATIENT_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,31}")
_APPLIED_IDS = 10_000  # message ids remembered for duplicate detection


def check_patient_id(text: str) -> str:
    """``text`` as a pseudonymous patient id, or a PhysioError saying what one looks like."""
    if not _PATIENT_ID.fullmatch(text):
        raise PhysioError(
            f"--patient-id {text!r} is not a pseudonymous id: use letters, digits, '-', '_' "
            "or '.', up to 32 (e.g. P017); never a name"
        )
    return text


@dataclass(frozen=True)
class SessionInfo:
    """What ``hello`` says about the session (from the log's header), field for field."""

    session: str
    plan: str
    patient_id: str
    profile: str
    pattern: str | None  # the simulated daily pattern; None for a real patient
    policy: str


@dataclass(frozen=True)
class Pacing:
    """How the server paces a live session.

    ``remind_after``: seconds without the awaited observation or answer before a
    ``reminder`` (None: the set's own expected time, see :meth:`LiveSession.remind_after`);
    a second wait as long sends an ``operator`` prompt. ``min_confidence``: a recognised
    answer below it is asked again. ``asks_before_scale``: after that many unusable
    answers the robot offers the 0-10 scale.
    """

    remind_after: float | None = None
    min_confidence: float = 0.5
    asks_before_scale: int = 2


@dataclass
class _Observed:
    """Who observed the set now waiting for its answer, and from what."""

    counted_by: str
    imu_file: str | None
    rom: float | None = None  # the set's range of motion, degrees (None: none measured)
    rom_source: str | None = None  # robot, operator or imu (None with no rom)


_PAIN_ORDER = {"none": 0, "mentioned": 1, "strong": 2}


@dataclass
class _Reported:
    """How the answer of the set now waiting was heard."""

    confidence: float | None = None
    alternatives: list[dict[str, Any]] = field(default_factory=list)
    via: str | None = None
    pain: PainLevel | None = None  # the pain the words reported, apart from the score
    body_part: str | None = None


@dataclass
class _Rest:
    """A rest the server is timing before the next set."""

    rule: str
    seconds: int
    started_at: str
    ends_mono: float
    ended_at: str | None = None
    ended_by: str | None = None

    def record(self) -> dict[str, Any]:
        """The rest as a log line keeps it (every field but the monotonic deadline)."""
        return {k: v for k, v in asdict(self).items() if k != "ends_mono"}


class _ReplayMismatch(PhysioError):
    pass


class LiveSession:
    """A live session: client messages in, server messages out (see the module doc)."""

    def __init__(
        self,
        engine: SessionEngine,
        info: SessionInfo,
        journal: Journal | None = None,
        *,
        simulate: bool = False,
        count_imu: Callable[[str, str], tuple[int, float | None]] | None = None,
        interpreter: ExertionInterpreter | str = "offline",
        notices: Notices | None = None,
        clock: Clock | None = None,
        pacing: Pacing | None = None,
        motions: dict[str, str] | None = None,
    ) -> None:
        self.engine = engine
        self.info = info
        self.journal = journal
        self.simulate = simulate
        self.clock = clock or SystemClock()
        self.pacing = pacing or Pacing()
        self.motions = motions or {}
        self._count_imu = count_imu or count_imu_set
        self.notify = notices or Notices()
        self._imu_broken: str | None = None  # why the IMU counter cannot count, once found
        if isinstance(interpreter, str):  # its fallbacks are reported by notify()
            interpreter = make_interpreter(interpreter, on_fallback=self.notify)
        self._interpreter = interpreter
        self.started = False
        self.ended = False
        self.paused = False
        self.resumed = False
        self._observed: _Observed | None = None  # who observed the set awaiting its answer
        self._reported = _Reported()
        # The pain heard in each set's answer (set number -> level, body part), for ``hello``
        self._pain: dict[int, tuple[PainLevel | None, str | None]] = {}
        # The range of motion of each set that had one (set number -> degrees, source).
        self._rom: dict[int, tuple[float, str]] = {}
        self._attempt = 0
        self._current: list[Message] = []  # the prompt now waiting (instruction, question...)
        self._replay: deque[dict[str, Any]] | None = None
        self._applied: dict[str, None] = {}  # ids of the messages applied, oldest first
        self._rest: _Rest | None = None  # the rest being timed
        self._last_rest: _Rest | None = None  # the rest before the set now instructed
        self._set_started: str | None = None
        self._waiting_since: float | None = None  # when the awaited prompt went out
        self._reminded = 0  # 1: reminder sent, 2: operator prompted
        self.speaker: Speaker | None = None  # speaks what the robot says (--say)

    # -- where the session is ------------------------------------------------------------

    @property
    def interpreter(self) -> ExertionInterpreter:
        """What reads the patient's answers (after a fallback, the one that took over)."""
        return self._interpreter

    def awaiting(self) -> tuple[p.Awaiting, int | None]:
        """What the session waits for now, and for which set: ``start``, ``observation``,
        ``answer``, ``rest``, ``resume`` or ``nothing`` (it has ended)."""
        if self.ended:
            return "nothing", None
        if not self.started:
            return "start", None
        if self.paused:
            return "resume", None
        if self.simulate:
            return "nothing", None
        if self._rest is not None:
            return "rest", self.engine.set_number
        if self.engine.awaiting == "answer":
            return "answer", self.engine.set_number
        return "observation", self.engine.set_number

    def pending(self) -> list[Message]:
        """The prompt the session waits on, as sent (the pause state while paused)."""
        if self.ended:
            return [self._end()] if self.started else []
        if not self.started:
            return []
        if self.paused:
            return [_dump(p.State(paused=True))]
        return list(self._current)

    @property
    def log_label(self) -> str:
        """The log file, as ``end`` names it."""
        return str(self.journal.log_path) if self.journal is not None else ""

    def hello(self, role: str = "operator") -> Message:
        """The ``hello`` a client in ``role`` gets when it joins."""
        e = self.engine
        history = []
        for rec in e.sets:
            pain, body_part = self._pain.get(rec.outcome.set_number, (None, None))
            history.append(
                p.HistoryEntry(
                    set=rec.outcome.set_number,
                    instructed_reps=rec.outcome.instructed_reps,
                    observed_reps=rec.outcome.observed_reps,
                    reported_pe=rec.outcome.reported_pe,
                    shield=rec.outcome.shield,
                    pain=pain,
                    body_part=body_part,
                    **self._rom_fields(rec.outcome.set_number),
                )
            )
        return _dump(
            p.Hello(
                **asdict(self.info),
                n_sets=e.n_sets,
                expected_minutes=round(e.bundle.plan.expected_seconds() / 60.0, 1),
                next_set=e.set_number,
                started=self.started,
                resumed=self.resumed,
                paused=self.paused,
                simulate=self.simulate,
                role=role,  # type: ignore[arg-type]
                last_pe=e.last_pe,
                history=history,
            )
        )

    def opening(self, role: str = "operator") -> list[Message]:
        """What a client that joins (or joins again) gets: ``hello``, then (once the
        session has started) the pause state and the prompt waiting, or ``end``."""
        out = [self.hello(role)]
        if self.ended:
            out.append(self._end())
        elif self.started:
            if self.paused:
                out.append(_dump(p.State(paused=True)))
            out += self._current
        return out

    # -- messages in ---------------------------------------------------------------------

    def receive(self, raw: str | bytes, role: str = "robot") -> list[Message]:
        """Handle one client message from a client in ``role``; returns the server
        messages to send, in order (an ``error`` and what follows it: to that client only).

        Never raises for anything a client sends: a message that cannot be used gets one
        ``error`` (the session is unchanged) and the prompt still waiting. Only a failure
        to write the log (a full disk) is raised, as
        :class:`~physio_dsl.runtime.journal.JournalError`: the session cannot go on
        without its log.
        """
        try:
            message = p.parse_client_message(raw)
        except p.ProtocolError as exc:
            self._event(role, None, None, "refused", str(exc))
            return self.refuse(str(exc), exc.received)
        kind, mid = message.type, message.id
        if mid is not None and mid in self._applied:
            self._event(role, kind, mid, "duplicate")
            return [_dump(p.Ack(id=mid, duplicate=True)), *self.pending()]
        try:
            out = self._checked(message, role)
        except JournalError:
            raise
        except PhysioError as exc:  # refused: the engine's or this front end's sentence
            self._event(role, kind, mid, "refused", str(exc))
            return self.refuse(str(exc), kind, mid)
        except Exception as exc:  # a bug must not end a session with a patient in the room
            why = f"internal error ({type(exc).__name__}: {exc}); please report it"
            self._event(role, kind, mid, "refused", why)
            return self.refuse(why, kind, mid)
        self._event(role, kind, mid, "applied")
        self._speak(out)
        if mid is not None and kind != "ping":
            self._applied[mid] = None
            if len(self._applied) > _APPLIED_IDS:
                self._applied.pop(next(iter(self._applied)))
        return out

    def refuse(self, why: str, received: str, message_id: str | None = None) -> list[Message]:
        """An ``error`` for a message that cannot be used, then the prompt the session
        still waits on (so a client is never left without a next message)."""
        awaiting, number = self.awaiting()
        error = p.Error(
            error=_clean(why),
            received=_clean(received),
            id=None if message_id is None else _clean(message_id),
            awaiting=awaiting,
            set=number,
        )
        return [_dump(error), *self.pending()]

    def _checked(self, message: p.ClientMessage, role: str) -> list[Message]:
        if role not in ROLES:
            raise PhysioError(f"unknown role {role!r}")
        if isinstance(message, p.Ping):
            return [_dump(p.Pong(id=message.id, at=iso(self.clock.wall())))]
        if role == "viewer":
            raise PhysioError("a viewer only watches: this connection cannot send messages")
        if self.ended and not (isinstance(message, p.Start) and not self.started):
            raise PhysioError("the session has ended; start the server again to resume it")
        awaiting, number = self.awaiting()
        if message.set is not None and number is not None and message.set != number:
            raise PhysioError(
                f"this {message.type} is for set {message.set}, but the session is at set "
                f"{number} (it awaits the {awaiting}); it was not applied"
            )
        return self._dispatch(message, role)

    def _dispatch(self, message: p.ClientMessage, role: str) -> list[Message]:
        if isinstance(message, p.Start):
            if self.started:
                raise PhysioError(f"the session has already started (set {self.engine.set_number})")
            self.started = True
            if self.ended:  # a resumed session whose every set is logged
                return [self._end()]
            return self._run_simulated() if self.simulate else self._advance()
        if not self.started:
            raise PhysioError('the session has not started: send {"type": "start"} first')
        if isinstance(message, p.Quit):
            self.ended = True
            return [self._end()]
        if isinstance(message, p.Pause):
            self.paused = True
            return [_dump(p.State(paused=True))]
        if isinstance(message, p.Resume):
            was = self.paused
            self.paused = False
            if was:
                self._waiting_since, self._reminded = self.clock.mono(), 0
            return [_dump(p.State(paused=False)), *(self._current if was else [])]
        if self.paused:
            raise PhysioError('the session is paused: send {"type": "resume"} first')
        if self.simulate:
            raise PhysioError("the session is simulated: the patient model plays every set")
        if isinstance(message, p.EndRest):
            if self._rest is None:
                raise PhysioError("no rest is being timed now")
            return self._end_rest("operator")
        if self._rest is not None:
            left = max(0, round(self._rest.ends_mono - self.clock.mono()))
            raise PhysioError(
                f"the patient is resting before set {self.engine.set_number} ({left} s "
                'left); the operator can end the rest: {"type": "end_rest"}'
            )
        if isinstance(message, p.Override):
            return self._on_override(message)
        if isinstance(message, p.Observation):
            return self._on_observation(message, role)
        assert isinstance(message, p.Answer)
        return self._on_answer(message)

    def _on_override(self, message: p.Override) -> list[Message]:
        e = self.engine
        if e.awaiting == "answer":
            raise PhysioError(
                f"set {e.set_number} is done and waits for the answer; an override "
                "changes a set before it is done"
            )
        allowed, rule = e.override_check(message.reps)
        if allowed != message.reps and not message.confirm:
            limits = e.limits()
            raise PhysioError(
                f"{message.reps} reps is outside the safety limit {rule or 'of the plan'} "
                f"for set {e.set_number} ({limits.min_reps}-{limits.max_reps} reps, "
                f'it would allow {allowed}); send the override again with "confirm": true '
                "to instruct it anyway"
            )
        e.override(message.reps, confirmed=allowed != message.reps)
        self._current = [self._instruction_message()]
        return list(self._current)

    def _on_observation(self, message: p.Observation, role: str) -> list[Message]:
        e = self.engine
        if e.awaiting == "answer":
            raise PhysioError(
                f"set {e.set_number} waits for the answer to the question; send an answer"
            )
        rom: float | None = None
        if message.imu is not None:
            reps, rom = self._count_recording(message.imu)
            observed = _Observed("imu", message.imu)
        elif message.imu_data is not None:
            path = self._save_upload(message.imu_data)
            reps, rom = self._count_recording(str(path))
            observed = _Observed("imu", str(path))
        else:
            assert message.reps is not None
            reps, observed = message.reps, _Observed(role, None)
        # The ROM the robot sent stands over its recording's.
        if message.rom is not None:
            observed.rom, observed.rom_source = float(message.rom), role
        elif rom is not None:
            observed.rom, observed.rom_source = rom, "imu"
        if not 0 <= reps <= MAX_OBSERVED_REPS:
            raise PhysioError(
                f"the IMU recording counted {reps} reps; a set can count 0 to "
                f"{MAX_OBSERVED_REPS} reps"
            )
        asks = e.observe(reps)
        self._observed = observed
        if asks:
            self._attempt = 1
            self._reported = _Reported()
            self._set_prompt([self._question()])
            return list(self._current)
        self._attempt = 0
        return self._play_live(None, None, None)

    def _save_upload(self, data: str) -> Path:
        """An uploaded recording, decoded and kept in the log folder (``imu/set-NN.csv``)."""
        try:
            raw = base64.b64decode(data, validate=True)
        except (binascii.Error, ValueError):
            raise PhysioError("'imu_data' is not base64 text (the Inertial.csv, encoded)") from None
        folder = (self.journal.folder if self.journal is not None else Path(".")) / "imu"
        path = folder / f"set-{self.engine.set_number:02d}.csv"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            path.write_bytes(raw)
        except OSError as exc:
            raise PhysioError(
                f"cannot keep the uploaded recording: {exc.strerror or exc}"
            ) from None
        return path

    def _count_recording(self, path: str) -> tuple[int, float | None]:
        """(reps counted, range of motion in degrees or None) in the IMU recording at
        ``path``; a counter that cannot run (its scipy missing or broken) is reported once
        and the robot's own count asked for."""
        if self._imu_broken is not None:
            raise PhysioError(self._imu_broken)
        exercise = self.engine.layout()[self.engine.set_number - 1].exercise
        try:
            return self._count_imu(path, exercise)
        except InvalidDocument as exc:
            why = "; ".join(pr.message for pr in exc.problems) or str(exc)
            raise PhysioError(_imu_problem(path, why)) from None
        except CounterUnavailable as exc:
            self._imu_broken = (
                f"the IMU counter cannot run ({exc}): count the reps and send "
                '{"type": "observation", "reps": N}'
            )
            self.notify(self._imu_broken)
            raise PhysioError(self._imu_broken) from None
        except (PhysioError, OSError, ValueError) as exc:
            raise PhysioError(_imu_problem(path, str(exc))) from None

    def _on_answer(self, message: p.Answer) -> list[Message]:
        if self.engine.awaiting != "answer":
            raise PhysioError(
                f"no question is waiting: send the observation of set {self.engine.set_number}"
            )
        earlier = self._reported  # pain said in an answer asked again still counts
        if message.text is not None:
            self._reported = _Reported(
                message.confidence,
                [a.model_dump() for a in message.alternatives or []],
                message.via or "speech",
            )
            text = message.text.strip()
            low = message.confidence is not None and message.confidence < self.pacing.min_confidence
            pe, reading = (None, None) if low or not text else self._read_answer(text)
            self._keep_worse_pain(earlier)
            if pe is None:
                return self._ask_again()
            return self._play_live(pe, text, reading)
        via = message.via or "typed"
        self._reported = _Reported(via=via)
        self._keep_worse_pain(earlier)
        return self._play_live(message.pe, None, "scale" if via == "scale" else "pe")

    def _keep_worse_pain(self, earlier: _Reported) -> None:
        """Keep the pain of an earlier answer to the same question when it was worse ("my
        knee is killing me" asked again, then "a six")."""
        if _PAIN_ORDER.get(earlier.pain or "", -1) > _PAIN_ORDER.get(self._reported.pain or "", -1):
            self._reported.pain, self._reported.body_part = earlier.pain, earlier.body_part

    def _ask_again(self) -> list[Message]:
        """An answer that could not be used: the question again, or after enough of them
        the 0-10 scale to tap."""
        self._attempt += 1
        prompt = [self._question()]
        if self._attempt > self.pacing.asks_before_scale:
            prompt.append(self._scale())
        self._set_prompt(prompt)
        return list(self._current)

    def _read_answer(self, text: str) -> tuple[float | None, str | None]:
        """The score in what the patient said, and what read it: a number 0-10 as said,
        else the exertion interpreter over the transcript and the recogniser's n-best (None
        for an off-topic answer). The pain the words reported goes to ``_heard``."""
        try:
            value = float(text)
        except ValueError:
            value = float("nan")
        if value == value:  # a number
            self._reported.pain = "none"
            return (value, "number") if on_borg_scale(value) else (None, None)
        alternatives = [
            (str(a["text"]), a.get("confidence"))
            for a in self._reported.alternatives
            if str(a.get("text") or "").strip()
        ]
        reading = interpret_exertion(
            text, self._interpreter, alternatives=alternatives, confidence=self._reported.confidence
        )
        self._reported.pain, self._reported.body_part = reading.pain, reading.body_part
        if reading.score is None:
            return None, None
        return float(reading.score), reading.source

    # -- time: rests and reminders -------------------------------------------------------

    def remind_after(self) -> float:
        """Seconds to wait for the set now instructed before a reminder: the declared
        pacing, else three times the set's expected length (reps at the plan's
        rep_seconds), and at least a minute."""
        if self.pacing.remind_after is not None:
            return self.pacing.remind_after
        ins = self.engine.instruction
        reps = ins.instructed_reps if ins is not None else 0
        return float(max(60, 3 * reps * self.engine.bundle.plan.rep_seconds))

    def tick(self) -> list[Message]:
        """What is due now: the end of a timed rest (then the next instruction), or a
        reminder, then an operator prompt, for an observation or answer that did not come.
        Transports call this a few times a second."""
        out = self._due()
        self._speak(out)
        return out

    def _speak(self, messages: list[Message]) -> None:
        if self.speaker is not None:
            for sentence in utterances(messages):
                self.speaker.say(sentence)

    def _due(self) -> list[Message]:
        if self.ended or not self.started or self.paused or self.simulate:
            return []
        now = self.clock.mono()
        if self._rest is not None:
            return self._end_rest("timer") if now >= self._rest.ends_mono else []
        if self._waiting_since is None or self._reminded >= 2:
            return []
        wait = self.remind_after()
        waited = now - self._waiting_since
        if waited < wait * (self._reminded + 1):
            return []
        self._reminded += 1
        awaiting, number = self.awaiting()
        assert awaiting in ("observation", "answer") and number is not None
        seconds = int(waited)
        self._server_event("reminder" if self._reminded == 1 else "operator_prompt", seconds)
        if self._reminded == 1:
            words = (
                wording.SET_REMINDER_WORDS
                if awaiting == "observation"
                else self.engine.question(number, attempt=2)
            )
            return [
                _dump(
                    p.Reminder(
                        set=number, awaiting=awaiting, waited_seconds=seconds, utterance=words
                    )
                )
            ]
        what = "the reps counted" if awaiting == "observation" else "the patient's answer"
        text = f"Set {number} has waited {seconds} s for {what}: enter it, or pause the session."
        return [
            _dump(
                p.OperatorPrompt(set=number, awaiting=awaiting, waited_seconds=seconds, text=text)
            )
        ]

    def _end_rest(self, ended_by: str) -> list[Message]:
        rest = self._rest
        assert rest is not None
        rest.ended_at, rest.ended_by = iso(self.clock.wall()), ended_by
        self._rest, self._last_rest = None, rest
        self._server_event("rest_ended", ended_by=ended_by)
        end = _dump(p.RestEnd(set=self.engine.set_number, ended_by=ended_by, at=rest.ended_at))  # type: ignore[arg-type]
        return [end, *self._instruct()]

    def _set_prompt(self, prompt: list[Message]) -> None:
        self._current = prompt
        self._waiting_since, self._reminded = self.clock.mono(), 0

    # -- playing sets --------------------------------------------------------------------

    def _play_live(
        self,
        pe: float | None,
        answer: str | None,
        reading: str | None,
        replayed: dict[str, Any] | None = None,
    ) -> list[Message]:
        observed = self._observed
        assert observed is not None
        reported = self._reported if pe is not None else _Reported()
        # The pain heard goes into the set step: the plan's stop_if_pain acts on it there.
        record = self.engine.answer(pe, answer, reported.pain, observed.rom)
        self._observed = None  # only once the set is done
        self._log_live(record, observed, reading if pe is not None else None, replayed)
        if reported.pain is not None:
            self._pain[record.outcome.set_number] = (reported.pain, reported.body_part)
        if observed.rom is not None and observed.rom_source is not None:
            self._rom[record.outcome.set_number] = (observed.rom, observed.rom_source)
        return [self._feedback(record, reported.pain, reported.body_part), *self._advance()]

    def _play_model(self, replayed: dict[str, Any] | None = None) -> SetRecord:
        record = self.engine.play_model()
        self._log_model(record, replayed)
        return record

    def _run_simulated(self) -> list[Message]:
        """Every remaining set played by the patient model, with the messages of each."""
        out = self._advance()
        while not self.ended:
            out += self._simulated_set()
            out += self._advance()
        return out

    def _simulated_set(self, replayed: dict[str, Any] | None = None) -> list[Message]:
        record = self._play_model(replayed)
        out = []
        if record.outcome.pe_asked:
            out.append(self._question(set_number=record.outcome.set_number, attempt=1))
        pain, body_part = self._model_pain(record)
        if pain is not None:
            self._pain[record.outcome.set_number] = (pain, body_part)
        if record.outcome.rom is not None:
            self._rom[record.outcome.set_number] = (record.outcome.rom, "model")
        return [*out, self._feedback(record, pain, body_part)]

    def _rom_fields(self, set_number: int) -> dict[str, Any]:
        """The ``rom`` and ``rom_source`` of a finished set, as feedback and hello give them."""
        rom, source = self._rom.get(set_number, (None, None))
        return {"rom": rom, "rom_source": source}

    def _model_pain(self, record: SetRecord) -> tuple[PainLevel | None, str | None]:
        """The pain the simulated patient reported in a set's answer, and where."""
        pain = record.outcome.pain
        if pain not in ("none", "mentioned", "strong"):
            return None, None
        rates = self.engine.patient.pain
        hurts = pain != "none" and rates is not None
        return pain, (rates.body_part if hurts and rates is not None else None)  # type: ignore[return-value]

    def _advance(self) -> list[Message]:
        """Skipped sets, then what comes next: ``rest``/``stop``, the instruction or ``end``."""
        limit = None if self._replay is None else len(self._replay)
        ahead = self.engine.advance(limit)
        for record in ahead.skipped:
            self._log_model(record, self._replay[0] if self._replay else None)
        out: list[Message] = []
        if ahead.skipped:
            numbers = [r.outcome.set_number for r in ahead.skipped]
            out.append(self._skip_message(ahead.event, numbers))
        self._last_rest = None
        if self.engine.done or ahead.stopped:
            self.ended = True
            self._current = []
            return [*out, self._end()]
        if ahead.instruction is None:
            return out  # a replay reached the end of its log: the live session goes on here
        if ahead.rest is not None and self._replay is None:
            return out + self._start_rest(ahead.rest)
        return out + self._instruct()

    def _start_rest(self, event: SafetyEvent) -> list[Message]:
        """A rest before the next set: timed by the server (not waited when simulated)."""
        wall, mono = self.clock.wall(), self.clock.mono()
        rest = _Rest(event.rule, event.seconds, iso(wall), mono + event.seconds)
        message = self._rest_message(event, [], rest)
        if self.simulate or event.seconds <= 0:
            rest.ended_at, rest.ended_by = rest.started_at, "simulated"
            self._last_rest = rest
            end = p.RestEnd(set=self.engine.set_number, ended_by="simulated", at=rest.ended_at)
            return [message, _dump(end), *self._instruct()]
        self._rest = rest
        self._server_event("rest_started", event.seconds)
        self._set_prompt([message])
        return [message]

    def _instruct(self) -> list[Message]:
        self._set_started = iso(self.clock.wall())
        self._set_prompt([self._instruction_message()])
        return list(self._current)

    # -- replay --------------------------------------------------------------------------

    def replay(self, records: Iterable[dict[str, Any]]) -> None:
        """Play the logged sets again with their logged inputs (a resumed session).

        Raises:
            PhysioError: when a replayed set differs from its logged line (the plan, the
                profile, the policy or the code changed since).
        """
        queue = deque(records)
        if not queue:
            return
        self.resumed = True
        self._replay = queue
        e = self.engine
        try:
            self._advance()
            while queue and not self.ended:
                logged = queue[0]
                if logged.get("counted_by") == "model":
                    self._simulated_set(logged)
                    self._advance()
                    continue
                if logged.get("override") is not None:
                    e.override(int(logged["override"]), bool(logged.get("confirmed")))
                e.observe(int(logged["observed_reps"]))
                self._observed = _Observed(
                    str(logged["counted_by"]),
                    logged.get("imu_file"),
                    logged.get("rom"),
                    logged.get("rom_source"),
                )
                self._attempt = int(logged.get("attempts") or 0)
                self._reported = _Reported(
                    logged.get("confidence"),
                    list(logged.get("alternatives") or []),
                    None,
                    logged.get("pain"),
                    logged.get("body_part"),
                )
                self._play_live(
                    logged.get("reported_pe"), logged.get("answer"), logged.get("reading"), logged
                )
            if queue:
                raise _ReplayMismatch(
                    f"the log has {len(queue)} set(s) after the session's last one"
                )
        except (KeyError, TypeError, ValueError) as exc:
            raise PhysioError(
                f"the log cannot be replayed: set {e.set_number} has no usable {exc}"
            ) from None
        finally:
            self._replay = None
        # ``start`` goes on from here as in a new session (a session that had ended, every
        # set logged or stopped by a rule, stays ended).
        self._current = []

    # -- the log -------------------------------------------------------------------------

    def _when(self, replayed: dict[str, Any] | None) -> dict[str, Any]:
        if replayed is not None:  # what the log says about time is kept as it is
            return {k: replayed.get(k) for k in WHEN_COLUMNS}
        rest = self._last_rest.record() if self._last_rest is not None else None
        return {"started_at": self._set_started, "ended_at": iso(self.clock.wall()), "rest": rest}

    def _log_live(
        self,
        record: SetRecord,
        observed: _Observed,
        reading: str | None,
        replayed: dict[str, Any] | None,
    ) -> None:
        """A live set's line: only what was instructed, counted and heard, and when."""
        if self.simulate:  # an operator's set in a simulated session still reads as one
            self._log_model(record, replayed, observed=observed, reading=reading)
            return
        base = next(self.engine.records([record]))
        instruction = record.instruction
        overridden = instruction.source == "wizard"
        values = {
            **{c.name: base.get(c.name) for c in LIVE_RECORD if c.name in base},
            "patient_id": self.info.patient_id,
            "override": instruction.requested_reps if overridden else None,
            "confirmed": instruction.shield == "confirmed_override",
            "counted_by": observed.counted_by,
            "imu_file": observed.imu_file,
            "reading": reading,
            "confidence": self._reported.confidence if reading is not None else None,
            "alternatives": list(self._reported.alternatives) if reading is not None else [],
            "attempts": self._attempt,
            "pain": self._reported.pain if reading is not None else None,
            "body_part": self._reported.body_part if reading is not None else None,
            "rom": observed.rom,
            "rom_source": observed.rom_source,
            **self._when(replayed),
        }
        row = {c.name: values.get(c.name) for c in LIVE_RECORD}
        if self.engine.model.explore > 0.0:  # what off-policy evaluation reads (docs/ope.md)
            row["propensity"] = None if overridden else record.outcome.propensity
        self._write(row, record, replayed)

    def _log_model(
        self,
        record: SetRecord,
        replayed: dict[str, Any] | None,
        observed: _Observed | None = None,
        reading: str | None = None,
    ) -> None:
        """A simulated (or skipped) set's line: the ``physio sim`` record and the session's
        own columns."""
        row = next(self.engine.records([record]))
        heard = record.outcome.reported_pe
        pain, body_part = self._model_pain(record) if observed is None else (None, None)
        if observed is not None and reading is not None:
            pain, body_part = self._reported.pain, self._reported.body_part
        # A ROM the robot or operator sent stands; otherwise the patient model's.
        rom, rom_source = record.outcome.rom, None if record.outcome.rom is None else "model"
        if observed is not None and observed.rom is not None:
            rom, rom_source = observed.rom, observed.rom_source
        row.update(
            {
                "patient_id": self.info.patient_id,
                "override": None,
                "confirmed": False,
                "counted_by": observed.counted_by if observed else "model",
                "imu_file": observed.imu_file if observed else None,
                "reading": reading if observed else ("model" if heard is not None else None),
                "confidence": None,
                "alternatives": [],
                "attempts": 1 if record.outcome.pe_asked else 0,
                "pain": pain,
                "body_part": body_part,
                "rom": rom,
                "rom_source": rom_source,
                **self._when(replayed),
            }
        )
        self._write(row, record, replayed)

    def _write(
        self, row: dict[str, Any], record: SetRecord, replayed: dict[str, Any] | None
    ) -> None:
        """Append the finished set (on a replay: check it against its logged line)."""
        if self._replay is not None:
            row["notes"] = list((replayed or {}).get("notes") or [])
            logged = {**dict.fromkeys(LATER_LIVE_COLUMNS), **self._replay.popleft()}
            if logged != row:
                raise _ReplayMismatch(_mismatch(record.outcome.set_number, logged, row))
            return
        row["notes"] = self.notify.take()
        if self.journal is not None:
            self.journal.append(row)

    def _event(
        self, role: str, kind: str | None, mid: str | None, outcome: str, why: str | None = None
    ) -> None:
        if self.journal is None or self._replay is not None:
            return
        awaiting, number = self.awaiting()
        event: dict[str, Any] = {
            "at": iso(self.clock.wall()),
            "role": role,
            "type": kind,
            "id": mid,
            "outcome": outcome,
            "awaiting": awaiting,
            "set": number,
        }
        if why is not None:
            event["error"] = why
        self.journal.event(event)

    def _server_event(self, kind: str, seconds: int | None = None, **extra: Any) -> None:
        if self.journal is None or self._replay is not None:
            return
        event = {"at": iso(self.clock.wall()), "server": kind, "set": self.engine.set_number}
        if seconds is not None:
            event["seconds"] = seconds
        self.journal.event({**event, **extra})

    # -- server messages -----------------------------------------------------------------

    def _instruction_message(self) -> Message:
        e = self.engine
        ins = e.instruction
        assert ins is not None
        limits = e.limits()
        animation = f"{ins.animation}-{ins.mode}-{ins.side}"
        return _dump(
            p.Instruction(
                set=ins.set_number,
                n_sets=ins.n_sets,
                phase=ins.phase,
                block=ins.block,
                set_in_block=ins.set_in_block,
                exercise=ins.exercise,
                mode=ins.mode,
                goal_reps=ins.goal_reps,
                requested_reps=ins.requested_reps,
                instructed_reps=ins.instructed_reps,
                shield=ins.shield,
                source="override" if ins.source == "wizard" else "policy",
                utterance=ins.spoken,
                caption=ins.caption,
                animation=animation,
                motion=self.motions.get(animation),
                demonstration=ins.demonstration,
                robot_action=ins.action_string,
                side=ins.side,  # type: ignore[arg-type]
                sensors=ins.sensors,
                limits=p.Limits(min_reps=limits.min_reps, max_reps=limits.max_reps),
                started_at=self._set_started or iso(self.clock.wall()),
                remind_after=None if self.simulate else int(self.remind_after()),
            )
        )

    def _question(self, set_number: int | None = None, attempt: int | None = None) -> Message:
        number = self.engine.set_number if set_number is None else set_number
        attempt = self._attempt if attempt is None else attempt
        text = self.engine.question(number, attempt)
        return _dump(p.Question(set=number, text=text, attempt=attempt))

    def _scale(self) -> Message:
        return _dump(
            p.Scale(
                set=self.engine.set_number,
                text=wording.SCALE_WORDS,
                labels={f"{score:g}": words for score, words in BORG_CR10},
            )
        )

    def _feedback(
        self, record: SetRecord, pain: PainLevel | None = None, body_part: str | None = None
    ) -> Message:
        o = record.outcome
        return _dump(
            p.Feedback(
                set=o.set_number,
                instructed_reps=o.instructed_reps,
                observed_reps=o.observed_reps,
                reported_pe=o.reported_pe if o.pe_asked else None,
                reward=o.reward if self.simulate else None,
                shield=o.shield,
                utterance=self.engine.feedback(record),
                pain=pain,
                body_part=body_part,
                **self._rom_fields(o.set_number),
            )
        )

    def _skip_message(self, event: SafetyEvent | None, skipped: list[int]) -> Message:
        if event is not None and event.kind == "stop":
            return _dump(p.Stop(set=skipped[0], rule=event.rule, utterance=event.utterance))
        now = iso(self.clock.wall())
        rest = _Rest(event.rule if event else "safety", 0, now, self.clock.mono())
        return self._rest_message(event, skipped, rest)

    def _rest_message(self, event: SafetyEvent | None, skipped: list[int], rest: _Rest) -> Message:
        # A skipped set always comes with its rule's event; "safety" only if it did not.
        seconds = event.seconds if event is not None else 0
        ends = self.clock.wall().timestamp() + (rest.ends_mono - self.clock.mono())
        return _dump(
            p.Rest(
                set=self.engine.set_number,
                rule=event.rule if event is not None else "safety",
                seconds=seconds,
                utterance=event.utterance if event is not None else wording.DEFAULT_REST_WORDS,
                skipped_sets=skipped,
                started_at=rest.started_at,
                ends_at=iso(datetime.fromtimestamp(ends, UTC)),
            )
        )

    def _end(self) -> Message:
        e = self.engine
        played = [rec for rec in e.sets if not rec.outcome.skipped]
        return _dump(
            p.End(
                sets_done=len(played),
                sets_skipped=len(e.sets) - len(played),
                total_reward=e.total_reward if self.simulate else None,
                shield_activations=sum(1 for rec in e.sets if rec.outcome.shield is not None),
                log=self.log_label,
            )
        )


class Notices:
    """Reports of fallbacks (a perception backend that broke): each said at once, and kept
    until the log line of the set being played takes it."""

    def __init__(self, say: Callable[[str], None] | None = None) -> None:
        self._say = say or warn
        self._pending: list[str] = []

    def __call__(self, message: str) -> None:
        self._say(message)
        self._pending.append(message)

    def take(self) -> list[str]:
        """The reports not yet logged (and forget them)."""
        taken, self._pending = self._pending, []
        return taken


def _dump(model: p.BaseModel) -> Message:
    return model.model_dump(mode="json")


def _clean(text: str) -> str:
    """``text`` as valid Unicode (a client's lone surrogates replaced): it is echoed back."""
    return text.encode("utf-8", "replace").decode("utf-8")


def _mismatch(number: int, logged: dict[str, Any], row: dict[str, Any]) -> str:
    keys = [
        k
        for k in {**logged, **row}
        if k not in WHEN_COLUMNS and logged.get(k, "<missing>") != row.get(k, "<missing>")
    ]
    shown = ", ".join(
        f"{k}: {json.dumps(logged.get(k))} in the log, {json.dumps(row.get(k))} now"
        for k in keys[:4]
    )
    return (
        f"the log does not replay: set {number} differs ({shown}). Was the plan, the profile, "
        "the policy or physio changed since the session was logged?"
    )


def _imu_problem(path: str, why: str) -> str:
    return f"cannot count reps from the IMU file {path}: {why}"


def count_imu_set(path: str, exercise: str) -> tuple[int, float | None]:
    """(reps, range of motion) of ``exercise`` in the recording at ``path``, from the
    perception package: the reps counted and the mean range of its whole repetitions in
    degrees (None when none was measured)."""
    from ..perception import count_reps, load_recording

    recording = load_recording(path)  # a bad file is the robot's to fix: not a fallback
    try:
        counted = count_reps(recording, exercise)
        mean = None if counted.rom is None else float(counted.rom.range_mean_deg)
        rom = mean if mean is not None and 0.0 <= mean <= 360.0 else None  # NaN: none
        return int(counted.reps), rom
    except (PhysioError, OSError, ValueError):  # CounterUnavailable included
        raise
    except Exception as exc:  # scipy (or the counter) broken: the counter is down
        raise CounterUnavailable(f"{type(exc).__name__}: {exc}") from None


def open_live_session(
    plan: Path | str,
    patient_id: str,
    profile: str | None,
    policy: str,
    log: Path | str,
    seed: int | None = None,
    simulate: bool = False,
    pattern: str | None = None,
    last_pe: float | None = None,
    after: Path | str | None = None,
    interpreter: str = "offline",
    say: Callable[[str], None] | None = None,
    clock: Clock | None = None,
    pacing: Pacing | None = None,
    motions: dict[str, str] | None = None,
    explore: float | None = None,
) -> LiveSession:
    """The session of a ``physio serve`` command, resumed from ``log`` when it holds one.

    ``patient_id`` is the patient's pseudonymous id, ``profile`` the tolerance profile the
    policy assumes (a cohort id or a patient file; default the plan's first). ``pattern`` is
    the daily pattern the simulated patient follows: ``simulate`` only (a real patient has
    none). A new log folder gets its header; an existing one is checked against the command
    and its sets replayed (a torn last line is cut off only once the rest replays cleanly).
    ``interpreter`` names the exertion interpreter; a backend of it that breaks falls back
    to the next, reported through ``say`` (default: stderr) and in the log. ``last_pe`` is
    the mean PE heard in the patient's previous session, or ``after`` the log folder of that
    session to take it from; the header records it. ``explore`` (epsilon) replaces the
    plan's exploration; the header records it and each set its action's probability.

    Raises:
        PhysioError: an unusable plan, profile, pattern, patient id or policy; a pattern
            without ``simulate``; a log folder holding another session, or one whose sets
            do not replay (the folder is untouched); an ``after`` folder that is not the
            patient's session log.
    """
    from .. import __version__
    from ..loader import load_plan

    check_patient_id(patient_id)
    if pattern is not None and not simulate:
        raise PhysioError(
            "--pattern is for --simulate: a real patient has no hidden daily pattern (give "
            "--profile for the tolerance the policy assumes)"
        )
    notices = Notices(say)
    reader = make_interpreter(interpreter, on_fallback=notices)  # before the log is touched
    bundle = load_plan(plan)
    chosen_profile = find_patient(bundle, profile)
    # A live session's model needs a pattern to be compiled; nothing of it is used or logged.
    chosen_pattern = find_pattern(bundle, pattern)
    run_seed = int(bundle.plan.evaluate.seed) if seed is None else int(seed)
    if after is not None:
        if last_pe is not None:
            raise PhysioError("give the last session's PE once: --last-pe X or --after LOG")
        if Path(after).resolve() == Path(log).resolve():
            raise PhysioError(f"--after {after} is this session's own log (--log)")
        last_pe = previous_session_pe(after, patient_id)
    header: dict[str, Any] = {
        "plan": str(plan),
        "plan_sha256": file_sha256(plan),
        "patient_id": patient_id,
        "profile": chosen_profile.id,
        "tolerance": chosen_profile.tolerance,
        "policy": str(policy),
        "seed": run_seed,
        "simulate": bool(simulate),
        "interpreter": interpreter,
    }
    if simulate:
        header["pattern"] = chosen_pattern.id
    if last_pe is not None:
        header["last_pe"] = float(last_pe)
    if explore is not None:
        header["explore"] = float(explore)
    journal = open_journal(log, header)
    engine = SessionEngine(
        bundle,
        chosen_profile,
        chosen_pattern,
        policy=policy,
        seed=run_seed,
        last_pe=last_pe,
        explore=explore,
    )
    if not journal.resumed:
        journal.header["session"] = uuid.uuid4().hex[:12]
        journal.header["created"] = iso((clock or SystemClock()).wall())
        journal.header["physio"] = __version__
    info = SessionInfo(
        session=str(journal.header.get("session", "")),
        plan=str(plan),
        patient_id=patient_id,
        profile=chosen_profile.id,
        pattern=chosen_pattern.id if simulate else None,
        policy=engine.policy.name,
    )
    session = LiveSession(
        engine,
        info,
        journal,
        simulate=simulate,
        interpreter=reader,
        notices=notices,
        clock=clock,
        pacing=pacing,
        motions=motions,
    )
    session.replay(journal.records)
    journal.commit()
    return session
