"""How a discrete state code is shown to an agent: the code itself, one-hot, or scaled."""

from __future__ import annotations

from typing import Literal

import numpy as np
from gymnasium import spaces

from ..compile import CompiledModel

__all__ = ["ObservationKind", "ObservationEncoder", "OBSERVATION_KINDS"]

ObservationKind = Literal["discrete", "one_hot", "scaled"]
OBSERVATION_KINDS: tuple[str, ...] = ("discrete", "one_hot", "scaled")


class ObservationEncoder:
    """Turns state codes into observations of one kind, singly or in batches.

    ``one_hot`` concatenates one one-hot block per feature (sum of cardinalities wide, 33
    for the paper's state) rather than one-hot over the product space (648 wide): the
    network then sees each feature separately and can generalise across their combinations.
    ``scaled`` gives each feature's code divided by its largest code, in [0, 1].
    """

    def __init__(self, model: CompiledModel, kind: ObservationKind) -> None:
        if kind not in OBSERVATION_KINDS:
            raise ValueError(f"unknown observation kind {kind!r}")
        self.kind = kind
        self.card = np.asarray(model.state.card, dtype=np.int64)
        self.stride = np.asarray(model.state.stride, dtype=np.int64)
        self.n_states = int(model.state.n_states)
        self._offset = np.concatenate([[0], np.cumsum(self.card)[:-1]]).astype(np.int64)
        self._scale = np.maximum(self.card - 1, 1).astype(np.float32)
        self.space: spaces.Space[object]
        if kind == "discrete":
            self.space = spaces.Discrete(self.n_states)
        elif kind == "one_hot":
            self.space = spaces.Box(0.0, 1.0, shape=(int(self.card.sum()),), dtype=np.float32)
        else:
            self.space = spaces.Box(0.0, 1.0, shape=(int(self.card.size),), dtype=np.float32)

    def features(self, codes: np.ndarray) -> np.ndarray:
        """Per-feature codes [N, F] of state codes [N] (mixed radix, first feature slowest)."""
        codes = np.asarray(codes, dtype=np.int64).reshape(-1, 1)
        return (codes // self.stride) % self.card  # type: ignore[no-any-return]

    def encode_batch(self, codes: np.ndarray) -> np.ndarray:
        """Observations of state codes [N] for the vector kinds, float32 [N, width]."""
        feats = self.features(codes)
        if self.kind == "scaled":
            return (feats.astype(np.float32) / self._scale).astype(np.float32)
        if self.kind == "one_hot":
            out = np.zeros((feats.shape[0], int(self.card.sum())), dtype=np.float32)
            rows = np.arange(feats.shape[0])[:, None]
            out[rows, feats + self._offset] = 1.0
            return out
        return np.asarray(codes, dtype=np.int64)

    def encode(self, code: int) -> int | np.ndarray:
        """The observation of one state code."""
        if self.kind == "discrete":
            return int(code)
        return self.encode_batch(np.array([code]))[0]

    def terminal(self) -> int | np.ndarray:
        """A placeholder observation after the last set (never acted on)."""
        return self.encode(0)
