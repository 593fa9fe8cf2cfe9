"""Text to speech for a live session: what the robot says, spoken or written to WAV files.

A robot speaks with its own voice (it gets every sentence in the messages: ``utterance``,
``text``). For demonstrations without one, ``physio serve --say`` speaks them here:

- ``--say espeak``: Debian's ``espeak-ng`` writes each sentence to
  ``LOG/utterances/NNNN.wav`` (and ``utterances.jsonl`` says which sentence each file
  holds), the default voice for demos;
- ``--say "COMMAND ..."``: any command that reads the sentence on its stdin (a hook for
  another engine, e.g. ``--say "espeak-ng -v en-gb"`` to play it, or a robot SDK's CLI).

Sentences are spoken in order on a thread of their own, so a slow voice never holds the
session up; a voice that fails is reported once and the session goes on without it.
"""

from __future__ import annotations

import json
import queue
import shlex
import shutil
import subprocess
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import PhysioError

__all__ = ["Speaker", "speaker_for", "utterances"]

# What is spoken of each server message (a field of it), by message type.
SPOKEN = {
    "instruction": "utterance",
    "question": "text",
    "scale": "text",
    "feedback": "utterance",
    "rest": "utterance",
    "stop": "utterance",
    "reminder": "utterance",
}


def utterances(messages: list[dict[str, Any]]) -> list[str]:
    """The sentences the robot says in ``messages``, in order."""
    return [str(m[SPOKEN[m["type"]]]) for m in messages if m.get("type") in SPOKEN]


class Speaker:
    """Speaks sentences one after another on a worker thread (see the module doc)."""

    def __init__(self, speak: Callable[[str, int], None], on_failure: Callable[[str], None]):
        self._speak = speak
        self._on_failure = on_failure
        self._queue: queue.Queue[str | None] = queue.Queue()
        self._count = 0
        self.failed: str | None = None
        self._thread = threading.Thread(target=self._run, name="physio-speech", daemon=True)
        self._thread.start()

    def say(self, sentence: str) -> None:
        """Queue ``sentence`` (dropped once the voice has failed)."""
        if self.failed is None:
            self._queue.put(sentence)

    def close(self, timeout: float = 10.0) -> None:
        """Speak what is queued, then stop (waiting at most ``timeout`` seconds)."""
        self._queue.put(None)
        self._thread.join(timeout)

    def _run(self) -> None:
        while True:
            sentence = self._queue.get()
            if sentence is None:
                return
            self._count += 1
            try:
                self._speak(sentence, self._count)
            except (OSError, subprocess.SubprocessError, PhysioError) as exc:
                self.failed = f"the voice (--say) failed: {exc}; the session goes on without it"
                self._on_failure(self.failed)
                return


def _espeak(folder: Path) -> Callable[[str, int], None]:
    binary = shutil.which("espeak-ng") or shutil.which("espeak")
    if binary is None:
        raise PhysioError(
            "--say espeak needs espeak-ng (Debian: apt-get install espeak-ng), or give "
            "--say a command that reads the sentence on stdin"
        )
    folder.mkdir(parents=True, exist_ok=True)
    index = folder.parent / "utterances.jsonl"

    def speak(sentence: str, number: int) -> None:
        wav = folder / f"{number:04d}.wav"
        subprocess.run(
            [binary, "-w", str(wav), "--stdin"],
            input=sentence.encode("utf-8"),
            check=True,
            capture_output=True,
            timeout=30,
        )
        with open(index, "a", encoding="utf-8") as fh:
            fh.write(json.dumps({"file": f"utterances/{wav.name}", "text": sentence}) + "\n")

    return speak


def _command(text: str) -> Callable[[str, int], None]:
    argv = shlex.split(text)
    if not argv or shutil.which(argv[0]) is None:
        raise PhysioError(f"--say {text!r}: no such command")

    def speak(sentence: str, number: int) -> None:
        subprocess.run(
            argv, input=sentence.encode("utf-8"), check=True, capture_output=True, timeout=60
        )

    return speak


def speaker_for(choice: str, log: Path, on_failure: Callable[[str], None] | None = None) -> Speaker:
    """The voice ``--say`` names: ``espeak`` (WAV files in ``log/utterances/``) or a
    command reading each sentence on stdin.

    Raises:
        PhysioError: espeak-ng missing, or a command that does not exist.
    """
    speak = _espeak(Path(log) / "utterances") if choice == "espeak" else _command(choice)
    return Speaker(speak, on_failure or (lambda message: None))
