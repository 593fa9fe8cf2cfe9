"""One live session driven by protocol messages, independent of the transport.

:class:`LiveSession` wraps a :class:`~physio_dsl.walkthrough.runner.SessionRunner`. A
transport (stdio, WebSocket) hands it each raw client message with :meth:`receive` and
sends back the server messages it returns; :meth:`opening` is what a client that joins
gets. Nothing a client sends can crash it or end it, except ``quit``: every message it
cannot use is answered with one ``error`` naming the problem.

A set goes: ``instruction`` → ``observation`` (reps counted, or an IMU recording) →
``question`` and ``answer`` when the plan asks after the set → ``feedback`` → the next
``instruction`` (or ``rest``/``stop``/``end``). Sets the safety shield skips are played by
the simulated patient at once and announced with one ``rest`` or ``stop``. With
``simulate`` the patient model plays every set (``runner.step()``), through the same
messages, without waiting for observations.

Each finished set is appended to the :class:`~physio_dsl.runtime.journal.Journal` before
the next message goes out. :meth:`replay` plays the logged sets of a resumed session
through the same code paths with the logged inputs (so the policy acts, the shield checks
and the random streams advance as they did), and checks that each replayed set equals its
logged line.
"""

from __future__ import annotations

import json
import time
import uuid
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, PhysioError
from ..perception import (
    CounterUnavailable,
    ExertionInterpreter,
    interpret_exertion,
    make_interpreter,
)
from ..perception.fallback import warn_on_stderr
from ..walkthrough.media import QUESTIONS, borg_label, stable_pick
from ..walkthrough.presentation import set_instruction
from ..walkthrough.runner import SessionRunner, SetRecord
from ..walkthrough.views import SafetyEvent
from . import protocol as p
from .journal import Journal, JournalError, file_sha256, open_journal, previous_session_pe

__all__ = [
    "EXTRA_COLUMNS",
    "LiveSession",
    "Notices",
    "SessionInfo",
    "open_live_session",
]

# What the live log adds to each runner record (the runner's: physio sim columns plus
# seed, source, question, answer).
EXTRA_COLUMNS = (
    "counted_by",  # reps (a count was sent), imu (counted from a recording), model (simulated)
    "counted_reps",  # the reps the robot counted (null for a simulated set)
    "imu_file",  # the recording counted (null unless counted_by is imu)
    "heard_pe",  # the score heard from the answer (null when not asked or simulated)
    "reading",  # what gave heard_pe: number, pe (a score sent), rules, embed, llm; null: none
    "notes",  # what fell back while the set was played (a broken backend), in words
    "override",  # reps the operator set for the set (null: the policy's)
    "confirmed",  # the override was outside the safety limits and confirmed
)

Message = dict[str, Any]
# The most reps SessionRunner.step_live takes as counted (as the protocol allows).
COUNTED_MAX = 200


@dataclass(frozen=True)
class SessionInfo:
    """What ``hello`` says about the session (from the log's header)."""

    session: str
    plan: str
    patient: str
    pattern: str
    policy: str


@dataclass
class _Observed:
    """The set waiting for its answer: what the robot counted, and any override."""

    counted: int
    counted_by: str
    imu_file: str | None
    override: int | None
    confirmed: bool


class _ReplayMismatch(PhysioError):
    pass


