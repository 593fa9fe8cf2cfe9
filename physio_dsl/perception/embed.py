"""Sentence embeddings from ``wordllama`` and a nearest-neighbour reader over labelled answers.

``wordllama`` (an optional dependency, the ``perception`` extra) ships its 256-dimension
token embeddings (``weights/l2_supercat_256.safetensors``) and its tokenizer
(``tokenizers/l2_supercat_tokenizer_config.json``) inside its wheel. Its own ``load()`` looks
for the tokenizer in a folder that does not exist (``tokenizer/``) and then goes to
huggingface.co, and importing the package reconfigures the root logger. So the two files
are opened here directly, from the installed package folder, with the libraries wordllama
itself reads them with (``safetensors``, ``tokenizers``), and pooled the way
``WordLlamaInference.embed`` pools them (mean of the token vectors, then unit length).
Nothing is downloaded; nothing is imported until the first answer is embedded.

The labelled answers are the development sets (``data/pe_examples.csv``, generated from
``perception/*.csv``, see :mod:`.examples`). :class:`EmbeddingIndex` holds their unit
vectors and answers two questions about a new answer: a score (similarity-weighted mean of
the ``k`` nearest on-topic labels) and how much closer it is to on-topic answers than to
off-topic ones (the abstain margin).
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "EmbeddingIndex",
    "EmbeddingUnavailable",
    "Neighbours",
    "available",
    "default_index",
    "encoder",
]

_WEIGHTS = Path("weights") / "l2_supercat_256.safetensors"
_TOKENIZER = Path("tokenizers") / "l2_supercat_tokenizer_config.json"


class EmbeddingUnavailable(RuntimeError):
    """wordllama (or its weight files) is not installed: use the rules alone."""


def _package_folder() -> Path:
    try:
        spec = importlib.util.find_spec("wordllama")
    except (ImportError, ValueError):
        spec = None
    if spec is None or spec.origin is None:
        raise EmbeddingUnavailable(
            "wordllama is not installed (pip install 'physio-dsl[perception]')"
        )
    return Path(spec.origin).parent


def available() -> bool:
    """True when wordllama and its shipped weight and tokenizer files are installed."""
    try:
        folder = _package_folder()
        import safetensors  # noqa: F401
        import tokenizers  # noqa: F401
    except (EmbeddingUnavailable, ImportError):
        return False
    return (folder / _WEIGHTS).is_file() and (folder / _TOKENIZER).is_file()


class Encoder:
    """wordllama's token table and tokenizer: text in, unit vectors out."""

    def __init__(self, folder: Path) -> None:
        import numpy as np
        from safetensors import safe_open
        from tokenizers import Tokenizer

        with safe_open(str(folder / _WEIGHTS), framework="np", device="cpu") as f:
            self._table = np.ascontiguousarray(f.get_tensor("embedding.weight"), dtype=np.float32)
        self._tokenizer = _unpadded(Tokenizer.from_file(str(folder / _TOKENIZER)))

    def embed(self, texts: list[str]) -> np.ndarray:
        """One unit-length row per text (the mean of its token vectors)."""
        import numpy as np

        out = np.zeros((len(texts), self._table.shape[1]), dtype=np.float32)
        encoded = self._tokenizer.encode_batch(list(texts), add_special_tokens=False)
        for row, enc in enumerate(encoded):
            ids = [i for i in enc.ids if 0 <= i < self._table.shape[0]]
            if not ids:
                continue
            vec = self._table[ids].mean(axis=0)
            norm = float(np.linalg.norm(vec))
            if norm > 0:
                out[row] = vec / norm
        return out


