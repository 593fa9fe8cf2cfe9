"""The offline exertion interpreter: rules over the lexicon; no model, no network.

How an answer becomes a Borg CR10 score:

0. Pain is read apart (:mod:`.pain`): its words are taken out and the exertion is read from
   what is left; an answer that is only pain is read whole, as the effort it reports.
1. A rating the patient gave ("about a six", "7 out of 10") wins: it is their own score.
2. Otherwise every cue from the lexicon is found (longest phrase first) and adjusted by the
   words before it: intensifiers move it away from moderate ("very hard" 7, "very light"
   1), softeners towards it ("a bit tired" 4), negation turns it round ("wasn't hard" 2,
   "not too bad" 3, "not easy" 4).
3. Cues are combined: the strongest cue above moderate decides, one point more when a second
   kind joins it (tiredness and a need for a drink), half a point less when a "but" sets a
   milder cue against it (the scale's own word after a "but", "but it was moderate", is
   the rating); with no cue above moderate, the lightest cue decides.
4. No cue at all means the answer is not about exertion: the score is ``None``.
"""

from __future__ import annotations

import dataclasses
import math

from .cues import Cue
from .lexicon import lexicon
from .numbers import Rating, find_ratings
from .pain import PainReading, is_pain, read_pain, without_pain
from .reading import ExertionReading
from .relations import (
    denial_taken_back,
    dismissed_mild_pain,
    reference_comparison,
    symptoms_add_up,
)
from .speech import after_repair, clean_transcript, fix_misheard
from .text import (
    CLAUSE_BREAKS,
    CONTRAST_WORDS,
    DEGREE_AFTER,
    SENTENCE_ENDS,
    span_around,
    tokenize,
)

__all__ = [
    "Cue",
    "OfflineInterpreter",
    "find_cues",
    "pain_in",
    "round_score",
    "without_pain_words",
]

_LOOKBACK = 3
# Words a negation reaches across without using up the look-back: "I would not say it was
# difficult", "not as tough".
_TRANSPARENT = frozenset(
    {"it", "was", "is", "be", "been", "say", "call", "think", "find", "found", "as", "that"}
)


def round_score(value: float) -> float:
    """Round to the CR10 grid: whole numbers, plus 0.5 ("very, very light"), within 0-10."""
    value = min(10.0, max(0.0, value))
    if 0.0 < value < 0.75:
        return 0.5
    return float(math.floor(value + 0.5))


_SUFFIXES = ("ness", "ing", "ed", "es", "s", "d")


def _stem_cue(word: str) -> str | None:
    """A single-word cue that ``word`` inflects: "throbs" -> "throb", "heaviness" ->
    "heavy", "strained" -> "strain", "sweats" -> "sweat". Plural -s only for pain words
    ("aches", "twinges"), so that "lights" or "strongs" are not read as effort."""
    lex = lexicon()
    if len(word) < 5 or word in lex.intensifiers or word in lex.attenuators or word in lex.negators:
        return None
    for suffix in _SUFFIXES:
        if not word.endswith(suffix):
            continue
        stem = word[: -len(suffix)]
        forms = [stem, stem + "e", stem[:-1] + "y" if stem.endswith("i") else ""]
        if len(stem) > 2 and stem[-1] == stem[-2]:
            forms.append(stem[:-1])  # "throbbing" -> "throb"
        for form in forms:
            value = lex.cues.get(form) if " " not in form else None
            if value is None or value[1] == "neutral":
                continue
            if suffix in ("s", "es") and value[1] != "pain":
                continue
            return form
    return None


