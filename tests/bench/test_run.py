"""`bench run` on the smoke scenario: plan, fly, compare, check, log; a violated check exits 1
naming it; two runs with one seed log identical contents."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bench.mcaplog import read_run

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"


def bench_run(*argv):
    return subprocess.run([sys.executable, "-m", "bench", "run", *argv], capture_output=True,
                          text=True)


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    proc = bench_run(str(SMOKE), "--out", str(out), "--json")
    return proc, json.loads(proc.stdout), out


def test_smoke_passes_every_check(smoke):
    proc, result, _ = smoke
    assert proc.returncode == 0, result["checks"]
    assert result["verdict"] == "pass"
    names = {c["name"] for c in result["checks"]}
    assert {"plan_verified", "landing_reached", "fuel_reserve", "time_windows",
            "danger_exposure", "mission_fuel_error", "mission_time_error"} <= names


def test_json_has_the_documented_keys(smoke):
    _, result, _ = smoke
    assert {"scenario", "seed", "verdict", "checks", "fuel_planned_kg", "fuel_flown_kg",
            "duration_planned_s", "duration_flown_s", "legs", "events", "replans",
            "realtime_factor", "mcap"} <= set(result)
    for leg in result["legs"]:
        assert {"from", "to", "fuel_planned_kg", "fuel_flown_kg", "time_planned_s",
                "time_flown_s", "arrival_error_s", "xtrack_rms_m", "xtrack_max_m",
                "alt_err_rms_m", "tas_err_rms_kt"} <= set(leg)


def test_profit_and_survival_achieved_along_the_flown_track(smoke):
    # smoke: one objective (30,000) observed ENO11 -> EXO11 and sent at EXO11 (in range); the
    # plan skirts DG1, so survival flown matches the plan's to within the exposure tolerance
    _, r, _ = smoke
    assert r["profit_planned"] == r["profit_achieved"] == 30000.0
    assert r["expected_profit_achieved"] == pytest.approx(30000.0 * r["survival_flown"], rel=1e-3)
    assert r["survival_flown"] == pytest.approx(r["survival_planned"], abs=1e-4)
    assert 0.99 < r["survival_flown"] < 1.0


def test_planned_and_flown_fuel_and_time_agree(smoke):
    _, r, _ = smoke
    assert r["fuel_flown_kg"] == pytest.approx(r["fuel_planned_kg"], rel=0.03)
    assert r["duration_flown_s"] == pytest.approx(r["duration_planned_s"], rel=0.02)


def test_log_is_finished_and_holds_the_run(smoke):
    _, result, _ = smoke
    with read_run(result["mcap"]) as run:
        assert run.status == "completed"
        counts = run.message_counts
        assert counts["/plan"] == 1 and counts["/checks"] == len(result["checks"])
        assert counts["/comparison"] == len(result["legs"])
        assert counts["/state"] > 1000 and counts["/track"] == counts["/state"]


def test_same_seed_gives_identical_log_contents(smoke, tmp_path):
    _, first, _ = smoke
    proc = bench_run(str(SMOKE), "--out", str(tmp_path), "--json")
    second = json.loads(proc.stdout)
    with read_run(first["mcap"]) as a, read_run(second["mcap"]) as b:
        msgs_a = [(m.topic, m.log_time_ns, m.data) for m in a.messages()]
        msgs_b = [(m.topic, m.log_time_ns, m.data) for m in b.messages()]
    assert msgs_a == msgs_b


def test_violated_check_exits_1_and_names_it(tmp_path):
    strict = tmp_path / "strict.toml"
    strict.write_text(SMOKE.read_text().replace(
        'name = "smoke"', 'name = "smoke_strict"') + "\n[checks]\nfuel_rel_tol = 0.0001\n")
    proc = bench_run(str(strict), "--out", str(tmp_path))
    assert proc.returncode == 1
    line = next(ln for ln in proc.stdout.splitlines() if "mission_fuel_error" in ln)
    assert "FAIL" in line and "limit 0.01" in line


def test_a_bypass_plan_is_flown_round_its_zones(tmp_path):
    # method B on the nominal mission bypasses DG1 and DG2: flown as detours, no exposure at all
    nominal = SMOKE.parent / "nominal.toml"
    proc = bench_run(str(nominal), "--algorithm", "FBH3E2R2", "--out", str(tmp_path), "--json")
    result = json.loads(proc.stdout)
    assert any(label.endswith("'") for label in result["path"])
    checks = {c["name"]: c for c in result["checks"]}
    for name in ("landing_reached", "fuel_reserve", "time_windows", "danger_exposure"):
        assert checks[name]["passed"], checks[name]
    assert checks["danger_exposure"]["value"] == 0.0
    # one comparison row per planned leg, the detour's pieces summed into it
    assert [leg["to"] for leg in result["legs"]] == result["path"][1:]
