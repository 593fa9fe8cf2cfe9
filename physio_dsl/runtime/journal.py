"""A live session's log folder: a header written once, one JSON line per finished set, and
every message received.

``DIR/session.json`` (written atomically when the session starts) says what the session
plays: the plan (path and SHA-256 of its text), the patient's pseudonymous id, the
tolerance profile, the policy, the seed, whether the patient is simulated (and then the
daily pattern). ``DIR/session.jsonl`` is append-only: each finished set is one line (a live
set: what was instructed, counted and heard, with times; a simulated one: the ``physio
sim`` record as well), flushed and ``fsync``-ed before the next set starts, and a finished
line is never rewritten. ``DIR/events.jsonl`` is append-only too: each message received
(when, from which role, its id and type, applied or refused) and what the server did on
its own (rests timed, reminders).

Started again on the same folder, :func:`open_journal` checks that the header matches the
command (else a clear error, and nothing in the folder is touched), reads the finished
sets back, and drops a torn last line (one without its newline: the process died while
writing it). The session then replays those sets (see
:meth:`physio_dsl.runtime.session.LiveSession.replay`).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from ..atomic import write_text_atomic
from ..errors import PhysioError

# The folder's files and format, declared once with their reader.
from ..loader.session_logs import LIVE_EVENTS as EVENTS_FILE
from ..loader.session_logs import LIVE_FORMAT as FORMAT
from ..loader.session_logs import LIVE_HEADER as HEADER_FILE
from ..loader.session_logs import LIVE_LOG as LOG_FILE
from ..schema.borg import on_borg_scale

__all__ = [
    "HEADER_FILE",
    "LOG_FILE",
    "EVENTS_FILE",
    "HEADER_KEYS",
    "Journal",
    "JournalError",
    "file_sha256",
    "open_journal",
    "previous_session_pe",
]

# What must match for a folder to be resumed by a command.
HEADER_KEYS = ("plan_sha256", "patient_id", "profile", "policy", "seed", "simulate")
# Also matched; absent means None (a live session has no pattern, most none last_pe).
OPTIONAL_HEADER_KEYS = ("pattern", "last_pe")
# What a header or log problem means for a resume, and for --after (a previous session).
_RESUME = "it cannot be resumed. Use another --log folder"
_PREVIOUS = "it cannot be read as the previous session"


class JournalError(PhysioError):
    """The session log cannot be written: the session must not go on without it."""


def file_sha256(path: Path | str) -> str:
    """SHA-256 of a file's bytes."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise PhysioError(f"cannot read {path}: {exc.strerror or exc}") from None


@dataclass
class Journal:
    """An open session log: the header, the sets read back, and the file to append to."""

    folder: Path
    header: dict[str, Any]
    records: list[dict[str, Any]] = field(default_factory=list)
    resumed: bool = False
    torn: bool = False  # a torn last line was dropped
    _fh: BinaryIO | None = None
    _events: BinaryIO | None = None

    @property
    def log_path(self) -> Path:
        """The JSON Lines file."""
        return self.folder / LOG_FILE

    def append(self, record: Mapping[str, Any]) -> None:
        """Append one finished set: one line, flushed and fsync-ed before returning."""
        line = json.dumps(record, separators=(",", ":"), allow_nan=False) + "\n"
        try:
            if self._fh is None:
                new = not self.log_path.exists()
                self._fh = open(self.log_path, "ab")  # noqa: SIM115 - kept open between sets
                if new:  # the file's name must survive a power cut too
                    _fsync_folder(self.folder)
            self._fh.write(line.encode("utf-8"))
            self._fh.flush()
            os.fsync(self._fh.fileno())
        except OSError as exc:
            raise JournalError(f"cannot write {self.log_path}: {exc.strerror or exc}") from None
        self.records.append(dict(record))

    def event(self, record: Mapping[str, Any]) -> None:
        """Append one event (a message received, a rest timed) to ``events.jsonl``:
        flushed, and fsync-ed so that the record of what happened survives a crash."""
        line = json.dumps(record, separators=(",", ":"), allow_nan=False) + "\n"
        path = self.folder / EVENTS_FILE
        try:
            if self._events is None:
                self._events = open(path, "ab")  # noqa: SIM115 - kept open between events
            self._events.write(line.encode("utf-8"))
            self._events.flush()
            os.fsync(self._events.fileno())
        except OSError as exc:
            raise JournalError(f"cannot write {path}: {exc.strerror or exc}") from None

    def commit(self) -> None:
        """Make the folder ready to append (once the replay has checked the log): write the
        header of a new session, or cut a torn last line off a resumed one."""
        _commit(self)

    def close(self) -> None:
        """Close the log file (appending opens it again)."""
        for handle in (self._fh, self._events):
            if handle is not None:
                handle.close()
        self._fh = self._events = None