class LiveSession:
    """A live session: client messages in, server messages out (see the module doc)."""

    def __init__(
        self,
        runner: SessionRunner,
        info: SessionInfo,
        journal: Journal | None = None,
        *,
        simulate: bool = False,
        count_imu: Callable[[str, str], int] | None = None,
        interpreter: ExertionInterpreter | str = "offline",
        notices: Notices | None = None,
    ) -> None:
        self.runner = runner
        self.info = info
        self.journal = journal
        self.simulate = simulate
        self._count_imu = count_imu or count_imu_reps
        self.notify = notices or Notices()
        self._imu_broken: str | None = None  # why the IMU counter cannot count, once found
        if isinstance(interpreter, str):  # its fallbacks are reported by notify()
            interpreter = make_interpreter(interpreter, on_fallback=self.notify)
        self._interpreter = interpreter
        self.started = False
        self.ended = False
        self.paused = False
        self.resumed = False
        self._override: tuple[int, bool] | None = None  # (reps, confirmed) for this set
        self._observed: _Observed | None = None  # set done, waiting for the answer
        self._attempt = 0
        self._current: list[Message] = []  # the instruction or question now waiting
        self._replay: deque[dict[str, Any]] | None = None

    # -- where the session is ------------------------------------------------------------

    @property
    def interpreter(self) -> ExertionInterpreter:
        """What reads the patient's answers (after a fallback, the one that took over)."""
        return self._interpreter

    def awaiting(self) -> tuple[p.Awaiting, int | None]:
        """What the session waits for now, and for which set: ``start``, ``observation``,
        ``answer``, ``resume`` or ``nothing`` (it has ended)."""
        if self.ended:
            return "nothing", None
        if not self.started:
            return "start", None
        if self.paused:
            return "resume", None
        if self.simulate:
            return "nothing", None
        if self._observed is not None:
            return "answer", self.runner.set_number
        return "observation", self.runner.set_number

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

    def hello(self) -> Message:
        """The ``hello`` message for the session as it is now."""
        r = self.runner
        history = [
            p.HistoryEntry(
                set=rec.outcome.set_number,
                instructed_reps=rec.outcome.instructed_reps,
                achieved_reps=rec.outcome.achieved_reps,
                pe_score=rec.outcome.pe_score,
                shield=_shield_of(rec),
            )
            for rec in r.sets
        ]
        return _dump(
            p.Hello(
                session=self.info.session,
                plan=self.info.plan,
                patient=self.info.patient,
                pattern=self.info.pattern,
                policy=self.info.policy,
                n_sets=r.n_sets,
                expected_minutes=round(r.bundle.plan.expected_seconds() / 60.0, 1),
                next_set=r.set_number,
                resumed=self.resumed,
                paused=self.paused,
                simulate=self.simulate,
                last_pe=r.last_pe,
                history=history,
            )
        )

    def opening(self) -> list[Message]:
        """What a client that joins gets: ``hello``, then (once the session has started)
        the pause state and the instruction or question waiting, or ``end``."""
        out = [self.hello()]
        if self.ended:
            out.append(self._end())
        elif self.started:
            if self.paused:
                out.append(_dump(p.State(paused=True)))
            out += self._current
        return out

    # -- messages in ---------------------------------------------------------------------

    def receive(self, raw: str | bytes) -> list[Message]:
        """Handle one client message; returns the server messages to send, in order.

        Never raises for anything a client sends: a message that cannot be used gets one
        ``error`` (the session is unchanged). Only a failure to write the log (a full
        disk) is raised, as :class:`~physio_dsl.runtime.journal.JournalError`: the session
        cannot go on without its log.
        """
        try:
            message = p.parse_client_message(raw)
        except p.ProtocolError as exc:
            return self.refuse(str(exc), exc.received)
        kind = message.type
        if self.ended and not (isinstance(message, p.Start) and not self.started):
            return self.refuse("the session has ended; start the server again to resume it", kind)
        try:
            return self._dispatch(message)
        except _Refused as exc:
            return self.refuse(str(exc), kind)
        except JournalError:
            raise
        except PhysioError as exc:  # the runner refused the set (e.g. reps out of its range)
            return self.refuse(str(exc), kind)
        except Exception as exc:  # a bug must not end a session with a patient in the room
            why = f"internal error ({type(exc).__name__}: {exc}); please report it"
            return self.refuse(why, kind)

    def refuse(self, why: str, received: str) -> list[Message]:
        """An ``error`` for a message that cannot be used, then the prompt the session
        still waits on (so a client is never left without a next message)."""
        awaiting, number = self.awaiting()
        error = p.Error(error=_clean(why), received=_clean(received), awaiting=awaiting, set=number)
        return [_dump(error), *self.pending()]

    def _dispatch(self, message: p.ClientMessage) -> list[Message]:
        if isinstance(message, p.Start):
            if self.started:
                raise _Refused(f"the session has already started (set {self.runner.set_number})")
            self.started = True
            if self.ended:  # a resumed session whose every set is logged
                return [self.hello(), self._end()]
            out = [self.hello()]
            return out + (self._run_simulated() if self.simulate else self._advance())
        if not self.started:
            raise _Refused('the session has not started: send {"type": "start"} first')
        if isinstance(message, p.Quit):
            self.ended = True
            return [self._end()]
        if isinstance(message, p.Pause):
            self.paused = True
            return [_dump(p.State(paused=True))]
        if isinstance(message, p.Resume):
            was = self.paused
            self.paused = False
            return [_dump(p.State(paused=False)), *(self._current if was else [])]
        if self.paused:
            raise _Refused('the session is paused: send {"type": "resume"} first')
        if self.simulate:
            raise _Refused("the session is simulated: the patient model plays every set")
        if isinstance(message, p.Override):
            return self._on_override(message)
        if isinstance(message, p.Observation):
            return self._on_observation(message)
        assert isinstance(message, p.Answer)
        return self._on_answer(message)

    def _on_override(self, message: p.Override) -> list[Message]:
        if self._observed is not None:
            raise _Refused(
                f"set {self.runner.set_number} is done and waits for the answer; an override "
                "changes a set before it is done"
            )
        allowed, rule = self._override_check(message.reps)
        if allowed != message.reps and not message.confirm:
            limits = self._limits()
            raise _Refused(
                f"{message.reps} reps is outside the safety limit {rule or 'of the plan'} "
                f"for set {self.runner.set_number} ({limits.min_reps}-{limits.max_reps} reps, "
                f'it would allow {allowed}); send the override again with "confirm": true '
                "to instruct it anyway"
            )
        confirmed = allowed != message.reps
        self._override = (message.reps, confirmed)
        self._current = [self._instruction_message()]
        return list(self._current)

    def _on_observation(self, message: p.Observation) -> list[Message]:
        if self._observed is not None:
            raise _Refused(
                f"set {self.runner.set_number} waits for the answer to the question; send an answer"
            )
        if message.imu is not None:
            counted = self._count_recording(message.imu)
            counted_by, imu = "imu", message.imu
        else:
            assert message.reps is not None
            counted, counted_by, imu = message.reps, "reps", None
        if not 0 <= counted <= COUNTED_MAX:
            source = f"the IMU file {imu} counted" if imu else "the observation has"
            raise _Refused(
                f"{source} {counted} reps; a set can count 0 to {COUNTED_MAX} reps in this "
                "session runner"
            )
        reps, confirmed = self._override or (None, False)
        observed = _Observed(counted, counted_by, imu, reps, confirmed)
        if self._asks_pe():
            self._observed = observed
            self._attempt = 1
            self._current = [self._question()]
            return list(self._current)
        return self._play_live(observed, None, None, None)

    def _count_recording(self, path: str) -> int:
        """Reps counted in the IMU recording at ``path``; a counter that cannot run (its
        scipy missing or broken) is reported once and the robot's own count asked for."""
        if self._imu_broken is not None:
            raise _Refused(self._imu_broken)
        exercise = self.runner.layout()[self.runner.set_number - 1].exercise
        try:
            return self._count_imu(path, exercise)
        except InvalidDocument as exc:
            why = "; ".join(pr.message for pr in exc.problems) or str(exc)
            raise _Refused(_imu_problem(path, why)) from None
        except CounterUnavailable as exc:
            self._imu_broken = (
                f"the IMU counter cannot run ({exc}): count the reps and send "
                '{"type": "observation", "reps": N}'
            )
            self.notify(self._imu_broken)
            raise _Refused(self._imu_broken) from None
        except (PhysioError, OSError, ValueError) as exc:
            raise _Refused(_imu_problem(path, str(exc))) from None

    def _on_answer(self, message: p.Answer) -> list[Message]:
        observed = self._observed
        if observed is None:
            raise _Refused(
                f"no question is waiting: send the observation of set {self.runner.set_number}"
            )
        if message.text is not None:
            text = message.text.strip()
            pe, reading = self._read_answer(text) if text else (None, None)
            if pe is None:
                self._attempt += 1
                self._current = [self._question()]
                return list(self._current)
            answer: str | None = text
        else:
            pe, answer, reading = message.pe, None, "pe"
        return self._play_live(observed, pe, answer, reading)

    def _read_answer(self, text: str) -> tuple[float | None, str | None]:
        """The score in what the patient said, and what read it: a number 0-10 as said,
        else the exertion interpreter (None for an off-topic answer)."""
        try:
            value = float(text)
        except ValueError:
            value = float("nan")
        if value == value:  # a number
            return (value, "number") if 0.0 <= value <= 10.0 else (None, None)
        reading = interpret_exertion(text, self._interpreter)
        if reading.score is None:
            return None, None
        return float(reading.score), reading.source

    # -- playing sets --------------------------------------------------------------------

    def _play_live(
        self,
        obs: _Observed,
        pe: float | None,
        answer: str | None,
        reading: str | None,
        notes: list[str] | None = None,
    ) -> list[Message]:
        r = self.runner
        record = _step_live(r, obs.counted, pe, answer, obs.override, obs.confirmed)
        self._override = self._observed = None  # only once the set is done
        self._log_set(
            record,
            notes,
            counted_by=obs.counted_by,
            counted_reps=obs.counted,
            imu_file=obs.imu_file,
            heard_pe=pe,
            reading=reading if pe is not None else None,
            override=obs.override,
            confirmed=obs.confirmed,
        )
        return [self._feedback(record), *self._advance()]

    def _play_model(self, notes: list[str] | None = None) -> SetRecord:
        record = self.runner.step()
        self._log_set(record, notes, counted_by="model")
        return record

    def _run_simulated(self) -> list[Message]:
        """Every remaining set played by the patient model, with the messages of each."""
        out = self._advance()
        while not self.ended:
            out += self._simulated_set()
            out += self._advance()
        return out

    def _simulated_set(self, notes: list[str] | None = None) -> list[Message]:
        record = self._play_model(notes)
        out = []
        if record.outcome.pe_asked:
            out.append(self._question(set_number=record.outcome.set_number, attempt=1))
        return [*out, self._feedback(record)]

    def _advance(self) -> list[Message]:
        """Skipped sets, then what comes next: ``rest``/``stop``, the instruction or ``end``."""
        r = self.runner
        out: list[Message] = []
        skipped: list[int] = []
        event = None
        while not r.done:
            if self._replay is not None and not self._replay:
                return out  # the log ends here: the live session goes on from this set
            next_event = _safety_event(r)
            instruction = r.instruction
            assert instruction is not None
            if instruction.instructed_reps != 0:
                break
            event = next_event or event
            skipped.append(self._play_model().outcome.set_number)
        stop = False
        if skipped:
            out.append(self._skip_message(event, skipped))
            stop = out[-1]["type"] == "stop"
        if r.done or stop:
            self.ended = True
            self._current = []
            return [*out, self._end()]
        event = _safety_event(r)
        if not skipped:
            # A safety rest (already as long as the plan's) or the rest the plan schedules.
            rest = event if event is not None and event.kind == "rest" else r.planned_rest()
            if rest is not None:
                out.append(self._rest(rest, []))
        self._current = [self._instruction_message()]
        return out + self._current

    # -- replay --------------------------------------------------------------------------

    def replay(self, records: Iterable[dict[str, Any]]) -> None:
        """Play the logged sets again with their logged inputs (a resumed session).

        Raises:
            PhysioError: when a replayed set differs from its logged line (the plan, the
                patient, the pattern, the policy or the code changed since).
        """
        queue = deque(records)
        if not queue:
            return
        self.resumed = True
        self._replay = queue
        try:
            self._advance()
            while queue and not self.ended:
                logged = queue[0]
                if logged.get("counted_by") == "model":
                    self._simulated_set(list(logged.get("notes") or []))
                    self._advance()
                else:
                    obs = _Observed(
                        counted=int(logged["counted_reps"]),
                        counted_by=str(logged["counted_by"]),
                        imu_file=logged.get("imu_file"),
                        override=logged.get("override"),
                        confirmed=bool(logged.get("confirmed")),
                    )
                    if obs.override is not None:
                        self._override_check(int(obs.override))
                        self._override = (int(obs.override), obs.confirmed)
                        self._instruction_message()
                    self._play_live(
                        obs,
                        logged.get("heard_pe"),
                        logged.get("answer"),
                        logged.get("reading"),
                        list(logged.get("notes") or []),
                    )
            if queue:
                raise _ReplayMismatch(
                    f"the log has {len(queue)} set(s) after the session's last one"
                )
        except (KeyError, TypeError, ValueError) as exc:
            raise PhysioError(
                f"the log cannot be replayed: set {self.runner.set_number} has no usable {exc}"
            ) from None
        finally:
            self._replay = None
        # ``start`` goes on from here as in a new session (a session that had ended, every
        # set logged or stopped by a rule, stays ended).
        self._current = []

    def _log_set(self, record: SetRecord, notes: list[str] | None, **extra: Any) -> None:
        """Append the finished set to the log (on a replay: check it against its line).

        ``notes`` are the logged line's own on a replay; live, the fallbacks reported
        since the last set."""
        row = dict(list(self.runner.records())[-1])
        values = {name: extra.get(name) for name in EXTRA_COLUMNS}
        values["confirmed"] = bool(values["confirmed"])
        if self._replay is not None:
            values["notes"] = list(notes or [])
        else:
            values["notes"] = self.notify.take()
        row.update(values)
        if self._replay is not None:
            logged = self._replay.popleft()
            if logged != row:
                raise _ReplayMismatch(_mismatch(record.outcome.set_number, logged, row))
            return
        if self.journal is not None:
            self.journal.append(row)

    # -- the safety shield (from the runner, when it has one) ----------------------------

    def _override_check(self, reps: int) -> tuple[int, str | None]:
        allowed, rule = self.runner.override_check(reps)
        return int(allowed), rule

    def _limits(self) -> p.Limits:
        low = self._override_check(1)[0]
        high = self._override_check(100)[0]
        return p.Limits(min_reps=max(1, low), max_reps=min(100, high))

    def _asks_pe(self) -> bool:
        return self.runner.asks_pe(self.runner.set_number)

    # -- server messages -----------------------------------------------------------------

    def _instruction_message(self) -> Message:
        r = self.runner
        ins = r.instruction
        assert ins is not None
        source = "policy"
        if self._override is not None:
            reps, confirmed = self._override
            rule = "confirmed_override" if confirmed else None
            t, action = r.set_number - 1, reps / ins.goal_reps - 1.0
            ins = set_instruction(r.layout(), t, reps, -1, action, "wizard", reps, rule)
            source = "override"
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
                source=source,  # type: ignore[arg-type]
                utterance=ins.spoken,
                caption=ins.caption,
                animation=f"{ins.exercise}-{ins.mode}-{ins.side}",
                demonstration=ins.demonstration,
                robot_action=ins.action_string,
                side=ins.side,  # type: ignore[arg-type]
                sensors=ins.sensors,
                limits=self._limits(),
            )
        )

    def _question(self, set_number: int | None = None, attempt: int | None = None) -> Message:
        r = self.runner
        number = r.set_number if set_number is None else set_number
        block = r.layout()[number - 1].block
        text = QUESTIONS[stable_pick(len(QUESTIONS), r.seed, block, "question")]
        attempt = self._attempt if attempt is None else attempt
        if attempt > 1:
            text = f"Sorry, I did not catch that. {text}"
        return _dump(p.Question(set=number, text=text, attempt=attempt))

    def _feedback(self, record: SetRecord) -> Message:
        o = record.outcome
        if o.instructed_reps == 0:
            words = "That set is skipped."
        elif o.achieved_reps >= o.instructed_reps:
            words = f"Well done: all {o.instructed_reps} reps."
        else:
            words = f"Good effort: {o.achieved_reps} of {o.instructed_reps} reps."
        if o.pe_asked:
            words += f" That felt {borg_label(o.pe_score)}."
        return _dump(
            p.Feedback(
                set=o.set_number,
                instructed_reps=o.instructed_reps,
                achieved_reps=o.achieved_reps,
                pe_score=o.pe_score,
                reward=o.reward,
                shield=_shield_of(record),
                utterance=words,
            )
        )

    def _skip_message(self, event: SafetyEvent | None, skipped: list[int]) -> Message:
        if event is not None and event.kind == "stop":
            return _dump(p.Stop(set=skipped[0], rule=event.rule, utterance=event.utterance))
        return self._rest(event, skipped)

    def _rest(self, event: SafetyEvent | None, skipped: list[int]) -> Message:
        # A skipped set always comes with its rule's event; "safety" only if it did not.
        return _dump(
            p.Rest(
                set=self.runner.set_number,
                rule=event.rule if event is not None else "safety",
                seconds=event.seconds if event is not None else 0,
                utterance=event.utterance if event is not None else "Let's take a short rest.",
                skipped_sets=skipped,
            )
        )

    def _end(self) -> Message:
        r = self.runner
        return _dump(
            p.End(
                sets_done=len(r.sets),
                total_reward=r.total_reward,
                shield_activations=sum(1 for rec in r.sets if _shield_of(rec) is not None),
                log=self.log_label,
            )
        )


