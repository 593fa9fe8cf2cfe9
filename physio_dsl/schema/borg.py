"""The Borg CR10 words: how the robot asks, and one table from a score to what it is called.

Every place that puts a score into words (the session walkthrough and the TUI, the robot's
fallback answer, the simulated patients' answer bands, report.md) reads it from here, so a
score is called the same everywhere; the robot's ways of asking for a score are declared
here too, so ``physio show`` lists the questions the session asks.
A score takes the words of the nearest CR10 anchor (0 nothing at all, 0.5 very, very light,
1 very light, 2 light, 3 moderate, 4 somewhat hard, 5 hard, 7 very hard, 10 maximal); a
score half-way between two anchors takes the lower one's words. So 1.8 is "light", like the
shipped patient profiles' band up to 2.5, and 6 (between hard and very hard) is "hard".
"""

__all__ = [
    "ASK_AGAIN",
    "BORG_MAX",
    "BORG_MIN",
    "BORG_CR10",
    "BORG_ANCHORS",
    "BORG_WORDS",
    "EXERTION_QUESTIONS",
    "borg_words",
    "on_borg_scale",
]

# The scale's ends: every score a document, a log, a message or an answer holds lies in them.
BORG_MIN = 0.0
BORG_MAX = 10.0


def on_borg_scale(score: float) -> bool:
    """Whether ``score`` lies on the Borg CR10 scale, 0-10 (NaN does not)."""
    return BORG_MIN <= score <= BORG_MAX


# How the robot asks for a score after a set; each block gets one, picked stably per session
# (physio_dsl.session.wording.question_text), so the patient is not asked the same way every
# time. The answer is read as a Borg CR10 score.
EXERTION_QUESTIONS: tuple[str, ...] = (
    "How did you find that exercise?",
    "How did that feel for you?",
    "How hard was that, from nothing at all to maximal?",
    "How are you finding it so far?",
    "How did you find those sets?",
    "Was that okay for you? How did it feel?",
)
# Before a question asked again, when the answer could not be read.
ASK_AGAIN = "Sorry, I did not catch that."

# (highest score with these words, words), in order; the last band ends at 10.
BORG_CR10: tuple[tuple[float, str], ...] = (
    (0.25, "nothing at all"),
    (0.75, "very, very light"),
    (1.5, "very light"),
    (2.5, "light"),
    (3.5, "moderate"),
    (4.5, "somewhat hard"),
    (6.0, "hard"),
    (8.5, "very hard"),
    (10.0, "maximal"),
)

# The CR10 anchors (score, words) the bands are centred on.
BORG_ANCHORS: tuple[tuple[float, str], ...] = (
    (0.0, "nothing at all"),
    (0.5, "very, very light"),
    (1.0, "very light"),
    (2.0, "light"),
    (3.0, "moderate"),
    (4.0, "somewhat hard"),
    (5.0, "hard"),
    (7.0, "very hard"),
    (10.0, "maximal"),
)


# The table's words, lowest first: what a simulated patient's answer band is named by.
BORG_WORDS: tuple[str, ...] = tuple(words for _, words in BORG_CR10)


def borg_words(score: float) -> str:
    """The Borg CR10 words for ``score`` (0-10): those of the nearest anchor."""
    for up_to, words in BORG_CR10:
        if score <= up_to + 1e-9:
            return words
    return BORG_CR10[-1][1]
