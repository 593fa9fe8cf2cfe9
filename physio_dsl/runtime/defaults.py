"""What a live session does when ``physio serve`` is given no option for it.

Written once here, for :class:`~.server.Network`, :class:`~.session.Pacing` and the
command's options (whose ``--help`` shows them); it imports nothing, so declaring the
command loads none of the runtime.
"""

from __future__ import annotations

__all__ = ["HOST", "HEARTBEAT_S", "MIN_CONFIDENCE"]

# The address the server listens on: loopback, so nothing leaves the machine unasked.
HOST = "127.0.0.1"
# Seconds between heartbeats to WebSocket clients (0: none).
HEARTBEAT_S = 15.0
# A recognised answer below this confidence is asked again.
MIN_CONFIDENCE = 0.5