def _match_phrases(tokens: list[str], taken: set[int]) -> list[tuple[int, int, str]]:
    """(start, end, phrase) of lexicon phrases, longest first, not crossing punctuation."""
    lex = lexicon()
    found: list[tuple[int, int, str]] = []
    i = 0
    while i < len(tokens):
        for size in range(min(lex.max_phrase, len(tokens) - i), 0, -1):
            span = range(i, i + size)
            if any(k in taken or tokens[k] in CLAUSE_BREAKS for k in span):
                continue
            phrase = " ".join(tokens[i : i + size])
            if phrase in lex.hedges:  # "hard to say": no cue, and its words are used up
                i += size
                break
            key = phrase if phrase in lex.cues else (_stem_cue(phrase) if size == 1 else None)
            if key is not None:
                found.append((i, i + size, key))
                i += size
                break
        else:
            i += 1
    return found


# "No" denies a noun ("no pain", "no real effort"); before a clause it is an answer of its
# own ("no it was very easy"), not a negation of what follows.
_NOUN_NEGATORS = frozenset({"no", "nah", "nothing"})
_CLAUSE_WORDS = frozenset({"it", "i", "that", "this", "was", "is", "am", "felt", "feel", "were"})

_UNSURE = frozenset({"sure", "know", "certain"})
"""After a negator, these make it a hedge about the answer, not a denial of the cue after."""
_RELAY = frozenset({"say", "it", "that", "i", "would", "can", "could", "was", "is", "did"})


def _negated_again(tokens: list[str], k: int) -> bool:
    """Another "not" before the one at ``k``, across "can't say it ...", "wouldn't say it
    ..."."""
    m = k - 1
    while m >= 0 and m >= k - 5 and tokens[m] in _RELAY:
        m -= 1
    return m >= 0 and m < k - 1 and tokens[m] == "not"


def _modifiers(
    tokens: list[str], start: int, end: int, others: frozenset[int] = frozenset()
) -> tuple[float, bool, bool, bool, int]:
    """(intensity steps, softened, negated, mildly negated, first index) for a cue.

    The look-back stops at another cue (``others``: their token indices): in an unpunctuated
    transcript "no pain felt good" the "no" is used up by "pain" and does not reach "good".
    """
    lex = lexicon()
    steps = 0.0
    softened = negated = mild = False
    first = start
    k = start - 1
    seen = 0
    while k >= 0 and seen < _LOOKBACK:
        word = tokens[k]
        if word in SENTENCE_ENDS or word in CONTRAST_WORDS:
            break
        if k in others and not (
            word in lex.negators or word in lex.intensifiers or word in lex.attenuators
        ):
            break
        if word == ",":
            # A comma ends a negation's reach but not a repeated intensifier ("very, very").
            if k > 0 and tokens[k - 1] in lex.intensifiers and tokens[k + 1] == tokens[k - 1]:
                k -= 1
                continue
            break
        if word in _NOUN_NEGATORS and (
            (word != "nothing" and any(t in _CLAUSE_WORDS for t in tokens[k + 1 : start]))
            or any(t in lex.negators for t in tokens[start:end])
        ):
            # "no, it was very easy", "yeah no it was fine": an answer of its own; "no,
            # nothing, I didn't feel anything": a denial said twice, for emphasis
            break
        if word in lex.negators and tokens[k + 1] in _UNSURE and k + 1 < start:
            break  # "not sure, moderate", "i don't know, moderate i guess": a hedge before it
        if word in lex.negators:
            negated = True
            mild = any(tokens[m] in lex.mild_negation for m in range(k + 1, start))
            first = k
            if _negated_again(tokens, k):
                # "I can't say it didn't hurt": the denial is denied, a hedged yes
                negated, mild, softened = False, False, True
                first = max(0, k - 4)
            break
        if (word, tokens[k + 1]) == ("pretty", "much") or (tokens[k - 1 : k + 1]) == [
            "pretty",
            "much",
        ]:
            pass  # "pretty much effortless": nearly, not more so
        elif word == "well" and k == start - 1 and k > 0 and tokens[k - 1] not in CLAUSE_BREAKS:
            steps += 0.5  # British "well hard", "well knackered"; not "Well, ..." or "Well it"
            first = k
        elif word in lex.intensifiers:
            # A repeated intensifier adds half as much again ("very very hard" = 8).
            steps += lex.intensifiers[word] * (0.5 if steps else 1.0)
            first = k
        elif word in lex.attenuators and (word != "bit" or tokens[k + 1 : k + 2] != ["of"]):
            softened = True
            first = k
        if word not in _TRANSPARENT:
            seen += 1
        k -= 1
    # Softeners after the cue: "twinged a bit", "hurts a little".
    after = tokens[end : end + 2]
    if after in (["a", "bit"], ["a", "little"]) or after[:1] in (
        ["slightly"],
        ["ish"],
        ["little"],
        ["somewhat"],
    ):
        softened = True
    elif after in DEGREE_AFTER or _how_much_after(tokens, end):
        steps += 1.0  # "sore as hell", "aching like mad", "hurts a lot"
    return steps, softened, negated, mild, first


