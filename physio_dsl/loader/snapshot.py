"""A check of many files that treats them as a snapshot: each file read, each folder searched once.

``physio validate`` checks folders of documents that name one another: each of ten plans and
twenty policies reads the patients and patterns it names, and looks every id up in a patient
library by reading each file there, so one run read 46 files 654 times. Inside
:func:`snapshot` a result computed for a key is remembered until the block ends; outside it
(a long-lived TUI or runtime, where a file may change between two loads) nothing is.
Failures are never remembered: a bad file is read again, and reported in full, each time.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, TypeVar

__all__ = ["remembered", "snapshot"]

T = TypeVar("T")

_MEMO: ContextVar[dict[Hashable, Any] | None] = ContextVar("physio_snapshot", default=None)


@contextmanager
def snapshot() -> Iterator[None]:
    """Remember what :func:`remembered` computes until the block ends (nested: the outer
    block's memory is kept)."""
    if _MEMO.get() is not None:
        yield
        return
    token = _MEMO.set({})
    try:
        yield
    finally:
        _MEMO.reset(token)


def remembered(key: Hashable, compute: Callable[[], T]) -> T:
    """``compute()``, once per ``key`` inside :func:`snapshot`; every call outside it."""
    memo = _MEMO.get()
    if memo is None:
        return compute()
    if key not in memo:
        memo[key] = compute()
    result: T = memo[key]
    return result
