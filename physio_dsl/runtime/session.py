"""One live session driven by protocol messages, independent of the transport.

:class:`LiveSession` is the live runtime's front end over the session engine
(:class:`~physio_dsl.session.SessionEngine`): it translates protocol messages into engine
calls and the engine's instructions, questions, feedback, rests and records into protocol
messages and log lines. A transport (stdio, WebSocket) hands it each raw client message
with :meth:`receive` and sends back the server messages it returns; :meth:`opening` is
what a client that joins gets. Nothing a client sends can crash it or end it, except
``quit``: every message it cannot use is answered with one ``error`` naming the problem,
then the prompt the session still waits on.

A set goes: ``instruction`` → ``observation`` (reps counted, or an IMU recording) →
``question`` and ``answer`` when the plan asks after the set → ``feedback`` → the next
``instruction`` (or ``rest``/``stop``/``end``). Sets the safety shield skips are played by
the simulated patient at once and announced with one ``rest`` or ``stop``. With
``simulate`` the patient model plays every set, through the same messages, without waiting
for observations.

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
from ..session import MAX_OBSERVED_REPS, SessionEngine, find_patient, find_pattern, wording
from ..session.views import SafetyEvent, SetRecord
from ..sim.records import LIVE_COLUMNS
from . import protocol as p
from .journal import Journal, JournalError, file_sha256, open_journal, previous_session_pe

__all__ = ["LiveSession", "Notices", "SessionInfo", "open_live_session"]

Message = dict[str, Any]


@dataclass(frozen=True)
class SessionInfo:
    """What ``hello`` says about the session (from the log's header)."""

    session: str
    plan: str
    patient: str
    pattern: str
    policy: str


@dataclass(frozen=True)
class _Observed:
    """Who observed the set now waiting for its answer, and from what."""

    counted_by: str
    imu_file: str | None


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
        count_imu: Callable[[str, str], int] | None = None,
        interpreter: ExertionInterpreter | str = "offline",
        notices: Notices | None = None,
    ) -> None:
        self.engine = engine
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
        self._observed: _Observed | None = None  # who observed the set awaiting its answer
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

    def hello(self) -> Message:
        """The ``hello`` message for the session as it is now."""
        e = self.engine
        history = [
            p.HistoryEntry(
                set=rec.outcome.set_number,
                instructed_reps=rec.outcome.instructed_reps,
                achieved_reps=rec.outcome.achieved_reps,
                pe_score=rec.outcome.pe_score,
                shield=rec.outcome.shield,
            )
            for rec in e.sets
        ]
        return _dump(
            p.Hello(
                session=self.info.session,
                plan=self.info.plan,
                patient=self.info.patient,
                pattern=self.info.pattern,
                policy=self.info.policy,
                n_sets=e.n_sets,
                expected_minutes=round(e.bundle.plan.expected_seconds() / 60.0, 1),
                next_set=e.set_number,
                resumed=self.resumed,
                paused=self.paused,
                simulate=self.simulate,
                last_pe=e.last_pe,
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
        ``error`` (the session is unchanged) and the prompt still waiting. Only a failure
        to write the log (a full disk) is raised, as
        :class:`~physio_dsl.runtime.journal.JournalError`: the session cannot go on
        without its log.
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
        except JournalError:
            raise
        except PhysioError as exc:  # refused: the engine's or this front end's sentence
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
                raise PhysioError(f"the session has already started (set {self.engine.set_number})")
            self.started = True
            if self.ended:  # a resumed session whose every set is logged
                return [self.hello(), self._end()]
            out = [self.hello()]
            return out + (self._run_simulated() if self.simulate else self._advance())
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
            return [_dump(p.State(paused=False)), *(self._current if was else [])]
        if self.paused:
            raise PhysioError('the session is paused: send {"type": "resume"} first')
        if self.simulate:
            raise PhysioError("the session is simulated: the patient model plays every set")
        if isinstance(message, p.Override):
            return self._on_override(message)
        if isinstance(message, p.Observation):
            return self._on_observation(message)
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

    def _on_observation(self, message: p.Observation) -> list[Message]:
        e = self.engine
        if e.awaiting == "answer":
            raise PhysioError(
                f"set {e.set_number} waits for the answer to the question; send an answer"
            )
        if message.imu is not None:
            counted = self._count_recording(message.imu)
            observed = _Observed("imu", message.imu)
        else:
            assert message.reps is not None
            counted, observed = message.reps, _Observed("reps", None)
        if not 0 <= counted <= MAX_OBSERVED_REPS:
            source = f"the IMU file {message.imu} counted" if message.imu else "the observation has"
            raise PhysioError(
                f"{source} {counted} reps; a set can count 0 to {MAX_OBSERVED_REPS} reps"
            )
        asks = e.observe(counted)
        self._observed = observed
        if asks:
            self._attempt = 1
            self._current = [self._question()]
            return list(self._current)
        return self._play_live(None, None, None)

    def _count_recording(self, path: str) -> int:
        """Reps counted in the IMU recording at ``path``; a counter that cannot run (its
        scipy missing or broken) is reported once and the robot's own count asked for."""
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
        return self._play_live(pe, answer, reading)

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
        pe: float | None,
        answer: str | None,
        reading: str | None,
        notes: list[str] | None = None,
    ) -> list[Message]:
        observed = self._observed
        assert observed is not None
        record = self.engine.answer(pe, answer)
        self._observed = None  # only once the set is done
        instruction = record.instruction
        overridden = instruction.source == "wizard"
        self._log_set(
            record,
            notes,
            counted_by=observed.counted_by,
            counted_reps=record.outcome.observed_reps,
            imu_file=observed.imu_file,
            heard_pe=pe,
            reading=reading if pe is not None else None,
            override=instruction.requested_reps if overridden else None,
            confirmed=instruction.shield == "confirmed_override",
        )
        return [self._feedback(record), *self._advance()]

    def _play_model(self, notes: list[str] | None = None) -> SetRecord:
        record = self.engine.play_model()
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
        limit = None if self._replay is None else len(self._replay)
        ahead = self.engine.advance(limit)
        for record in ahead.skipped:
            self._log_skipped(record)
        out: list[Message] = []
        if ahead.skipped:
            out.append(
                self._skip_message(ahead.event, [r.outcome.set_number for r in ahead.skipped])
            )
        if self.engine.done or ahead.stopped:
            self.ended = True
            self._current = []
            return [*out, self._end()]
        if ahead.instruction is None:
            return out  # a replay reached the end of its log: the live session goes on here
        if ahead.rest is not None:
            out.append(self._rest(ahead.rest, []))
        self._current = [self._instruction_message()]
        return out + self._current

    def _log_skipped(self, record: SetRecord) -> None:
        notes = None
        if self._replay:
            notes = list(self._replay[0].get("notes") or [])
        self._log_set(record, notes, counted_by="model")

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
        e = self.engine
        try:
            self._advance()
            while queue and not self.ended:
                logged = queue[0]
                notes = list(logged.get("notes") or [])
                if logged.get("counted_by") == "model":
                    self._simulated_set(notes)
                    self._advance()
                    continue
                if logged.get("override") is not None:
                    e.override(int(logged["override"]), bool(logged.get("confirmed")))
                e.observe(int(logged["counted_reps"]))
                self._observed = _Observed(str(logged["counted_by"]), logged.get("imu_file"))
                self._play_live(
                    logged.get("heard_pe"), logged.get("answer"), logged.get("reading"), notes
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

    def _log_set(self, record: SetRecord, notes: list[str] | None, **extra: Any) -> None:
        """Append the finished set to the log (on a replay: check it against its line).

        ``notes`` are the logged line's own on a replay; live, the fallbacks reported
        since the last set."""
        row = next(self.engine.records([record]))
        values = {c.name: extra.get(c.name) for c in LIVE_COLUMNS}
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

    # -- server messages -----------------------------------------------------------------

    def _instruction_message(self) -> Message:
        e = self.engine
        ins = e.instruction
        assert ins is not None
        limits = e.limits()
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
                animation=f"{ins.exercise}-{ins.mode}-{ins.side}",
                demonstration=ins.demonstration,
                robot_action=ins.action_string,
                side=ins.side,  # type: ignore[arg-type]
                sensors=ins.sensors,
                limits=p.Limits(min_reps=limits.min_reps, max_reps=limits.max_reps),
            )
        )

    def _question(self, set_number: int | None = None, attempt: int | None = None) -> Message:
        number = self.engine.set_number if set_number is None else set_number
        attempt = self._attempt if attempt is None else attempt
        text = self.engine.question(number, attempt)
        return _dump(p.Question(set=number, text=text, attempt=attempt))

    def _feedback(self, record: SetRecord) -> Message:
        o = record.outcome
        return _dump(
            p.Feedback(
                set=o.set_number,
                instructed_reps=o.instructed_reps,
                achieved_reps=o.achieved_reps,
                pe_score=o.pe_score,
                reward=o.reward,
                shield=o.shield,
                utterance=self.engine.feedback(record),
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
                set=self.engine.set_number,
                rule=event.rule if event is not None else "safety",
                seconds=event.seconds if event is not None else 0,
                utterance=event.utterance if event is not None else wording.DEFAULT_REST_WORDS,
                skipped_sets=skipped,
            )
        )

    def _end(self) -> Message:
        e = self.engine
        return _dump(
            p.End(
                sets_done=len(e.sets),
                total_reward=e.total_reward,
                shield_activations=sum(1 for rec in e.sets if rec.outcome.shield is not None),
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


def _dump(model: p.BaseModel) -> Message:
    return model.model_dump(mode="json")


def _clean(text: str) -> str:
    """``text`` as valid Unicode (a client's lone surrogates replaced): it is echoed back."""
    return text.encode("utf-8", "replace").decode("utf-8")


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
    engine = SessionEngine(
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
        policy=engine.policy.name,
    )
    session = LiveSession(
        engine, info, journal, simulate=simulate, interpreter=reader, notices=notices
    )
    session.replay(journal.records)
    journal.commit()
    return session