def _how_much_after(tokens: list[str], end: int) -> bool:
    """ "A lot" right after a cue says how much of it: "hurts a lot", "ached quite a lot"."""
    k = end + (tokens[end : end + 1] == ["quite"])
    return tokens[k : k + 2] == ["a", "lot"] and tokens[k + 2 : k + 3] != ["of"]


def _adjust(
    base: float, kind: str, steps: float, softened: bool, negated: bool, mild: bool, phrase: str
) -> float:
    """A cue's value after its modifiers and negation."""
    if negated:
        mild = mild or phrase.startswith("the ")  # "not the hardest", "not the easiest"
        if base < 3 and mild:
            return 4.0  # "not the easiest", "not too easy": a little over moderate
        if phrase == "bad" or (base > 3 and mild):
            return 3.0  # "not bad", "not too hard": about moderate
        if base > 3:
            return 2.0  # "wasn't hard", "no pain", "didn't hurt"
        if base < 3:
            return 3.0 + (3.0 - base)  # "not easy": somewhat hard
        return 5.0  # "not fine", "not good"
    value = base
    if base > 3:
        step = 2.0 if kind == "effort" and base <= 5 else 1.0
        if base >= 7:
            # Already near the top: "very exhausted" 8, "totally worn out" 8, not 9.
            step = 0.5
        value = base + steps * step
        if softened:
            value -= min(1.0, (base - 3.0) / 2.0)
    elif base < 3:
        value = base - steps
        if softened:
            value += 0.5
        if base > 0:
            value = max(0.5, value)
    return value


def _in_clause(tokens: list[str], i: int, words: frozenset[str]) -> bool:
    start, end = _clause_of(tokens, i)  # "very weak, barely felt it": "felt" is elsewhere
    return any(t in words for t in tokens[start:end])


def _relative(tokens: list[str], start: int, end: int, base: float, score: float) -> float:
    """A comparison ("harder than last week", "less painful than before") is relative to a
    baseline the robot does not know, so it stays between light and a little over hard;
    "less ..." turns the cue round towards moderate."""
    lex = lexicon()
    if tokens[end : end + 2] in DEGREE_AFTER:  # "hard as hell" is no comparison
        return score
    near = tokens[max(0, start - 2) : start] + tokens[end : end + 1]
    less = "less" in near or "fewer" in near
    compared = less or any(
        t in lex.comparative_after for t in tokens[end : min(len(tokens), end + 2)]
    )
    if not compared:
        return score
    if less:
        return 3.0 if base > 3 else 4.0
    return min(6.0, max(2.0, score))


_DENIALS = (("not", "really"), ("not", "at", "all"), ("not", "much"), ("no",), ("nah",), ("not",))


def _denied_after(tokens: list[str], end: int) -> bool:
    """An echo and its denial: "Hard? Not really." "Tiring, no." The cue is negated."""
    if end >= len(tokens) or tokens[end] not in CLAUSE_BREAKS:
        return False
    rest = tokens[end + 1 :]
    for denial in _DENIALS:
        if tuple(rest[: len(denial)]) == denial:
            after = rest[len(denial) :]
            return not after or after[0] in CLAUSE_BREAKS
    return False