class Notices:
    """Reports of fallbacks (a perception backend that broke): each said at once, and kept
    until the log line of the set being played takes it."""

    def __init__(self, say: Callable[[str], None] | None = None) -> None:
        self._say = say or warn_on_stderr
        self._pending: list[str] = []

    def __call__(self, message: str) -> None:
        self._say(message)
        self._pending.append(message)

    def take(self) -> list[str]:
        """The reports not yet logged (and forget them)."""
        taken, self._pending = self._pending, []
        return taken


class _Refused(Exception):
    """A well-formed message that cannot be used now; ``str()`` is the error sentence."""


def _dump(model: p.BaseModel) -> Message:
    return model.model_dump(mode="json")


def _clean(text: str) -> str:
    """``text`` as valid Unicode (a client's lone surrogates replaced): it is echoed back."""
    return text.encode("utf-8", "replace").decode("utf-8")


def _shield_of(record: SetRecord) -> str | None:
    return record.outcome.shield


def _safety_event(runner: SessionRunner) -> SafetyEvent | None:
    return runner.safety_event()


def _step_live(
    runner: SessionRunner,
    counted: int,
    pe: float | None,
    answer: str | None,
    override: int | None,
    confirmed: bool,
) -> SetRecord:
    return runner.step_live(counted, pe, answer, override=override, confirmed=confirmed)


