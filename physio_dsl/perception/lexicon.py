"""Words and phrases patients use about exertion, each with a Borg CR10 value and a kind.

Values follow the CR10 anchors: nothing at all 0, very very light 0.5, very light 1,
light 2, moderate 3, somewhat hard 4, hard 5, very hard 7, maximal 10. A bare word has its
plain value ("hard" 5); modifiers ("very", "a bit") and negation move it (see
:mod:`physio_dsl.perception.offline`). Phrases are written as the tokenizer sees them:
contractions expanded ("can't" -> "can not"), lower case.

Kinds: ``effort`` (how hard the exercise was, or whether more could be done), ``pain``,
``fatigue``, ``need`` (a rest, a drink, to stop) and ``neutral`` (fine, okay). Two high
cues of different kinds add up: "still painful and I could do with a drink" is worse than
either alone.
"""

from __future__ import annotations

__all__ = ["CUES", "INTENSIFIERS", "ATTENUATORS", "NEGATORS", "MILD_NEGATION", "MAX_PHRASE"]


def _many(words: str, value: float, kind: str) -> dict[str, tuple[float, str]]:
    return {w.strip(): (value, kind) for w in words.split("|")}


CUES: dict[str, tuple[float, str]] = {
    # --- CR10 anchors and the extremes
    **_many(
        "nothing at all|no effort|no effort at all|no exertion|no exertion at all", 0.0, "effort"
    ),
    **_many(
        "did not feel anything|did not feel a thing|barely noticed|hardly noticed|"
        "barely felt|hardly felt|nothing",
        0.5,
        "effort",
    ),
    **_many(
        "maximal|maximum|max|the hardest|hardest|as hard as it gets|the worst|worst", 10.0, "effort"
    ),
    # --- light side
    **_many(
        "effortless|piece of cake|doddle|a doddle|walk in the park|child s play|"
        "could keep going|could go on forever|could keep going for ages|"
        "loads more|lots more|many more",
        1.0,
        "effort",
    ),
    **_many(
        "easy|easier|light|lighter|comfortable|easy going|gentle|lovely|"
        "could do more|could have done more|could do a few more|could do some more|"
        "could have done a few more|could manage more|could be harder|"
        "could have been harder|not enough",
        2.0,
        "effort",
    ),
    # --- neutral
    **_many(
        "fine|okay|ok|alright|all right|good|great|not bad|manageable|so so|moderate|"
        "no problem|no problems|decent|average|normal|steady|medium|reasonable|"
        "comfortable enough|just right|about right",
        3.0,
        "neutral",
    ),
    # --- hard side
    **_many("challenging|uncomfortable|stiff|effortful", 4.5, "effort"),
    **_many(
        "hard|harder|difficult|tough|tougher|heavy|heavier|hard work|hard going|"
        "heavy going|tough going|strenuous|demanding|a lot|a struggle|struggle|"
        "a workout|bad|burning|burns|intense",
        5.0,
        "effort",
    ),
    **_many(
        "struggling|struggled|awful|terrible|horrible|punishing|gruelling|grueling", 6.0, "effort"
    ),
    **_many("too much|too many", 7.0, "effort"),
    **_many(
        "a killer|killer|could not do any more|can not do any more|could not do more|"
        "can not do more|had to stop|could not finish|can not go on|could not go on|"
        "could not carry on|can not carry on",
        8.0,
        "effort",
    ),
    **_many(
        "brutal|unbearable|impossible|could not do another|can not do another|"
        "could not do one more|can not do one more",
        9.0,
        "effort",
    ),
    # --- pain
    **_many(
        "twinge|twinged|twinges|twinging|pulled|pulling|tender|sore|aching|ache|aches", 5.0, "pain"
    ),
    **_many("painful|pain|hurt|hurts|hurting|hurted|sharp pain|stinging", 6.0, "pain"),
    **_many("agony|agonising|agonizing|excruciating", 9.0, "pain"),
    # --- fatigue
    **_many(
        "tired|tiring|weak|weary|shaking|shaky|sweating|sweaty|puffed|tiresome|fatigued",
        5.0,
        "fatigue",
    ),
    **_many("out of breath|breathless|worn|drained|wobbly", 6.0, "fatigue"),
    **_many(
        "exhausted|exhausting|knackered|shattered|worn out|wiped out|done for|dead tired|beat",
        7.0,
        "fatigue",
    ),
    # --- needs
    **_many(
        "need a drink|could do with a drink|need some water|drink of water|"
        "need water|give me a minute|give me a moment|need a minute|need a moment|"
        "catch my breath",
        5.0,
        "need",
    ),
    **_many(
        "need a rest|need a break|have a break|have a rest|take a break|take a rest|"
        "could do with a rest|could do with a break|need to rest|stop for a bit",
        6.0,
        "need",
    ),
    **_many("need to stop|want to stop|can we stop|could we stop|stop now", 7.0, "need"),
}

MAX_PHRASE = max(len(p.split()) for p in CUES)

# Steps away from moderate (3): one step is +2 for effort up to "hard", +1 otherwise, and -1
# below moderate (so "very hard" = 7, "very painful" = 7, "very light" = 1).
INTENSIFIERS: dict[str, float] = {
    "very": 1.0,
    "really": 1.0,
    "so": 1.0,
    "too": 1.0,
    "super": 1.0,
    "real": 1.0,
    "properly": 1.0,
    "seriously": 1.0,
    "terribly": 1.0,
    "awfully": 1.0,
    "proper": 1.0,
    "extremely": 2.0,
    "incredibly": 2.0,
    "absolutely": 1.5,
    "totally": 1.5,
    "utterly": 2.0,
    "exceptionally": 2.0,
    "pretty": 0.5,
    "rather": 0.5,
    "bloody": 1.0,
    "dead": 1.0,
    "quite": 0.0,
    "fairly": 0.0,
}
# Words that soften a cue towards moderate: "a bit tired" = 4, "a little difficult" = 4.
ATTENUATORS = frozenset(
    {
        "bit",
        "little",
        "slightly",
        "somewhat",
        "mildly",
        "touch",
        "kind",
        "sort",
        "kinda",
        "sorta",
        "tad",
        "mostly",
    }
)
NEGATORS = frozenset({"not", "never", "no", "nothing", "without", "neither", "nor"})
# "not too bad", "not that hard", "not very difficult": moderate rather than easy.
MILD_NEGATION = frozenset({"too", "that", "very", "so", "overly", "terribly", "really"})
