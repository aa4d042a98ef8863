"""The whole flight's first part: the departure planned from the take-off table and the
planner's profile rate, against independent arithmetic, and a flight from brake release
(smoke with a derived runway and a 10 kt quartering wind) against its plan and its log."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from shared_flights import ROOT, bench

from aircraft.performance import PerformanceTable
from aircraft.takeoff_table import TakeoffTable
from bench.departure import DEPARTURE_BAND_FRACTION, DEPARTURE_NODE, MIN_DEPARTURE_M, planning_start
from bench.errors import ScenarioError
from bench.scenario import load_scenario
from bench.scenario.mission import planning_performance

SMOKE_TAKEOFF = ROOT / "tests" / "bench" / "data" / "whole" / "smoke_takeoff.toml"
KT = 1852.0 / 3600.0


def _start(path: Path):
    sc = load_scenario(path)
    table = PerformanceTable(payload_kg=sc.payload_kg)
    return sc, table, planning_start(sc, planning_performance(sc, table), table)


def test_a_derived_runway_is_placed_for_the_climb_to_the_tow():
    sc, table, (mission, state, dep) = _start(SMOKE_TAKEOFF)
    tow = mission.node("TOW").pos_m
    # the take-off's cost is the table's at the take-off mass, field elevation and headwind
    # (wind from 045 at 10 kt on a runway heading about 090: 10 cos(045 - heading) kt against)
    assert dep.runway.heading_rad == pytest.approx(math.radians(90.0), abs=0.01)
    assert dep.headwind_mps == pytest.approx(
        10 * KT * math.cos(math.radians(45) - dep.runway.heading_rad), rel=1e-9)
    c = TakeoffTable().cost(mass_kg=state.mass_kg + dep.cost.fuel_kg, elevation_m=150.0,
                            headwind_mps=dep.headwind_mps, climb_out_agl_m=150.0)
    assert c == dep.cost
    # the plan starts at DEP after the take-off, on the runway heading
    assert state.node_id == DEPARTURE_NODE and state.time_s == c.time_s
    assert state.fuel_kg == pytest.approx(sc.fuel_kg - c.fuel_kg, abs=1e-12)
    assert state.course_rad == dep.runway.heading_rad
    dep_pos = mission.node(DEPARTURE_NODE).pos_m
    assert dep_pos[2] == pytest.approx(150.0 + 150.0)
    # DEP -> TOW is as long as the climb to the TOW's altitude at mid-band: ground speed times
    # the climb's duration at the planner's rate (the smaller of both ends' climb rates)
    mass = state.mass_kg
    lo, hi = table.tas_limits_mps(300.0, mass)
    v = lo + DEPARTURE_BAND_FRACTION * (hi - lo)
    perf = planning_performance(sc, table)
    rate = min(perf.climb_rate_mps(v, a, mass) for a in (300.0, tow[2]))
    tail = -dep.headwind_mps
    expected = max((v + tail) * (tow[2] - 300.0) / rate, MIN_DEPARTURE_M)
    assert math.hypot(tow[0] - dep_pos[0], tow[1] - dep_pos[1]) == pytest.approx(expected,
                                                                                rel=1e-6)
    # the runway's threshold is the climb-out distance before DEP, on the heading
    e, n, _ = mission_frame_enu(sc, dep.runway.threshold_lat_deg, dep.runway.threshold_lon_deg)
    assert math.hypot(dep_pos[0] - e, dep_pos[1] - n) == pytest.approx(c.along_m, rel=1e-6)


def mission_frame_enu(sc, lat_deg: float, lon_deg: float):
    from bench.scenario.mission import origin_frame

    return origin_frame(sc).to_enu(lat_deg, lon_deg, 0.0)


def test_a_given_runway_too_close_to_climb_is_refused(tmp_path):
    path = tmp_path / "close.toml"
    path.write_text(f'extends = "{SMOKE_TAKEOFF}"\nname = "close"\n\n[[runways]]\nid = "R09"\n'
                    'east_km = -3.0\nnorth_km = 0.0\nelevation_m = 150.0\nheading_deg = 90.0\n'
                    'length_m = 1500.0\n\n[[waypoints]]\nid = "TOW"\ntype = "TOW"\n'
                    'east_km = 0.0\nnorth_km = 0.0\nalt_m = 1500.0\nrunway = "R09"\n')
    with pytest.raises(ScenarioError, match=r"runways\[R09\]: the TOW is 1\.\d km from the "
                                            r"runway's climb-out point"):
        _start(path)


@pytest.mark.slow
def test_a_flight_from_brake_release(tmp_path):
    proc = bench("run", str(SMOKE_TAKEOFF), "--json", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    to = out["takeoff"]
    # flown as planned: the table was calibrated by the same take-off code, in calm air; the
    # crosswind here (7 kt) is not in the table
    assert to["ground_roll_m"] == pytest.approx(to["ground_roll_planned_m"], rel=0.02)
    assert to["liftoff_kt"] == pytest.approx(to["liftoff_planned_kt"], abs=1.0)
    assert to["time_flown_s"] == pytest.approx(to["time_planned_s"], abs=1.5)
    assert to["fuel_flown_kg"] == pytest.approx(to["fuel_planned_kg"], rel=0.03)
    assert to["liftoff_kt"] > to["vr_kt"] and not to["structure_contact"]
    assert to["centreline_max_m"] < 30.0 / 4  # a quarter of the runway's width
    assert [p["phase"] for p in to["phases"]] == ["runup", "roll", "rotate", "climb"]
    # the mission's totals hold the take-off: the first row, and the fuel from brake release
    legs = out["legs"]
    assert (legs[0]["from"], legs[0]["to"]) == ("derived:TOW", DEPARTURE_NODE)
    assert out["fuel_flown_kg"] == pytest.approx(sum(r["fuel_flown_kg"] for r in legs),
                                                 abs=0.02)
    assert out["fuel_planned_kg"] == pytest.approx(sum(r["fuel_planned_kg"] for r in legs),
                                                   abs=0.02)
    assert out["path"][:2] == [DEPARTURE_NODE, "TOW"] and out["verdict"] == "pass"
    # the log: the state from rest at mission time 0, and the supervisor's TO in its steps
    from bench.mcaplog.reader import read_run

    run = read_run(out["mcap"])
    try:
        first = next(iter(run.topic("/state")))
        steps = [(m["phase"], m["fired"], m.get("sub_phase")) for m in run.topic("/supervisor")]
    finally:
        run.close()
    assert first["time_s"] == 0.0 and first["tas_mps"] < 0.1
    to_steps = [s for p, _, s in steps if p == "TO" and s is not None]
    assert to_steps == ["runup", "roll", "rotate", "climb", "departure"]
    after = steps[[s for _, _, s in steps].index("departure") + 1:]
    # the TOW reached ends the departure (TO's own waypoint), then the first mission leg
    assert after[:2] == [("TO", "reached TOW in TO", None), ("GO2ENU", "leg TO->GO2ENU", None)]