def find_cues(tokens: list[str], taken: set[int] | None = None) -> list[Cue]:
    """Every lexicon cue in ``tokens`` with its adjusted value."""
    lex = lexicon()
    cues: list[Cue] = []
    matched = _match_phrases(tokens, taken or set())
    spans = frozenset(k for start, end, _ in matched for k in range(start, end))
    for start, end, phrase in matched:
        base, kind = lex.cues[phrase]
        if phrase == "weak" and _in_clause(tokens, start, lex.fatigue_weak | lex.body_parts):
            base, kind = 5.0, "fatigue"  # "I feel weak": the patient, not the CR10 anchor
        others = spans - frozenset(range(start, end))
        steps, softened, negated, mild, first = _modifiers(tokens, start, end, others)
        if not negated and _denied_after(tokens, end):
            negated, mild = True, tokens[end + 2 : end + 3] == ["really"]
        score = _adjust(base, kind, steps, softened, negated, mild, phrase)
        if not negated:
            score = _relative(tokens, start, end, base, score)
        words = " ".join(t for t in tokens[first:end] if t not in CLAUSE_BREAKS)
        cues.append(Cue(words, base, kind, score, start, end))
    # "nothing" is a cue on its own ("that was nothing") but a negator before another cue
    # ("nothing too strenuous"); "a lot" after a cue is how much of it, no cue of its own.
    return [
        c
        for i, c in enumerate(cues)
        if not (c.phrase == "nothing" and i + 1 < len(cues) and cues[i + 1].start - c.end <= 2)
        and not (
            i > 0
            and tokens[c.start : c.end] == ["a", "lot"]
            and _how_much_after(tokens, cues[i - 1].end)
        )
    ]


def _describe(cue: Cue) -> str:
    return f"'{cue.phrase}' ({cue.kind}) = {_fmt(round_score(cue.score))}"


def _fmt(value: float) -> str:
    return f"{value:g}"


_CORRECTIONS = frozenset({"no", "actually", "sorry", "mean", "rather", "nah", "wait", "or"})


def _from_ratings(ratings: list[Rating], tokens: list[str]) -> ExertionReading:
    last = ratings[-1]  # a patient who corrects themselves means the later number
    value = last.value
    phrase = last.phrase
    if len(ratings) >= 2:
        prev = ratings[-2]
        between = tokens[prev.end : last.start]
        if abs(prev.value - last.value) <= 1 and not any(t in _CORRECTIONS for t in between):
            # "maybe a 6, maybe a 7": undecided between two neighbours, so the middle
            value = (prev.value + last.value) / 2
            phrase = f"{prev.phrase} ... {last.phrase}"
    value = min(10.0, max(0.0, round(value * 2) / 2))
    return ExertionReading(value, [f"rating '{phrase}' = {_fmt(value)}"])


# The milder words of the Borg CR10 scale itself ("moderate", "light", "very weak").
_SCALE_WORDS = frozenset({"moderate", "light", "weak", "noticeable"})


def _family(kind: str) -> str:
    """Effort and fatigue are one strain (how hard it was); pain and needs add to it."""
    return "effort" if kind in ("effort", "fatigue") else kind


