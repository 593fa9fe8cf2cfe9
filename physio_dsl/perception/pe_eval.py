"""Measure an exertion interpreter on the labelled patient answers.

The answers file is a CSV with columns ``id``, ``split`` (which part of the file a row
belongs to: agreement is reported per split), ``label`` (Borg CR10 score, empty for an
off-topic answer) and ``text``, and optionally ``category`` (what the answer tests:
``numbers``, ``anchors``, ``idioms``, ``pain_body``, ``comparisons``, ...). Without that
column each answer's category is inferred from its words (:func:`infer_category`), so any
file can be broken down.

Every shipped file in ``perception/`` but ``pe_heldout5.csv`` is development data: the
rules were tuned on it, including the ``held_out`` rows of ``pe_answers.csv`` and the files
``pe_heldout.csv`` to ``pe_heldout4.csv``, which were held out when they were written and
have been tuned on since (docs/perception.md, "Development data now"), and so were the
first transcript and pain held-out sets (``pe_transcripts.csv``, ``pain_answers.csv``).
Their figures measure fit, not how the interpreter does on wording it has not seen; the
sets kept out are ``pe_heldout5.csv`` and ``pe_transcripts2.csv`` / ``pain_answers2.csv``.

A file may also carry ``pain`` (``none``, ``mentioned`` or ``strong``) and ``body_part``
columns (``perception/pain_dev.csv``): then the pain reading is measured too (recall per
class, the body part named) and so is the rule that pain alone does not move the score:
every answer whose pain was read is read again with its pain words taken out
(:func:`.offline.without_pain_words`), and the two scores must be within a point. A
``without`` column gives, for each answer labelled with pain, the answer without its pain
written by hand (empty: nothing is left but the pain); then every answer labelled with pain
is read again as written there, so the check does not rest on the reader's own idea of
which words are pain.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidDocument, Problem
from ..schema.borg import on_borg_scale
from .exertion import ExertionInterpreter, interpret_exertion
from .pain import PAIN_LEVELS

__all__ = [
    "LabelledAnswer",
    "PEResult",
    "PainPair",
    "PEEvaluation",
    "load_answers",
    "evaluate_pe",
    "DEFAULT_ANSWERS",
    "infer_category",
]

# The shipped set lives in the repository's top-level perception/ folder.
DEFAULT_ANSWERS = Path(__file__).resolve().parents[2] / "perception" / "pe_answers.csv"
_COLUMNS = ("id", "split", "label", "text")
_COMPARISON_WORDS = frozenset({"than", "compared", "last", "before", "previous", "yesterday"})
_HEDGE_WORDS = frozenset(
    {"not", "no", "never", "nothing", "suppose", "guess", "kind", "sort", "maybe", "perhaps"}
)


@dataclass(frozen=True)
class LabelledAnswer:
    """A patient answer with the expert-style label."""

    id: str
    split: str
    label: float | None
    """Borg CR10 score, or ``None`` for an off-topic answer."""
    text: str
    category: str = ""
    """What the answer tests (from the file's ``category`` column, or inferred)."""
    pain: str | None = None
    """Labelled pain (``none``, ``mentioned``, ``strong``), when the file has a ``pain``
    column."""
    body_part: str | None = None
    """Labelled body part of the pain, when the file has a ``body_part`` column."""
    without: str | None = None
    """The answer without its pain words, written by hand, when the file has a ``without``
    column ("" when nothing but pain is left)."""


def infer_category(text: str, label: float | None) -> str:
    """A rough category from the words, for files without a ``category`` column.

    ``off_topic`` (no label), ``numbers`` (a rating in digits), ``words_out_of_ten`` (a
    rating in words), ``comparisons``, ``pain_body``, ``negation_hedges``, else ``words``.
    """
    from .lexicon import lexicon
    from .numbers import find_ratings
    from .text import tokenize

    if label is None:
        return "off_topic"
    lex = lexicon()
    tokens = tokenize(text)
    ratings = find_ratings(tokens)
    if ratings:
        return "numbers" if any(t[0].isdigit() for t in tokens) else "words_out_of_ten"
    if any(t in _COMPARISON_WORDS for t in tokens):
        return "comparisons"
    if any(t in lex.body_parts or lex.cues.get(t, (0, ""))[1] == "pain" for t in tokens):
        return "pain_body"
    if any(t in _HEDGE_WORDS for t in tokens):
        return "negation_hedges"
    return "words"


@dataclass(frozen=True)
class PEResult:
    """An interpreter's reading of one labelled answer."""

    answer: LabelledAnswer
    score: float | None
    evidence: list[str]
    pain: str = "none"
    """The pain read."""
    body_part: str | None = None
    """The body part read with it."""

    @property
    def exact(self) -> bool:
        """Same score as the label (an off-topic answer: recognised as off-topic)."""
        return self.score == self.answer.label

    @property
    def within_one(self) -> bool:
        """Within one point of the label (both ``None`` for off-topic)."""
        if self.answer.label is None or self.score is None:
            return self.score == self.answer.label
        return abs(self.score - self.answer.label) <= 1.0


@dataclass(frozen=True)
class PainPair:
    """An answer whose pain was read, and the same answer without its pain words."""

    answer: LabelledAnswer
    score: float | None
    without: str
    """The answer with its pain words taken out."""
    without_score: float | None

    @property
    def change(self) -> float | None:
        """How far the pain words moved the score (``None`` when either is off-topic)."""
        if self.score is None or self.without_score is None:
            return None
        return abs(self.score - self.without_score)


@dataclass
class PEEvaluation:
    """Agreement of an interpreter with the labels, per split."""

    interpreter: str
    results: list[PEResult] = field(default_factory=list)
    pain_pairs: list[PainPair] = field(default_factory=list)

    def summary(self, split: str | None = None, category: str | None = None) -> dict[str, Any]:
        """Exact and +/-1 agreement on on-topic answers, off-topic recall, mean scores."""
        rows = [
            r
            for r in self.results
            if (split is None or r.answer.split == split)
            and (category is None or r.answer.category == category)
        ]
        on = [r for r in rows if r.answer.label is not None]
        off = [r for r in rows if r.answer.label is None]
        scored = [r for r in on if r.score is not None]
        labels = [r.answer.label for r in scored if r.answer.label is not None]
        scores = [r.score for r in scored if r.score is not None]
        return {
            "n": len(rows),
            "on_topic": len(on),
            "exact": _share(sum(r.exact for r in on), len(on)),
            "within_one": _share(sum(r.within_one for r in on), len(on)),
            "off_topic": len(off),
            "off_topic_recall": _share(sum(r.score is None for r in off), len(off)),
            "missed_on_topic": sum(r.score is None for r in on),
            "mean_label": round(sum(labels) / len(labels), 3) if labels else None,
            "mean_score": round(sum(scores) / len(scores), 3) if scores else None,
        }

    def categories(self) -> list[str]:
        """The answers' categories, in the order they first appear."""
        return list(dict.fromkeys(r.answer.category for r in self.results))

    def pain_summary(self) -> dict[str, Any] | None:
        """Pain against its labels (``None`` when the answers carry none): recall of pain
        (mentioned or strong read as either), per class, false alarms, the body part, and
        the pain-words-alone check."""
        rows = [r for r in self.results if r.answer.pain is not None]
        if not rows:
            return None
        hurt = [r for r in rows if r.answer.pain != "none"]
        calm = [r for r in rows if r.answer.pain == "none"]
        by_class = {
            level: {
                "n": len(got := [r for r in rows if r.answer.pain == level]),
                "recall": _share(sum(r.pain == level for r in got), len(got)),
            }
            for level in PAIN_LEVELS
        }
        named = [r for r in hurt if r.answer.body_part]
        moved = [p.change for p in self.pain_pairs if p.change is not None]
        return {
            "n": len(rows),
            "with_pain": len(hurt),
            "recall": _share(sum(r.pain != "none" for r in hurt), len(hurt)),
            "by_class": by_class,
            "false_alarms": sum(r.pain != "none" for r in calm),
            "body_part": {
                "n": len(named),
                "agree": _share(
                    sum(_same_part(r.body_part, r.answer.body_part) for r in named), len(named)
                ),
            },
            "pain_words_alone": {
                "pairs": len(moved),
                "within_one": _share(sum(m <= 1.0 for m in moved), len(moved)),
                "max_change": max(moved) if moved else None,
                "skipped_off_topic": len(self.pain_pairs) - len(moved),
            },
        }

    def to_json(self) -> dict[str, Any]:
        """Summaries for all answers, per split and per category, plus every disagreement
        beyond one (and, for a file with pain labels, the pain summary and its misses)."""
        splits = sorted({r.answer.split for r in self.results})
        pain = self.pain_summary()
        extra: dict[str, Any] = {}
        if pain is not None:
            extra["pain"] = pain
            extra["pain_disagreements"] = [
                {
                    "id": r.answer.id,
                    "text": r.answer.text,
                    "pain": r.answer.pain,
                    "read": r.pain,
                    "body_part": r.answer.body_part,
                    "read_part": r.body_part,
                }
                for r in self.results
                if r.answer.pain is not None
                and (
                    r.pain != r.answer.pain
                    or (r.answer.body_part and not _same_part(r.body_part, r.answer.body_part))
                )
            ]
            extra["pain_moved"] = [
                {"id": p.answer.id, "text": p.answer.text, "score": p.score}
                | {"without": p.without, "without_score": p.without_score}
                for p in self.pain_pairs
                if p.change is not None and p.change > 1.0
            ]
        return {
            "interpreter": self.interpreter,
            "all": self.summary(),
            **{s: self.summary(s) for s in splits},
            "by_category": {c: self.summary(category=c) for c in self.categories()},
            **extra,
            "disagreements": [
                {
                    "id": r.answer.id,
                    "split": r.answer.split,
                    "category": r.answer.category,
                    "text": r.answer.text,
                    "label": r.answer.label,
                    "score": r.score,
                    "evidence": r.evidence,
                }
                for r in self.results
                if not r.within_one
            ],
        }


def _share(k: int, n: int) -> float | None:
    return round(k / n, 4) if n else None


def _same_part(read: str | None, label: str | None) -> bool:
    """The same body part, said in the singular or plural, with or without a side:
    "knees" is "knee", "left shoulder" is "shoulder", "lower back" is "back"."""
    if read is None or label is None:
        return read == label

    def head(part: str) -> str:
        word = part.lower().split()[-1] if part.split() else ""
        for plural, singular in (("calves", "calf"), ("feet", "foot")):
            if word == plural:
                return singular
        return word[:-1] if word.endswith("s") and not word.endswith("ss") else word

    return head(read) == head(label)


def load_answers(path: Path | str | None = None) -> list[LabelledAnswer]:
    """Read a labelled answers CSV (default: the shipped ``perception/pe_answers.csv``).

    Raises:
        InvalidDocument: naming the line of a bad row or a missing column.
    """
    path = Path(path) if path is not None else DEFAULT_ANSWERS
    shown = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InvalidDocument(
            [Problem(shown, 1, 1, "-", f"cannot read the file: {exc.strerror or exc}")]
        ) from None
    reader = csv.DictReader(text.splitlines())
    missing = [c for c in _COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        raise InvalidDocument(
            [Problem(shown, 1, 1, missing[0], f"missing column(s): {', '.join(missing)}")]
        )
    out: list[LabelledAnswer] = []
    for row in reader:
        line = reader.line_num
        raw = (row["label"] or "").strip()
        try:
            label = float(raw) if raw else None
        except ValueError:
            raise InvalidDocument(
                [Problem(shown, line, 1, "label", f"{raw!r} is not a number")]
            ) from None
        if label is not None and not on_borg_scale(label):
            raise InvalidDocument(
                [Problem(shown, line, 1, "label", f"{raw} is outside the CR10 scale (0-10)")]
            )
        text_ = row["text"] or ""
        category = (row.get("category") or "").strip() or infer_category(text_, label)
        pain = (row.get("pain") or "").strip() or None
        if "pain" in (reader.fieldnames or []) and pain not in PAIN_LEVELS:
            raise InvalidDocument(
                [
                    Problem(
                        shown,
                        line,
                        1,
                        "pain",
                        f"{pain or 'empty'!r} is not a pain level ({', '.join(PAIN_LEVELS)})",
                    )
                ]
            )
        part = (row.get("body_part") or "").strip() or None
        without = None
        if "without" in (reader.fieldnames or []) and pain not in (None, "none"):
            without = (row.get("without") or "").strip()
        out.append(
            LabelledAnswer(row["id"], row["split"], label, text_, category, pain, part, without)
        )
    return out


def evaluate_pe(
    interpreter: ExertionInterpreter,
    answers: list[LabelledAnswer] | None = None,
) -> PEEvaluation:
    """Score every answer with ``interpreter`` and compare with the labels."""
    from .offline import without_pain_words

    items = answers if answers is not None else load_answers()
    report = PEEvaluation(interpreter.name)
    for answer in items:
        reading = interpret_exertion(answer.text, interpreter)
        report.results.append(
            PEResult(answer, reading.score, reading.evidence, reading.pain, reading.body_part)
        )
        if answer.without is not None:
            without: str | None = answer.without  # written by hand: "" is all pain
        elif answer.pain is None or reading.pain == "none":
            continue
        else:
            without = without_pain_words(answer.text)
        if without is not None:
            other = interpret_exertion(without, interpreter).score if without else None
            report.pain_pairs.append(PainPair(answer, reading.score, without, other))
    return report