def _unpadded(tokenizer: Any) -> Any:
    """What encodes ``tokenizer``'s text with no padding or truncation, on tokenizers 0.2x and 1.x.

    tokenizers 1.0 moved encoding to an immutable ``Tokenizer.compile()`` and made padding
    and truncation properties (``no_padding()``, ``no_truncation()`` and
    ``Tokenizer.encode_batch`` are gone); 0.2x has no ``compile``. Both give an object with
    ``encode_batch(texts, add_special_tokens=...)`` returning encodings with ``.ids``, which
    is all :meth:`Encoder.embed` uses. wordllama's file sets neither padding nor
    truncation; they are switched off anyway, since a padded batch would add pad-token
    vectors to the mean.
    """
    compile_ = getattr(tokenizer, "compile", None)
    if compile_ is not None:  # tokenizers >= 1.0
        tokenizer.padding = None
        tokenizer.truncation = None
        return compile_()
    tokenizer.no_padding()  # tokenizers 0.2x
    tokenizer.no_truncation()
    return tokenizer


@lru_cache(maxsize=1)
def encoder() -> Encoder:
    """The encoder, loaded once per process (about 0.3 s).

    Raises:
        EmbeddingUnavailable: wordllama or its files are missing.
    """
    folder = _package_folder()
    if not (folder / _WEIGHTS).is_file() or not (folder / _TOKENIZER).is_file():
        raise EmbeddingUnavailable(f"wordllama at {folder} has no {_WEIGHTS} / {_TOKENIZER}")
    try:
        return Encoder(folder)
    except ImportError as exc:
        raise EmbeddingUnavailable(f"wordllama's dependencies are missing: {exc}") from None


@dataclass(frozen=True)
class Neighbours:
    """What the labelled answers nearest to a new one say."""

    score: float
    """Similarity-weighted mean label of the ``k`` nearest on-topic answers."""
    margin: float
    """Mean similarity of the 3 nearest on-topic answers minus that of the 3 nearest
    off-topic ones: below the abstain threshold, the answer reads as off-topic."""
    nearest: str
    """The nearest on-topic answer, for the evidence."""
    nearest_label: float


class EmbeddingIndex:
    """Unit vectors of labelled answers, and a k-nearest-neighbour reader over them."""

    def __init__(
        self,
        texts: list[str],
        labels: list[float | None],
        *,
        k: int = 10,
        power: float = 8.0,
    ) -> None:
        import numpy as np

        vectors = encoder().embed(texts)
        on = np.array([lab is not None for lab in labels])
        self._on = vectors[on]
        self._off = vectors[~on]
        self._labels = np.array([lab for lab in labels if lab is not None], dtype=np.float64)
        self._texts = [t for t, lab in zip(texts, labels, strict=True) if lab is not None]
        self.k = k
        self.power = power

    def query(self, text: str) -> Neighbours:
        """Score and abstain margin for one answer."""
        import numpy as np

        vec = encoder().embed([text])[0]
        sim_on = self._on @ vec
        k = min(self.k, len(sim_on))
        top = np.argpartition(-sim_on, k - 1)[:k]
        weights = np.maximum(sim_on[top], 0.0) ** self.power + 1e-9
        score = float((weights * self._labels[top]).sum() / weights.sum())
        near_on = float(np.sort(sim_on)[-3:].mean())
        sim_off = self._off @ vec if len(self._off) else np.zeros(1)
        near_off = float(np.sort(sim_off)[-3:].mean())
        best = int(top[np.argmax(sim_on[top])])
        return Neighbours(score, near_on - near_off, self._texts[best], float(self._labels[best]))


def _rows(exclude: frozenset[str]) -> tuple[list[str], list[float | None]]:
    from .examples import labelled_examples

    kept = [(text, label) for source, label, text in labelled_examples() if source not in exclude]
    return [t for t, _ in kept], [lab for _, lab in kept]


@lru_cache(maxsize=8)
def default_index(exclude: frozenset[str] = frozenset()) -> EmbeddingIndex:
    """The index over the shipped development answers, built once (about 0.1 s).

    Args:
        exclude: source files (``pe_dev_g``, ...) to leave out, for leave-one-file-out.
    """
    texts, labels = _rows(exclude)
    return EmbeddingIndex(texts, labels)