def _combine(cues: list[Cue], contrast: bool, tokens: list[str]) -> ExertionReading:
    lex = lexicon()
    if len(cues) == 2 and (
        "between" in tokens or tokens[cues[0].end : cues[1].start] in (["to"], ["or"])
    ):
        # "between strong and very strong": the middle of the two.
        value = (cues[0].score + cues[1].score) / 2
        return ExertionReading(
            round_score(value), [f"between {_describe(cues[0])} and {_describe(cues[1])}"]
        )
    denied = [c for c in cues if c.phrase.split()[0] in lex.negators]
    bases = [c.base for c in denied]
    if not contrast and len(denied) >= 2 and min(bases) < 3 < max(bases):
        # "not hard, not easy": in the middle
        return ExertionReading(3.0, [f"{_describe(denied[0])} and {_describe(denied[1])}"])
    high = [c for c in cues if c.score > 3]
    low = [c for c in cues if c.score < 3]
    # Pain is read on its own (:mod:`.pain`): it never decides the score when the patient
    # also said how the effort was, and adds at most the point of a second kind of strain.
    hurts = [c for c in cues if is_pain(tokens, c)]
    strain = [c for c in high if c not in hurts]
    if strain:
        top = max(strain, key=lambda c: c.score)
        value = top.score
        evidence = [_describe(top)]
        others = [c for c in high if _family(c.kind) != _family(top.kind) and c is not top]
        near = [c for c in high if c.kind != top.kind and c is not top and c not in others]
        if others:
            value += 1.0
            evidence.append(f"{_describe(others[0])}: +1 (a second kind of strain)")
        elif near:
            # Effort and tiredness together ("really hard, I'm done in"): half a point.
            value += 0.5
            evidence.append(f"{_describe(near[0])}: +0.5 (tired as well)")
        milder = [c for c in cues if c.score <= 3]
        if contrast and milder:
            # What follows "but" is what the patient stresses: "tiring but it was easy" is
            # milder than "easy but tiring".
            turn = next((i for i, t in enumerate(tokens) if t in CONTRAST_WORDS), -1)
            after = top.start < turn < milder[-1].start
            if after and milder[-1].phrase.split()[-1] in _SCALE_WORDS:
                # "heavy but it was moderate", "tired but only a little, just light": the
                # scale's own word after the "but" is the patient's rating.
                rated = milder[-1]
                return ExertionReading(
                    round_score(rated.score),
                    [f"{_describe(rated)}: the scale's word after '{tokens[turn]}' decides"],
                )
            cut = 1.0 if after else 0.5
            cut = max(0.0, min(cut, value - 3.5))  # still over moderate: "tiring but ok" 4
            value -= cut
            evidence.append(f"{_describe(milder[-1])}: -{_fmt(cut)} (set against it)")
        return ExertionReading(round_score(value), evidence)
    said = [c for c in cues if c not in hurts]
    if hurts and not said:
        # Only pain was spoken of: its own value, the rest of the answer says nothing more
        top = max(hurts, key=lambda c: c.score)
        return ExertionReading(round_score(top.score), [_describe(top)])
    apart = [f"{_describe(max(hurts, key=lambda c: c.score))}: read apart"] if hurts else []
    if low:
        lightest = min(low, key=lambda c: c.score)
        return ExertionReading(round_score(lightest.score), [_describe(lightest), *apart])
    return ExertionReading(3.0, [_describe(said[0]), *apart])


class OfflineInterpreter:
    """Rule-based Borg CR10 interpreter: runs locally and sends nothing anywhere."""

    name = "rules"

    def interpret(self, text: str) -> ExertionReading:
        """Score one answer; ``score`` is ``None`` when it says nothing about exertion.

        Pain is read apart: the exertion is read from the answer with its pain words taken
        out (:func:`_exertion_source`), and the pain is reported beside the score.
        """
        tokens = clean_transcript(tokenize(text))
        pain = pain_in(tokens)
        meant, repair = after_repair(_exertion_source(tokens, pain), _says_something)
        reading = _read(meant)
        if repair is not None and reading.score is not None:
            note = f"read after the correction '{repair}'"
            reading = dataclasses.replace(reading, evidence=[note, *reading.evidence])
        return dataclasses.replace(reading, pain=pain.level, body_part=pain.body_part)

    def exertion_text(self, text: str) -> str:
        """The words the exertion is read from (:func:`_exertion_source`), as text."""
        tokens = clean_transcript(tokenize(text))
        return " ".join(_exertion_source(tokens, pain_in(tokens)))


def _exertion_source(tokens: list[str], pain: PainReading) -> list[str]:
    """What the exertion is read from: ``tokens`` without their pain words, or the whole
    answer when nothing but pain is left ("my knee is killing me"). Pain words count as
    exertion only when they are all there is: the older labelled sets score such answers,
    and a ``stop_if_pain`` must act on the answer that reports the pain, not one later."""
    if pain.level == "none":
        return tokens
    rest = _exertion_tokens(tokens)
    return rest if _says_something(rest) else tokens


