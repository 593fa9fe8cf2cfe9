"""``physio serve --ros``: a real ROS 1 master (Debian's roscore) started by the test, the
session bridged to its topics, and a rospy node (a robot) driving all 18 sets."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

from physio_dsl.errors import PhysioError
from physio_dsl.runtime.ros import ros_python

from .test_runtime_script import ROOT, serve_command

ROBOT = Path(__file__).resolve().parent / "ros" / "robot_node.py"


def _python() -> str:
    if shutil.which("roscore") is None:
        pytest.skip("no roscore: Debian's ros-core is not installed (.ci/run installs it)")
    try:
        return ros_python()
    except PhysioError as exc:
        pytest.skip(str(exc))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=15)


def test_a_rospy_robot_drives_a_whole_session(tmp_path: Path) -> None:
    python = _python()
    port = _free_port()
    env = {
        **os.environ,
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_HOSTNAME": "127.0.0.1",
        "ROS_HOME": str(tmp_path / "ros"),
        "PYTHONPATH": str(ROOT),
    }
    master = subprocess.Popen(
        ["roscore", "-p", str(port)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    served = robot = None
    try:
        online = "import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)"
        for _ in range(120):  # bounded: 60 s for the master to come up
            if subprocess.run([python, "-c", online], env=env, timeout=30).returncode == 0:
                break
            time.sleep(0.5)
        else:
            pytest.fail("roscore did not come up in 60 s")
        log = tmp_path / "log"
        served = subprocess.Popen(
            serve_command(log, "--ros", "--interpreter", "rules"),
            env=env,
            cwd=ROOT,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        robot = subprocess.run(
            [python, str(ROBOT), "180"], env=env, capture_output=True, timeout=240
        )
        assert robot.returncode == 0, robot.stderr.decode()
        seen = json.loads(robot.stdout.decode().strip().splitlines()[-1])["seen"]
        assert seen.count("instruction") == 18 and seen[-1] == "end"
        assert served.wait(timeout=60) == 0
        rows = [json.loads(r) for r in (log / "session.jsonl").read_text().splitlines()]
        assert [r["set"] for r in rows] == list(range(1, 19))
        assert all(r["counted_by"] == "robot" for r in rows)
        assert {r["observed_reps"] for r in rows if r["set"] % 2 == 0} != set()
        assert [r["reported_pe"] for r in rows if r["pe_asked"]] == [4.0] * 6
    finally:
        if served is not None:
            _stop(served)
        _stop(master)
