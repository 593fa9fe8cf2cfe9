"""Where a live session's server listens, and the rule that keeps it off an open network.

Standard library only: ``physio serve``'s options take their defaults from here without
loading the server.
"""

from __future__ import annotations

import ipaddress
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import PhysioError

__all__ = ["DEFAULT_HOST", "DEFAULT_HEARTBEAT", "Network", "check_network"]

DEFAULT_HOST = "127.0.0.1"
DEFAULT_HEARTBEAT = 15.0  # seconds between heartbeats to WebSocket clients


@dataclass(frozen=True)
class Network:
    """Where the server listens and how: host, port, TLS files, heartbeat."""

    host: str = DEFAULT_HOST
    port: int = 0
    certfile: Path | None = None
    keyfile: Path | None = None
    insecure_lan: bool = False
    heartbeat: float = DEFAULT_HEARTBEAT
    tokens: dict[str, str] = field(default_factory=dict)  # role -> token (default: new)

    @property
    def tls(self) -> bool:
        """True when the server speaks TLS (wss://, https://)."""
        return self.certfile is not None


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_network(net: Network) -> None:
    """Refuse what would expose a session to the clinic network unprotected.

    Raises:
        PhysioError: a non-loopback host without TLS (and without ``insecure_lan``), one
            TLS file without the other, or a TLS file that cannot be read.
    """
    if (net.certfile is None) != (net.keyfile is None):
        raise PhysioError("TLS needs both --certfile and --keyfile")
    if net.certfile is None and not _loopback(net.host) and not net.insecure_lan:
        raise PhysioError(
            f"--host {net.host} is not a loopback address: give --certfile and --keyfile "
            "(wss://, the session's tokens and the patient's answers encrypted), or "
            "--insecure-lan if this network is trusted"
        )
    for path in (net.certfile, net.keyfile):
        if path is not None and not Path(path).is_file():
            raise PhysioError(f"cannot read the TLS file {path}")