def pain_in(tokens: list[str]) -> PainReading:
    """The pain an answer reports (:mod:`.pain`), from its cues about the patient."""
    cues = [c for c in find_cues(tokens) if not _about_something_else(tokens, c)]
    part = _body_complaint(tokens)
    if part is not None:
        at = tokens.index(part)
        if any(at < c.start <= at + 5 for c in cues):
            part = None  # "my arm is shaking", "my legs feel like jelly": said what it is
    return read_pain(tokens, cues, complaint=part)


def without_pain_words(text: str) -> str | None:
    """The answer with its pain words taken out (:func:`.pain.without_pain`), or ``None``
    when it reports no pain: "hard work and my knee aches" -> "hard work"."""
    tokens = clean_transcript(tokenize(text))
    if pain_in(tokens).level == "none":
        return None
    return " ".join(_exertion_tokens(tokens))


def _exertion_tokens(tokens: list[str]) -> list[str]:
    """``tokens`` without their pain words, and without a body part complained of with no
    known word ("my shoulder is barking"): what is left to read the exertion from."""
    cues = [c for c in find_cues(tokens) if not _about_something_else(tokens, c)]
    # A sensation said of a body part ("my neck is a bit stiff", "my calves are burning")
    # is pain, and taken out too, unless it is all the answer says: then it is the effort.
    # What is left is read as a whole answer: "mother rate but my shoulder twinges" leaves
    # "mother rate", a short answer whose misheard words are now plain.
    rest = fix_misheard(without_pain(tokens, cues, sensations=True))
    if rest != tokens and _says_something(rest):
        return rest
    if any(is_pain(tokens, c) for c in cues):
        return fix_misheard(without_pain(tokens, cues))
    if cues or _body_complaint(tokens) is None:
        return list(tokens)
    return []  # only a body part complained of: pain, nothing said of the effort


def _says_something(tokens: list[str]) -> bool:
    """A rating or a cue of the lexicon in ``tokens``."""
    return bool(find_ratings(tokens)) or bool(find_cues(tokens))


def _read(tokens: list[str]) -> ExertionReading:
    """The reading of an answer's tokens (the steps in the module doc)."""
    ratings = find_ratings(tokens)
    cues = find_cues(tokens)
    compared = reference_comparison(tokens, cues, ratings)
    if compared is not None:
        return ExertionReading(round_score(compared[0]), [compared[1]])
    if ratings:
        return _from_ratings(ratings, tokens)
    kept = [c for c in cues if not _about_something_else(tokens, c)]
    if len(kept) < len(cues) and all(2.5 <= c.score <= 3.5 for c in kept):
        # The strong words were about the match, the traffic, the grandson; what is
        # left is small talk ("hard to find good tomatoes").
        return ExertionReading(None, [])
    cues = kept
    for relation in (denial_taken_back, symptoms_add_up, dismissed_mild_pain):
        found = relation(tokens, cues)
        if found is not None and not (cues and _off_topic(tokens, cues)):
            return ExertionReading(round_score(found[0]), [found[1]])
    if not cues:
        part = _body_complaint(tokens)
        if part:
            return ExertionReading(4.0, [f"'my {part}' (pain): a body part named = 4"])
        return ExertionReading(None, [])
    if _off_topic(tokens, cues):
        return ExertionReading(None, [])
    contrast = any(t in CONTRAST_WORDS for t in tokens)
    return _combine(cues, contrast, tokens)


