"""Rules first, labelled neighbours where the rules are unsure: the ``embed`` backend.

The rules (:mod:`.offline`) stay authoritative for what they read reliably: a rating the
patient gave ("7 out of 10"), a CR10 anchor, any single cue. The sentence embedding
(:mod:`.embed`) is asked in two places, where leave-one-file-out over the development sets
showed the rules to be weakest:

- **the rules abstain** (no cue they know): off by default. With ``rescue_margin`` set,
  the answer is scored from its nearest labelled answers when it is that much closer to
  on-topic answers than to off-topic ones; measured, it bought nothing and cost abstains;
- **the rules combined several cues** ("tough, and my knee hurts"): their sum is averaged
  with the neighbours' score (``blend``), which moderates the add-ups that overshoot.

Every reading says which path it took in its evidence. The pain is always the rules'
(:mod:`.pain`): the neighbours' labels are exertion scores and say nothing about pain, and
they are asked about the answer without its pain words, as the rules read it.
"""

from __future__ import annotations

import dataclasses

from .offline import OfflineInterpreter, find_cues, round_score
from .reading import ExertionReading
from .text import tokenize

__all__ = ["HybridInterpreter"]


class HybridInterpreter:
    """The offline rules with a wordllama nearest-neighbour reader behind them."""

    name = "embed"

    def __init__(
        self,
        *,
        rescue_margin: float | None = None,
        blend: float = 0.5,
        exclude: frozenset[str] = frozenset(),
    ) -> None:
        """Args:
        rescue_margin: how much nearer (mean cosine of the 3 nearest) an answer the
            rules abstain on must be to on-topic than to off-topic answers to be scored;
            ``None`` (default): never. Leave-one-file-out, 0.25 scored 2 of 118
            off-topic answers and gained no exact one; 0.45 rescued "easy come, easy go".
        blend: weight of the neighbours' score in a multi-cue reading (0: rules alone).
        exclude: development files left out of the index (leave-one-file-out).
        """
        self.rules = OfflineInterpreter()
        self.rescue_margin = rescue_margin
        self.blend = blend
        self.exclude = exclude

    def interpret(self, text: str) -> ExertionReading:
        """Score one answer; ``score`` is ``None`` when it says nothing about exertion."""
        reading = self.rules.interpret(text)
        if reading.evidence and reading.evidence[0].startswith("rating"):
            return reading
        several = len(reading.evidence) > 1
        if reading.score is not None and not several:
            return reading
        from .embed import default_index

        # The neighbours read what the rules read exertion from: the answer without its
        # pain words, so pain moves the score no more through them than through the rules.
        near = default_index(self.exclude).query(self.rules.exertion_text(text))
        like = f"nearest labelled answers: {near.score:.1f} (closest {near.nearest!r})"
        if reading.score is None:
            if (
                self.rescue_margin is None
                or near.margin < self.rescue_margin
                or find_cues(tokenize(text))
            ):
                return reading  # cues the rules judged off-topic ("easy come, easy go") stay so
            return dataclasses.replace(reading, score=round_score(near.score), evidence=[like])
        value = (1 - self.blend) * reading.score + self.blend * near.score
        evidence = [*reading.evidence, f"averaged with {like}"]
        return dataclasses.replace(reading, score=round_score(value), evidence=evidence)
