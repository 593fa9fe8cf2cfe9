"""``physio serve --ros``: the session bridged to ROS 1 topics (PAL's ARI runs ROS 1).

rospy is Debian's (``python3-rospy``), installed for the system Python, not for the venv
physio runs in; so the ROS side is a small node of its own (:mod:`.ros_node`, only rospy
and the standard library) that this module starts under that Python, and talks to over
its stdin and stdout exactly as a robot talks to ``physio serve --stdio``: the session's
messages go out on ``/physio/<type>`` topics, what the robot publishes on
``/physio/observation``, ``/physio/answer``, ``/physio/command`` or ``/physio/client``
comes back as client messages (``std_msgs/String`` holding the protocol's JSON). The node
uses ``ROS_MASTER_URI`` as ROS nodes do, and says on stderr while it waits for the master.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from ..errors import PhysioError
from .session import LiveSession
from .stdio import run_stdio

__all__ = ["NODE", "ros_python", "run_ros"]

NODE = Path(__file__).resolve().parent / "ros_node.py"


def ros_python() -> str:
    """The Python that imports rospy: ``$PHYSIO_ROS_PYTHON``, else Debian's python3.

    Raises:
        PhysioError: none of them imports rospy.
    """
    candidates = [os.environ.get("PHYSIO_ROS_PYTHON"), "/usr/bin/python3", shutil.which("python3")]
    for python in [c for c in candidates if c]:
        try:
            found = subprocess.run(
                [python, "-c", "import rospy, std_msgs.msg"],
                capture_output=True,
                timeout=60,
            )
        except (OSError, subprocess.SubprocessError):
            continue
        if found.returncode == 0:
            return python
    raise PhysioError(
        "physio serve --ros needs rospy: install Debian's ros-core and python3-rospy "
        "(apt-get install ros-core python3-rospy), or set PHYSIO_ROS_PYTHON to a Python "
        "that imports rospy"
    )


def run_ros(session: LiveSession, say: Callable[[str], None] = print) -> None:
    """Bridge ``session`` to ROS 1 until it ends (or the node stops)."""
    python = ros_python()
    node = subprocess.Popen(
        [python, str(NODE)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=sys.stderr,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert node.stdin is not None and node.stdout is not None
    master = os.environ.get("ROS_MASTER_URI", "the default")
    say(f"ROS 1 bridge started ({python} {NODE.name}, ROS master {master})")
    try:
        run_stdio(session, node.stdout, node.stdin, role="robot", stop_when_ended=True)
    except BrokenPipeError:
        raise PhysioError("the ROS bridge node stopped; see its message above") from None
    finally:
        if node.stdin and not node.stdin.closed:
            with contextlib.suppress(BrokenPipeError):
                node.stdin.close()
        try:
            node.wait(timeout=10)
        except subprocess.TimeoutExpired:
            node.kill()
            node.wait(timeout=10)
