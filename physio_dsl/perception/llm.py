"""An exertion interpreter that asks an OpenAI-compatible chat-completions endpoint.

This follows the paper's prompt design: an explanation of the Borg CR10 scale and 12
labelled example answers (few-shot), then the patient's answer. It is never the default:
the answer leaves the robot only when this interpreter is chosen and an endpoint is
configured, by ``PHYSIO_LLM_URL`` (e.g. ``http://127.0.0.1:8080/v1``), ``PHYSIO_LLM_MODEL``
and, if the endpoint needs one, ``PHYSIO_LLM_API_KEY``. Only the standard library is used.
"""

from __future__ import annotations

import json
import os
import re
import urllib.error
import urllib.request
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from ..errors import PhysioError
from .offline import OfflineInterpreter
from .reading import ExertionInterpreter, ExertionReading

__all__ = [
    "BORG_CR10_EXPLANATION",
    "FEW_SHOT_EXAMPLES",
    "LLMConfig",
    "LLMError",
    "LLMInterpreter",
    "build_messages",
    "parse_reply",
]

BORG_CR10_EXPLANATION = """\
You rate perceived exertion for a social robot that leads upper-limb physiotherapy \
exercises. After each exercise the robot asks the patient "How did you find that \
exercise?". Turn the patient's spoken answer into a score on the Borg CR10 scale of \
perceived exertion:
0 = nothing at all; 0.5 = very, very light (just noticeable); 1 = very light; 2 = light; \
3 = moderate; 4 = somewhat hard; 5 = hard; 6 = between hard and very hard; 7 = very hard; \
8 and 9 = between very hard and maximal; 10 = maximal (the hardest possible).
If the patient gives a number themselves, use it. Pain, fatigue, breathlessness and asking \
for a rest or a drink all mean higher exertion; saying they could do more means lower. An \
answer that is fine or okay is moderate (3).
If the answer says nothing about how the exercise felt (another topic, a question, noise \
from the microphone), the score is null so the robot can ask again.
Reply with JSON only: {"score": <number from 0 to 10, or null>, "reason": "<a few words>"}\
"""

# Twelve labelled examples: the paper's three (also the first three dev answers of
# perception/pe_answers.csv), then nine that are not in that file.
FEW_SHOT_EXAMPLES: tuple[tuple[str, float | None], ...] = (
    ("That felt fine.", 3),
    ("That was a little difficult.", 4),
    ("Still painful and I could do with a drink.", 7),
    ("Hardly anything, I could do that all day.", 1),
    ("Quite easy really.", 2),
    ("It was okay, just about right.", 3),
    ("That was hard, my arm's tired now.", 6),
    ("Very hard, I'm really feeling it in my shoulder.", 7),
    ("I had to stop, I couldn't lift it any more.", 9),
    ("I'd give that one a five.", 5),
    ("It was harder than the first one but I managed.", 4),
    ("Is it nearly time for my tea?", None),
)


class LLMError(PhysioError):
    """The LLM endpoint could not be reached or gave an answer that is not a score."""


@dataclass(frozen=True)
class LLMConfig:
    """Where and how to reach the chat-completions endpoint."""

    url: str
    """Base URL (``.../v1``) or the full ``.../chat/completions`` URL."""
    model: str
    """Model name sent with each request."""
    api_key: str | None = None
    """Bearer token, if the endpoint needs one (never printed)."""
    timeout_s: float = 20.0
    """Seconds to wait for an answer before giving up."""
    temperature: float = 0.0
    """Sampling temperature; 0 keeps scores repeatable."""

    @property
    def endpoint(self) -> str:
        """The full chat-completions URL."""
        base = self.url.rstrip("/")
        return base if base.endswith("/chat/completions") else base + "/chat/completions"

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> LLMConfig:
        """Read ``PHYSIO_LLM_URL``, ``PHYSIO_LLM_MODEL``, ``PHYSIO_LLM_API_KEY`` and
        ``PHYSIO_LLM_TIMEOUT`` (seconds).

        Raises:
            PhysioError: when the URL or the model is not set, or the timeout is not a number.
        """
        env = os.environ if env is None else env
        url = env.get("PHYSIO_LLM_URL", "").strip()
        model = env.get("PHYSIO_LLM_MODEL", "").strip()
        missing = [n for n, v in (("PHYSIO_LLM_URL", url), ("PHYSIO_LLM_MODEL", model)) if not v]
        if missing:
            raise PhysioError(
                f"the llm interpreter needs {' and '.join(missing)} set (an OpenAI-compatible "
                "endpoint, e.g. PHYSIO_LLM_URL=http://127.0.0.1:8080/v1); the default "
                "'offline' interpreter needs nothing"
            )
        if not url.startswith(("http://", "https://")):
            raise PhysioError(f"PHYSIO_LLM_URL must start with http:// or https://, got {url!r}")
        raw_timeout = env.get("PHYSIO_LLM_TIMEOUT", "20")
        try:
            timeout = float(raw_timeout)
        except ValueError:
            raise PhysioError(f"PHYSIO_LLM_TIMEOUT must be seconds, got {raw_timeout!r}") from None
        return cls(url, model, env.get("PHYSIO_LLM_API_KEY") or None, timeout)