def _body_complaint(tokens: list[str]) -> str | None:
    """A body part of the patient's named in a statement ("my shoulder is barking") with no
    known cue: something about it is being reported, most likely discomfort."""
    lex = lexicon()
    if tokens and tokens[-1] == "?":
        return None
    for k, word in enumerate(tokens[1:], 1):
        if tokens[k - 1] == "my" and word in lex.body_parts and word not in _AMBIGUOUS_PARTS:
            rest = tokens[k + 1 : k + 3]
            if not rest or rest[0] in _BODY_VERBS or rest[0] in CLAUSE_BREAKS:
                return word
    return None


_AMBIGUOUS_PARTS = frozenset(
    {"back", "side", "hand", "hands", "foot", "feet", "head", "toe", "toes"}
)  # "my back garden", "on my feet", "on my toes", "off the top of my head"
_BODY_VERBS = frozenset(
    {
        "is",
        "are",
        "feels",
        "feel",
        "felt",
        "has",
        "have",
        "keeps",
        "went",
        "was",
        "does",
        "did",
        "do",
        "will",
        "can",
        "could",
        "started",
        "starts",
        "got",
        "gets",
    }
)

_QUESTION_WORDS = frozenset(
    {
        "what",
        "where",
        "when",
        "who",
        "why",
        "which",
        "is",
        "are",
        "can",
        "do",
        "does",
        "did",
        "will",
        "have",
        "has",
        "shall",
    }
)


def _sentence_bounds(tokens: list[str], i: int) -> tuple[int, int]:
    """(start, end) of the sentence around ``i``: up to ".", "!", "?", ";" or ":"."""
    return span_around(tokens, i, SENTENCE_ENDS)


_CLAUSE_STOPS = CLAUSE_BREAKS | CONTRAST_WORDS


def _clause_of(tokens: list[str], i: int) -> tuple[int, int]:
    """The clause around ``i``: up to punctuation or a "but" ("tiring but the weather is
    lovely" is two clauses)."""
    return span_around(tokens, i, _CLAUSE_STOPS)


def _names_something_else(tokens: list[str], start: int, end: int, cue: Cue) -> bool:
    """An off-topic noun in tokens[start:end], outside the cue and not in a comparison
    ("harder than a game of chess" is about the exercise)."""
    lex = lexicon()
    for k in range(start, end):
        if cue.start <= k < cue.end or tokens[k] not in lex.off_topic_words:
            continue
        if tokens[k] in _IN_THE_ROOM:
            continue  # the robot, the nurse, the music: part of the session
        if any(t in _SIMILE for t in tokens[max(start, cue.end) : k]):
            continue
        return True
    return False


def _about_the_patient(tokens: list[str], start: int, end: int) -> bool:
    """The sentence names the exercise or the patient's body or feelings."""
    lex = lexicon()
    span = tokens[start:end]
    if any(t in lex.exercise_words for t in span):
        return True
    pairs = set(zip(span, span[1:], strict=False))
    if pairs & _SELF_PAIRS:
        return True
    return any(
        span[k] == "my" and span[k + 1] in lex.body_parts and span[k + 2 : k + 3] != [nxt]
        for k in range(len(span) - 1)
        for nxt in (span[k + 2] if k + 2 < len(span) else "",)
        if nxt not in lex.off_topic_words
    )  # "my knee", not "my back garden"