def open_journal(folder: Path | str, header: Mapping[str, Any]) -> Journal:
    """Open (or create) the session log folder for a session described by ``header``.

    A new folder gets ``session.json``; an existing one must hold the same session (the
    keys of :data:`HEADER_KEYS`). The finished sets are read back; a torn last line is
    noted (:attr:`Journal.torn`) and cut off by :meth:`Journal.commit`.

    Raises:
        PhysioError: a corrupt or different header, a log without a header, or a corrupt
            finished line; nothing in the folder is changed then.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise PhysioError(f"--log {folder} is a file, not a folder")
    head_path = folder / HEADER_FILE
    log_path = folder / LOG_FILE
    wanted = {"format": FORMAT, **header}
    if head_path.exists():
        found = _read_header(head_path)
        _check_header(head_path, found, wanted)
        records, torn = _read_records(log_path)
        return Journal(folder, found, records, resumed=True, torn=torn)
    if log_path.exists():
        raise PhysioError(
            f"{log_path} exists but {head_path} does not: this is not a session folder "
            "that can be resumed; use another --log folder"
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise PhysioError(f"cannot create {folder}: {exc.strerror or exc}") from None
    return Journal(folder, wanted)


def _commit(journal: Journal) -> None:
    head_path = journal.folder / HEADER_FILE
    if not journal.resumed:
        write_text_atomic(head_path, json.dumps(journal.header, indent=2) + "\n")
        _fsync_folder(journal.folder)
        return
    if journal.torn:
        log_path = journal.log_path
        data = log_path.read_bytes()
        keep = data.rfind(b"\n") + 1
        try:
            with open(log_path, "r+b") as fh:
                fh.truncate(keep)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise PhysioError(f"cannot repair {log_path}: {exc.strerror or exc}") from None
        journal.torn = False


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _read_header(path: Path, why: str = _RESUME) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise PhysioError(f"cannot read {path}: {exc.strerror or exc}") from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise PhysioError(f"{path} is corrupt (not JSON: {exc}); {why}") from None
    if isinstance(data, dict) and data.get("format") == "physio-session/1":
        raise PhysioError(
            f"{path} was written by an older physio (physio-session/1, before live logs kept "
            f"only what happened); {why}"
        )
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise PhysioError(f"{path} is not a physio session header (no format '{FORMAT}'); {why}")
    missing = [k for k in HEADER_KEYS if k not in data]
    if missing:
        raise PhysioError(f"{path} is corrupt: it has no {', '.join(missing)}")
    return data


def _check_header(path: Path, found: Mapping[str, Any], wanted: Mapping[str, Any]) -> None:
    differ = [k for k in HEADER_KEYS + OPTIONAL_HEADER_KEYS if found.get(k) != wanted.get(k)]
    if not differ:
        return
    parts = []
    for k in differ:
        if k == "plan_sha256":
            parts.append(
                f"the plan {wanted.get('plan')} is not the plan this session was started with "
                f"({found.get('plan')}, sha256 {str(found.get(k))[:12]}…, now "
                f"{str(wanted.get(k))[:12]}…)"
            )
        else:
            parts.append(
                f"{k} is {json.dumps(wanted.get(k))}, the log has {json.dumps(found.get(k))}"
            )
    raise PhysioError(
        f"{path.parent} holds another session: {'; '.join(parts)}. Resume it with the same "
        "options, or use another --log folder"
    )


def _read_records(path: Path, why: str = _RESUME) -> tuple[list[dict[str, Any]], bool]:
    if not path.exists():
        return [], False
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise PhysioError(f"cannot read {path}: {exc.strerror or exc}") from None
    torn = bool(data) and not data.endswith(b"\n")
    complete = data[: data.rfind(b"\n") + 1] if torn else data
    records = []
    for number, line in enumerate(complete.splitlines(), start=1):
        try:
            rec = json.loads(line.decode("utf-8"))
        except (ValueError, UnicodeDecodeError):
            rec = None
        if not isinstance(rec, dict) or not isinstance(rec.get("set"), int):
            raise PhysioError(
                f"{path}:{number}: this line is not a set record; the log is corrupt and {why}"
            )
        if rec["set"] != number:
            raise PhysioError(
                f"{path}:{number}: expected set {number}, found set {rec['set']}; the log is "
                f"corrupt and {why}"
            )
        records.append(rec)
    return records, torn


def previous_session_pe(
    folder: Path | str, patient_id: str | None = None, profile: str | None = None
) -> float | None:
    """The mean PE the robot heard in the session logged in ``folder`` (None: none heard).

    This is what a ``last_session_pe`` state feature carries into the patient's next
    session, as ``physio course`` computes it: the mean of the set records' ``reported_pe``
    (a torn last line is left out, as a resume would). The log must be that of the patient
    ``patient_id`` (a live session's), or of the simulated ``profile`` (the walkthrough's).

    Raises:
        PhysioError: no session log in ``folder``, a corrupt one, another patient's, or a
            heard score outside 0-10.
    """
    folder = Path(folder)
    head_path = folder / HEADER_FILE
    if not head_path.is_file():
        raise PhysioError(f"{folder} holds no session log ({HEADER_FILE} not found)")
    header = _read_header(head_path, _PREVIOUS)
    for key, wanted in (("patient_id", patient_id), ("profile", profile)):
        if wanted is not None and header.get(key) != wanted:
            what = "patient" if key == "patient_id" else "profile"
            raise PhysioError(
                f"{folder} is a session of {what} '{header.get(key)}', not '{wanted}'; "
                "carry over only the same patient's previous session"
            )
    log_path = folder / LOG_FILE
    records, _torn = _read_records(log_path, _PREVIOUS)
    reported = []
    for number, rec in enumerate(records, start=1):
        value = rec.get("reported_pe")
        if value is None:
            continue
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not on_borg_scale(value)
        ):
            raise PhysioError(
                f"{log_path}:{number}: reported_pe must be a Borg CR10 score 0-10 or null, "
                f"got {json.dumps(value)}; {_PREVIOUS}"
            )
        reported.append(float(value))
    return sum(reported) / len(reported) if reported else None
