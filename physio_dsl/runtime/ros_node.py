"""The ROS 1 side of ``physio serve --ros``: a rospy node relaying the session's messages.

Run by :mod:`physio_dsl.runtime.ros` under the Python that has rospy (Debian's
``python3-rospy``: ``/usr/bin/python3``), as a child process; it imports nothing of
physio (only rospy, std_msgs and the standard library), so it runs where numba does not.

- Every server message read on stdin (one JSON object a line) is published as a
  ``std_msgs/String`` holding the JSON, on ``/physio/server`` and on
  ``/physio/<type>`` (``/physio/instruction``, ``/physio/question``, ``/physio/feedback``,
  ``/physio/rest``, ``/physio/end``, ...), latched, so a node that subscribes late still
  gets the last one.
- Every ``std_msgs/String`` received on ``/physio/client`` (any client message),
  ``/physio/observation``, ``/physio/answer`` or ``/physio/command`` (start, override,
  end_rest, pause, resume, quit) is written to stdout as one line; a message whose
  ``type`` is missing on the typed topics is given it (``{"reps": 8}`` on
  ``/physio/observation`` is an observation).

While the ROS master cannot be reached, it says so on stderr every few seconds (it never
waits silently); stdin closing (the session ended) shuts the node down.
"""

from __future__ import annotations

import json
import os
import sys
import threading
import time

PREFIX = os.environ.get("PHYSIO_ROS_PREFIX", "/physio")
SERVER_TYPES = (
    "hello",
    "instruction",
    "question",
    "scale",
    "feedback",
    "rest",
    "rest_end",
    "reminder",
    "operator",
    "stop",
    "state",
    "end",
    "error",
    "ack",
    "pong",
)
# Topic -> the type a message on it gets when it has none.
CLIENT_TOPICS = {"client": None, "observation": "observation", "answer": "answer", "command": None}


def say(text: str) -> None:
    """One line for the operator on stderr."""
    print(f"physio ros: {text}", file=sys.stderr, flush=True)


def wait_for_master() -> None:
    import rosgraph

    uri = os.environ.get("ROS_MASTER_URI", "http://localhost:11311")
    since = time.monotonic()
    told = 0.0
    while not rosgraph.is_master_online():
        waited = time.monotonic() - since
        if waited - told >= 5 or told == 0.0:
            say(f"waiting for the ROS master at {uri} ({waited:.0f} s): start roscore")
            told = waited or 0.001
        time.sleep(0.5)


def main() -> int:
    try:
        import rospy
        from std_msgs.msg import String
    except ImportError as exc:
        say(f"rospy is not importable here ({exc}): install Debian's python3-rospy")
        return 3
    wait_for_master()
    rospy.init_node("physio_session", anonymous=False, disable_signals=True)
    publishers = {
        kind: rospy.Publisher(f"{PREFIX}/{kind}", String, queue_size=10, latch=True)
        for kind in ("server", *SERVER_TYPES)
    }
    out_lock = threading.Lock()

    def forward(topic: str, default_type: str | None):  # type: ignore[no-untyped-def]
        def handle(message: String) -> None:
            text = message.data
            try:
                data = json.loads(text)
            except ValueError:
                data = None
            if isinstance(data, dict) and default_type is not None and "type" not in data:
                text = json.dumps({"type": default_type, **data})
            with out_lock:
                sys.stdout.write(text.replace("\n", " ") + "\n")
                sys.stdout.flush()

        return handle

    for topic, default_type in CLIENT_TOPICS.items():
        rospy.Subscriber(f"{PREFIX}/{topic}", String, forward(topic, default_type))
    say(f"relaying the session on {PREFIX}/... (ROS master {os.environ.get('ROS_MASTER_URI')})")
    for line in sys.stdin:
        line = line.strip()
        if not line:
            continue
        try:
            kind = json.loads(line).get("type")
        except (ValueError, AttributeError):
            continue
        publishers["server"].publish(String(line))
        if kind in publishers:
            publishers[kind].publish(String(line))
    time.sleep(0.5)  # let the last messages leave
    rospy.signal_shutdown("the session has ended")
    return 0


if __name__ == "__main__":
    sys.exit(main())