def _about_something_else(tokens: list[str], cue: Cue) -> bool:
    """A cue that describes something other than the exercise: "a terrible match", "the
    traffic was a nightmare", "my grandson is exhausting", "hard to find good tomatoes",
    "I hate this weather, it's awful"."""
    lex = lexicon()
    if cue.kind == "need" and _asked_for(tokens, cue):
        return True  # "can we stop", "could we have a break": a request, not how hard it was
    if cue.phrase.split()[-1] in _TO_ADJECTIVES and tokens[cue.end : cue.end + 1] == ["to"]:
        verb = tokens[cue.end + 1] if cue.end + 1 < len(tokens) else ""
        if verb and verb not in lex.exertion_verbs and verb != "be":
            return True
    s_start, s_end = _sentence_bounds(tokens, cue.start)
    sentence = tokens[s_start : s_end + 1]
    after = tokens[cue.end] if cue.end < len(tokens) else ""
    if after in _PERIODS and not any(t in lex.exercise_words for t in sentence):
        return True  # "a hard week", "a tough time getting here", "lovely day"
    if (
        sentence[-1:] == ["?"]
        and any(t in ("you", "your") for t in sentence)
        and not any(t in ("i", "me", "my") for t in sentence)
    ):
        return True  # "Are you tired?" "Do you find it easy?": asked of the robot
    if _about_the_patient(tokens, s_start, s_end):
        return False
    c_start, c_end = _clause_of(tokens, cue.start)
    if _names_something_else(tokens, c_start, c_end, cue):
        return True
    # "..., it's awful": a pronoun standing for the noun of the clause before.
    if c_start > s_start and tokens[c_start] in _PRONOUNS:
        p_start, p_end = _clause_of(tokens, c_start - 2)
        return _names_something_else(tokens, p_start, p_end, cue)
    return False


_REQUESTS = frozenset(
    {("can", "we"), ("could", "we"), ("shall", "we"), ("can", "i"), ("could", "i")}
    | {("may", "i"), ("do", "we"), ("are", "we"), ("will", "we")}
)


def _asked_for(tokens: list[str], cue: Cue) -> bool:
    """A need said as a request or a question back ("can we stop", "could we have a break",
    "are we nearly done"): what the patient wants, not how the exercise felt."""
    start = max(0, cue.end - len(cue.phrase.split()) - 3)
    window = tokens[start : cue.start + 2]
    return any(pair in _REQUESTS for pair in zip(window, window[1:], strict=False))


_SIMILE = frozenset({"than", "like", "as"})
_IN_THE_ROOM = frozenset({"robot", "screen", "nurse", "doctor", "music", "song", "radio", "name"})
_PRONOUNS = frozenset({"it", "he", "she", "they"})
_TO_ADJECTIVES = frozenset(
    {
        "hard",
        "difficult",
        "tough",
        "easy",
        "impossible",
        "tricky",
        "lovely",
        "nice",
        "good",
        "great",
    }
)
_PERIODS = frozenset(
    {
        "week",
        "weeks",
        "day",
        "days",
        "time",
        "year",
        "years",
        "month",
        "morning",
        "night",
        "afternoon",
        "evening",
        "life",
        "weekend",
    }
)
_SELF_PAIRS = frozenset(
    {
        ("i", "am"),
        ("i", "feel"),
        ("i", "felt"),
        ("i", "found"),
        ("i", "look"),
        ("i", "looked"),
        ("i", "seem"),
        ("i", "was"),
        ("i", "could"),
        ("i", "can"),
        ("i", "need"),
        ("for", "me"),
        ("me", "out"),
    }
)


def _describes(tokens: list[str], cue: Cue, k: int) -> bool:
    """The cue is said of the noun at ``k``: "a nice robot", "the nurse was lovely"; not
    "the robot made it easy"."""
    if cue.end <= k <= cue.end + 1:
        return True
    c_start, _ = _clause_of(tokens, cue.start)
    return c_start <= k < cue.start and "it" not in tokens[k : cue.start]


def _off_topic(tokens: list[str], cues: list[Cue]) -> bool:
    """Only mild cues (fine, lovely, light) in an answer about something else, or in a
    question to the robot: "The weather is lovely", "Is lunch good today?"."""
    lex = lexicon()
    if any(c.score > 3.5 or c.score < 1.5 or c.kind in ("pain", "fatigue", "need") for c in cues):
        return False
    elsewhere = any(
        t in lex.off_topic_words
        and not any(w in _SIMILE for w in tokens[_clause_of(tokens, k)[0] : k])
        and (t not in _IN_THE_ROOM or any(_describes(tokens, c, k) for c in cues))
        for k, t in enumerate(tokens)
    )  # "easier than walking the dog" is about the exercise
    question = bool(tokens) and tokens[-1] == "?" and tokens[0] in _QUESTION_WORDS
    return elsewhere or question
