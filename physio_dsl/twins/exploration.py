"""The twin of a behaviour policy's exploration: each action's probability, by hand.

Written from the rule the plan schema documents (``explore.epsilon``: with that chance an
adjustment drawn uniformly among those the safety limits allow, else the policy's own),
not from the kernel, so the tests can hold the logged probabilities against it.
"""

from __future__ import annotations

__all__ = ["action_probabilities"]


def action_probabilities(
    allowed: list[bool], chosen: int, epsilon: float, uniform: bool = False
) -> list[float]:
    """The probability of every action when a policy that picks ``chosen`` (or, with
    ``uniform``, any action alike) explores with ``epsilon`` among the ``allowed`` ones.

    With no action allowed there is nothing to explore: the policy's own probabilities.
    """
    n = len(allowed)
    own = [1.0 / n] * n if uniform else [1.0 if b == chosen else 0.0 for b in range(n)]
    k = sum(1 for ok in allowed if ok)
    if k == 0:
        return own
    return [(1.0 - epsilon) * own[b] + (epsilon / k if allowed[b] else 0.0) for b in range(n)]
