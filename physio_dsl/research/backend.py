"""Where independent pieces of work run: in this process, or as Ray tasks on a cluster.

Both backends run the same module-level function on the same arguments and return the
results in the order given, so the numbers do not depend on the backend.

The Ray backend connects to the cluster named by ``--address`` or ``RAY_ADDRESS`` (a
``ray start --head`` on some machine; see docs/scaling.md), or starts a local instance
for the run (bound to 127.0.0.1, no dashboard), and shuts it down at the end.
"""

from __future__ import annotations

import os
import resource
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, Protocol, TypeVar

from ..errors import PhysioError

__all__ = ["Backend", "LocalBackend", "RayBackend", "open_backend", "BACKENDS", "peak_rss_mb"]

BACKENDS = ("local", "ray")
T = TypeVar("T")


def peak_rss_mb() -> float:
    """This process's peak resident memory so far, in MiB (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


class Backend(Protocol):
    """Runs ``fn`` over items; results in item order."""

    name: str

    def map(self, fn: Callable[..., T], items: Sequence[Any]) -> list[T]:
        """``[fn(item) for item in items]``, perhaps in parallel."""
        ...

    def imap(self, fn: Callable[..., T], items: Sequence[Any], window: int) -> Iterator[T]:
        """The results of ``fn`` over items, in order, with at most ``window`` in flight."""
        ...


class LocalBackend:
    """Everything in this process, one item after the other."""

    name = "local"

    def map(self, fn: Callable[..., T], items: Sequence[Any]) -> list[T]:
        """``[fn(item) for item in items]``."""
        return [fn(item) for item in items]

    def imap(self, fn: Callable[..., T], items: Sequence[Any], window: int) -> Iterator[T]:
        """One result at a time (bounded memory)."""
        for item in items:
            yield fn(item)


class RayBackend:
    """Ray tasks, one per item, on a running cluster or a local instance."""

    name = "ray"

    def __init__(self, address: str | None = None) -> None:
        try:
            import ray
        except ImportError:
            raise PhysioError(
                "--backend ray needs Ray: pip install 'physio-dsl[research]'"
            ) from None
        self._ray = ray
        self._remote: dict[Callable[..., Any], Any] = {}
        target = address or os.environ.get("RAY_ADDRESS") or None
        self.started_locally = target is None
        self.address = target or "local"
        if ray.is_initialized():
            self._owns = False
            return
        self._owns = True
        env = {"env_vars": {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}}
        try:
            if target is None:
                ray.init(
                    include_dashboard=False,
                    _node_ip_address="127.0.0.1",
                    log_to_driver=False,
                    configure_logging=False,
                    runtime_env=env,
                )
            else:
                ray.init(address=target, log_to_driver=False, runtime_env=env)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise PhysioError(
                f"cannot start or reach the Ray cluster {self.address}: {exc}"
            ) from None

    def _task(self, fn: Callable[..., Any]) -> Any:
        if fn not in self._remote:
            self._remote[fn] = self._ray.remote(num_cpus=1)(fn)
        return self._remote[fn]

    def map(self, fn: Callable[..., T], items: Sequence[Any]) -> list[T]:
        """One Ray task per item; waits for all."""
        task = self._task(fn)
        return list(self._ray.get([task.remote(item) for item in items]))

    def imap(self, fn: Callable[..., T], items: Sequence[Any], window: int) -> Iterator[T]:
        """Ray tasks with at most ``window`` in flight; results in item order."""
        task = self._task(fn)
        pending: list[Any] = []
        for item in items:
            pending.append(task.remote(item))
            if len(pending) >= max(1, window):
                yield self._ray.get(pending.pop(0))
        while pending:
            yield self._ray.get(pending.pop(0))

    @property
    def cpus(self) -> int:
        """CPUs the cluster offers."""
        return int(self._ray.cluster_resources().get("CPU", 1))

    def shutdown(self) -> None:
        """Shut down the connection (and the local instance, if this backend started it)."""
        if self._owns and self._ray.is_initialized():
            self._ray.shutdown()


@contextmanager
def open_backend(name: str, address: str | None = None) -> Iterator[LocalBackend | RayBackend]:
    """The backend ``name`` (local or ray), shut down on leaving."""
    if name == "local":
        yield LocalBackend()
        return
    if name != "ray":
        raise PhysioError(f"unknown backend '{name}' (one of: {', '.join(BACKENDS)})")
    backend = RayBackend(address)
    try:
        yield backend
    finally:
        backend.shutdown()
