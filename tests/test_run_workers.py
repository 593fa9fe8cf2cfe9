"""``physio run`` on worker processes with a cold kernel cache, as on a fresh machine: the
workers compile the kernels themselves (a worker's numba thread count must not change
between its first kernel run and its first compilation)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLAN = ROOT / "tests" / "data" / "valid" / "run_plan.yaml"


@pytest.mark.slow
def test_two_workers_compile_and_report_from_a_cold_cache(tmp_path):
    second = PLAN.parent / "run_plan_copy_for_workers.yaml"
    second.write_text(PLAN.read_text().replace("name: run_test_plan", "name: run_test_copy"))
    try:
        env = {**os.environ, "PHYSIO_KERNEL_CACHE": str(tmp_path / "kernels")}
        env.pop("NUMBA_NUM_THREADS", None)
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "physio_dsl",
                "run",
                str(PLAN),
                str(second),
                "--out",
                str(tmp_path / "out"),
                "--jobs",
                "2",
                "--policies",
                str(tmp_path / "store"),
            ],
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
    finally:
        second.unlink()
    assert done.returncode == 0, done.stderr[-3000:]
    for name in ("run_test_plan", "run_test_copy"):
        summary = json.loads((tmp_path / "out" / name / "summary.json").read_text())
        assert [p["name"] for p in summary["policies"]][:3] == ["fixed", "heuristic", "oracle"]
