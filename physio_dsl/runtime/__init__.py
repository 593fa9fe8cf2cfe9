"""Live sessions: ``physio serve``, one session driven by JSON-Lines messages.

- :mod:`.protocol`: every client and server message as a pydantic model (and the JSON
  Schemas of ``docs/runtime.md``);
- :mod:`.session`: :class:`~.session.LiveSession`, the session behind any transport
  (``receive(raw) -> messages``), and :func:`~.session.open_live_session`;
- :mod:`.journal`: the session log folder (header, append-only JSON Lines, resume);
- :mod:`.stdio` and :mod:`.server`: the transports (stdin/stdout; a WebSocket and the
  operator page, where :mod:`.network` says: 127.0.0.1 unless TLS or a trusted network).

Nothing is imported here, so that importing the protocol loads neither the simulator nor
websockets.
"""
