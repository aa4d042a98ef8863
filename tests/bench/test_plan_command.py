"""`bench plan`: plans a scenario on the JSBSim table and prints the documented keys."""

import json
import subprocess
import sys
from pathlib import Path

NOMINAL = Path(__file__).resolve().parents[2] / "scenarios" / "nominal.toml"


def bench_plan(*argv):
    return subprocess.run([sys.executable, "-m", "bench", "plan", str(NOMINAL), *argv],
                          capture_output=True, text=True)


def test_json_keys_and_a_plan_ending_at_a_landing_waypoint():
    proc = bench_plan("--json", "--budget-nodes", "300")
    assert proc.returncode == 0
    out = json.loads(proc.stdout)
    assert {"status", "path", "durations_s", "g", "profit", "first_admissible", "best",
            "end_time_s", "nodes_developed", "fw_calls"} <= set(out)
    assert out["path"][0] == "TOW" and out["path"][-1] in ("LW1", "LW2")
    assert len(out["durations_s"]) == len(out["path"]) - 1
    assert out["g"] < 0 and out["first_admissible"]["g"] >= out["best"]["g"]


def test_unknown_algorithm_is_a_usage_error():
    proc = bench_plan("--algorithm", "FH9E1R2")
    assert proc.returncode == 2
    assert "FH9E1R2" in proc.stderr and "Traceback" not in proc.stderr