def _mismatch(number: int, logged: dict[str, Any], row: dict[str, Any]) -> str:
    keys = [k for k in {**logged, **row} if logged.get(k, "<missing>") != row.get(k, "<missing>")]
    shown = ", ".join(
        f"{k}: {json.dumps(logged.get(k))} in the log, {json.dumps(row.get(k))} now"
        for k in keys[:4]
    )
    return (
        f"the log does not replay: set {number} differs ({shown}). Was the plan, a patient "
        "file, the policy or physio changed since the session was logged?"
    )


def _imu_problem(path: str, why: str) -> str:
    return f"cannot count reps from the IMU file {path}: {why}"


def count_imu_reps(path: str, exercise: str) -> int:
    """Reps of ``exercise`` counted by the perception package in the recording at ``path``."""
    from ..perception import count_reps, load_recording

    recording = load_recording(path)  # a bad file is the robot's to fix: not a fallback
    try:
        return int(count_reps(recording, exercise).reps)
    except (PhysioError, OSError, ValueError):  # CounterUnavailable included
        raise
    except Exception as exc:  # scipy (or the counter) broken: the counter is down
        raise CounterUnavailable(f"{type(exc).__name__}: {exc}") from None


def open_live_session(
    plan: Path | str,
    patient: str | None,
    pattern: str | None,
    policy: str,
    log: Path | str,
    seed: int | None = None,
    simulate: bool = False,
    last_pe: float | None = None,
    after: Path | str | None = None,
    interpreter: str = "offline",
    say: Callable[[str], None] | None = None,
) -> LiveSession:
    """The session of a ``physio serve`` command, resumed from ``log`` when it holds one.

    A new log folder gets its header; an existing one is checked against the command and
    its sets replayed (a torn last line is cut off only once the rest replays cleanly).
    ``interpreter`` names the exertion interpreter (:func:`~physio_dsl.perception.
    make_interpreter`); a backend of it that breaks falls back to the next, reported through
    ``say`` (default: stderr) and in the log.
    ``last_pe`` is the mean PE heard in the patient's previous session, or ``after`` the
    log folder of that session to take it from (see
    :func:`~physio_dsl.runtime.journal.previous_session_pe`); the header records it.

    Raises:
        PhysioError: an unusable plan, patient, pattern or policy; a log folder holding
            another session, or one whose sets do not replay (the folder is untouched); an
            ``after`` folder that is not the patient's session log.
    """
    from ..loader import load_plan
    from ..walkthrough.runner import find_patient, find_pattern

    notices = Notices(say)
    reader = make_interpreter(interpreter, on_fallback=notices)  # before the log is touched
    bundle = load_plan(plan)
    chosen_patient = find_patient(bundle, patient)
    chosen_pattern = find_pattern(bundle, pattern)
    run_seed = int(bundle.plan.evaluate.seed) if seed is None else int(seed)
    if after is not None:
        if last_pe is not None:
            raise PhysioError("give the last session's PE once: --last-pe X or --after LOG")
        if Path(after).resolve() == Path(log).resolve():
            raise PhysioError(f"--after {after} is this session's own log (--log)")
        last_pe = previous_session_pe(after, chosen_patient.id)
    header = {
        "plan": str(plan),
        "plan_sha256": file_sha256(plan),
        "patient": chosen_patient.id,
        "pattern": chosen_pattern.id,
        "policy": str(policy),
        "seed": run_seed,
        "simulate": bool(simulate),
    }
    if last_pe is not None:
        header["last_pe"] = float(last_pe)
    journal = open_journal(log, header)
    runner = SessionRunner(
        bundle, chosen_patient, chosen_pattern, policy=policy, seed=run_seed, last_pe=last_pe
    )
    if not journal.resumed:
        journal.header["session"] = uuid.uuid4().hex[:12]
        journal.header["created"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    info = SessionInfo(
        session=str(journal.header.get("session", "")),
        plan=str(plan),
        patient=chosen_patient.id,
        pattern=chosen_pattern.id,
        policy=runner.policy.name,
    )
    session = LiveSession(
        runner, info, journal, simulate=simulate, interpreter=reader, notices=notices
    )
    session.replay(journal.records)
    journal.commit()
    return session
