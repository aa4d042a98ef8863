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


OPTW = Path(__file__).resolve().parents[1] / "planner" / "data" / "optw_r14.txt"


def test_optw_json_route_is_feasible_and_scored():
    from planner.optw import read_optw

    proc = subprocess.run([sys.executable, "-m", "bench", "plan", "--optw", str(OPTW),
                           "--budget-nodes", "2000", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    route = [int(v) for v in out["path"][1:-1]]
    score, ok = read_optw(OPTW).route_score(route)
    assert ok and score == out["profit"] == -out["g"]
    assert out["path"][0] == out["path"][-1] == "0"


def test_optw_bad_file_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("1 2 2 1\n0 0\n0 0 0 0 0 0 0 100\n")
    proc = subprocess.run([sys.executable, "-m", "bench", "plan", "--optw", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "bad.txt" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_optw_with_plan_out_is_refused_and_writes_nothing(tmp_path):
    out = tmp_path / "plan.json"
    proc = subprocess.run([sys.executable, "-m", "bench", "plan", "--optw", str(OPTW),
                           "--plan-out", str(out)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "--plan-out" in proc.stderr and proc.stderr.count("\n") == 1
    assert "Traceback" not in proc.stderr and not out.exists()