def build_messages(text: str) -> list[dict[str, str]]:
    """The chat messages: the scale explanation, the 12 examples, then the answer."""
    messages = [{"role": "system", "content": BORG_CR10_EXPLANATION}]
    for example, score in FEW_SHOT_EXAMPLES:
        messages.append({"role": "user", "content": example})
        messages.append({"role": "assistant", "content": json.dumps({"score": score})})
    messages.append({"role": "user", "content": text})
    return messages


_NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def parse_reply(content: str) -> tuple[float | None, str]:
    """(score, reason) from the model's reply: JSON, or failing that a bare number / null.

    Raises:
        LLMError: when the reply holds neither a score nor null, or the score is off-scale.
    """
    body = content.strip()
    if body.startswith("```"):
        body = body.strip("`").removeprefix("json").strip()
    score: Any
    reason = ""
    try:
        data = json.loads(body)
    except json.JSONDecodeError:
        data = None
    if isinstance(data, dict) and "score" in data:
        score, reason = data["score"], str(data.get("reason", ""))
    elif isinstance(data, int | float) and not isinstance(data, bool):
        score = data
    elif body.lower().strip(". ") in ("null", "none", "n/a"):
        score = None
    else:
        found = _NUMBER.search(body)
        if found is None:
            raise LLMError(f"the LLM's reply is not a score: {content[:120]!r}")
        score = float(found.group())
    if score is None:
        return None, reason
    if isinstance(score, bool) or not isinstance(score, int | float):
        raise LLMError(f"the LLM's score is not a number: {score!r}")
    if not 0 <= float(score) <= 10:
        raise LLMError(f"the LLM's score {score} is outside the CR10 scale (0-10)")
    return round(float(score) * 2) / 2, reason


@lru_cache(maxsize=1)
def _rules() -> ExertionInterpreter:
    return OfflineInterpreter()


class LLMInterpreter:
    """Scores answers with a chat-completions model, few-shot (the paper's method)."""

    name = "llm"

    def __init__(self, config: LLMConfig) -> None:
        """Use the endpoint in ``config``; a failure raises :class:`LLMError` (what reads
        the answer then is :mod:`.fallback`'s business)."""
        self.config = config

    def _request(self, text: str) -> dict[str, Any]:
        cfg = self.config
        payload = {
            "model": cfg.model,
            "messages": build_messages(text),
            "temperature": cfg.temperature,
            "max_tokens": 60,
        }
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if cfg.api_key:
            headers["Authorization"] = f"Bearer {cfg.api_key}"
        request = urllib.request.Request(
            cfg.endpoint, data=json.dumps(payload).encode("utf-8"), headers=headers, method="POST"
        )
        try:
            with urllib.request.urlopen(request, timeout=cfg.timeout_s) as response:
                raw = response.read(1 << 20)
        except urllib.error.HTTPError as exc:
            detail = exc.read(300).decode("utf-8", "replace").strip()
            raise LLMError(
                f"the LLM endpoint {cfg.endpoint} answered HTTP {exc.code}: {detail or exc.reason}"
            ) from None
        except TimeoutError:
            raise LLMError(
                f"the LLM endpoint {cfg.endpoint} did not answer within {cfg.timeout_s:g} s"
            ) from None
        except (urllib.error.URLError, OSError) as exc:
            reason = getattr(exc, "reason", exc)
            raise LLMError(f"cannot reach the LLM endpoint {cfg.endpoint}: {reason}") from None
        try:
            data = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            raise LLMError(f"the LLM endpoint {cfg.endpoint} did not send JSON") from None
        if not isinstance(data, dict):
            raise LLMError(f"the LLM endpoint {cfg.endpoint} sent an unexpected response")
        return data

    def _score(self, text: str) -> ExertionReading:
        data = self._request(text)
        try:
            content = data["choices"][0]["message"]["content"]
        except (KeyError, IndexError, TypeError):
            raise LLMError(
                f"the LLM endpoint {self.config.endpoint} sent no choices[0].message.content"
            ) from None
        score, reason = parse_reply(str(content))
        # The model is asked for exertion only; the pain is read by the rules, which say
        # the same thing for the same words whatever the endpoint.
        pain = _rules().interpret(text)
        if score is None:
            return ExertionReading(None, [], pain=pain.pain, body_part=pain.body_part)
        note = f"llm {self.config.model}: {reason}" if reason else f"llm {self.config.model}"
        return ExertionReading(score, [note], pain=pain.pain, body_part=pain.body_part)

    def interpret(self, text: str) -> ExertionReading:
        """Score one answer; ``score`` is ``None`` when the model says it is off-topic.

        Raises:
            LLMError: when the endpoint fails.
        """
        return self._score(text)
