"""The arrival after the mission's LW: the diversion rule against the wind's components, the
approach's pricing against closed-form kinematics, the landing checks against their limits
(the CS-23.473 gear limit), and a flight from brake release to a stop (smoke, derived
runways, a 10 kt quartering wind) against its plan and its log."""

from __future__ import annotations

import json
import math

import pytest

from aircraft.landing_table import LandingTable, landing_speed_mps
from aircraft.performance import PerformanceTable
from bench.arrival import guidance_runway, plan_arrival, plan_landing, wind_on_runway_mps
from bench.evaluation.checks import (
    Checks,
    Expectations,
    FlightMeasures,
    LandingMeasures,
    flight_checks,
)
from bench.evaluation.flown import gear_limit_sink_mps
from bench.scenario import load_scenario
from tests.bench.shared_flights import ROOT, bench

WHOLE = ROOT / "scenarios" / "whole_flight.toml"
CROSSWIND = ROOT / "scenarios" / "whole_flight_crosswind.toml"
SMOKE_WHOLE = ROOT / "tests" / "bench" / "data" / "whole" / "smoke_whole.toml"
KT = 1852.0 / 3600.0


def _wind(sc):
    from bench.scenario.mission import wind_east_north_mps

    return wind_east_north_mps(sc)


def _at(sc, lw_id: str, alt_m: float = 1500.0) -> dict:
    w = next(w for w in sc.waypoints if w.id == lw_id)
    return {"lat_deg": w.lat_deg, "lon_deg": w.lon_deg, "alt_m": alt_m, "course_rad": None,
            "mass_kg": 900.0}


def test_wind_components_on_a_runway_are_the_trigonometry():
    sc = load_scenario(CROSSWIND)
    _, lw2 = guidance_runway(sc, "LW2")
    # a 20 kt wind from 287 deg on a runway heading h: headwind 20 cos(287 - h), crosswind
    # 20 sin(287 - h) (from the left positive)
    cross, head = wind_on_runway_mps(lw2, _wind(sc))
    rel = math.radians(287.0) - lw2.heading_rad
    assert head == pytest.approx(20 * KT * math.cos(rel), abs=1e-6)
    assert abs(cross) == pytest.approx(20 * KT * abs(math.sin(rel)), abs=1e-6)


def test_a_crosswind_over_the_limit_diverts_to_the_lw_within_it():
    sc = load_scenario(CROSSWIND)
    kw = {"wind_en_mps": _wind(sc), "table": PerformanceTable(payload_kg=sc.payload_kg),
          "landing_table": LandingTable()}
    here = plan_landing(sc, "LW2", **_at(sc, "LW2"), **kw)
    assert abs(here.crosswind_mps) > sc.flight.crosswind_limit_mps  # 11.5 kt against 10
    arrival = plan_arrival(sc, "LW2", ("LW1", "LW2"), **_at(sc, "LW2"), **kw)
    assert (arrival.lw_id, arrival.diverted_from) == ("LW1", "LW2")
    assert abs(arrival.crosswind_mps) <= sc.flight.crosswind_limit_mps
    # LW1 alone over the limit too: no diversion (the landing controller will go around)
    assert plan_arrival(sc, "LW2", ("LW2",), **_at(sc, "LW2"), **kw).lw_id == "LW2"
    # within the limit: no diversion
    calm = load_scenario(WHOLE)
    kw["wind_en_mps"] = _wind(calm)
    assert plan_arrival(calm, "LW2", ("LW1", "LW2"), **_at(calm, "LW2"), **kw).diverted_from \
        is None


def test_the_approach_is_priced_by_its_legs_and_the_landing_by_the_table():
    sc = load_scenario(WHOLE)  # calm air
    table = PerformanceTable(payload_kg=sc.payload_kg)
    a = plan_landing(sc, "LW2", **_at(sc, "LW2"), wind_en_mps=(0.0, 0.0), table=table,
                     landing_table=LandingTable())
    vref = landing_speed_mps(table, 150.0, 900.0)
    assert a.landing.vref_mps == vref
    # calm air: each leg's time is its fly-by path length over Vref
    from guidance.path import path_leg_lengths_m

    lengths = path_leg_lengths_m(a.approach.plan, a.approach.turn_radius_m)
    assert a.approach_time_s == pytest.approx(sum(lengths) / vref, rel=1e-9)
    # the descent from 1,500 m to the circuit (450 m) at the legs' rate, then level: the
    # fuel lies between all-level and all-descent at the table's flows
    lo = float(table.fuel_flow_kg_s(vref, 1500.0, 900.0, -2.5)) * a.approach_time_s
    hi = float(table.fuel_flow_kg_s(vref, 450.0, 900.0)) * a.approach_time_s
    assert min(lo, hi) < a.approach_fuel_kg < max(lo, hi)
    c = LandingTable().cost(mass_kg=900.0 - a.approach_fuel_kg, elevation_m=150.0,
                            headwind_mps=0.0, glide_path_deg=3.0, height_m=300.0)
    assert a.landing_cost == c  # the circuit at 300 m: the table's own top height


def test_the_gear_limit_is_cs_23_473():
    # V = 4.4 (W/S)^0.25 ft/s between 7 and 10 ft/s: at 850 kg on 13 m^2, W/S = 13.4 lb/ft^2
    w_s = 850 * 9.80665 / 13.0 / 47.880259
    assert gear_limit_sink_mps(850.0) == pytest.approx(4.4 * w_s**0.25 * 0.3048, rel=1e-8)
    assert gear_limit_sink_mps(100.0) == pytest.approx(7 * 0.3048)  # the floor


@pytest.mark.parametrize(("along", "sink", "xtrack", "stopped", "failing"), [
    (300.0, 0.4, 0.2, True, []),
    (120.0, 0.4, 0.2, True, ["touchdown_zone"]),
    (math.nan, math.inf, math.inf, True, ["touchdown_zone", "touchdown_sink_rate",
                                          "touchdown_centreline"]),
    (300.0, 2.6, 0.2, True, ["touchdown_sink_rate"]),
    (300.0, 0.4, 8.0, True, ["touchdown_centreline"]),
    (300.0, 0.4, 0.2, False, ["stopped_on_runway"]),
])
def test_landing_checks(along, sink, xtrack, stopped, failing):
    ld = LandingMeasures(touchdown_along_m=along, touchdown_zone_m=(150.0, 500.0),
                         sink_rate_mps=sink, sink_limit_mps=2.57, centreline_m=xtrack,
                         centreline_limit_m=7.5, stopped_on_runway=stopped)
    m = FlightMeasures(landed=True, fuel_min_kg=100.0, worst_window_s=0.0,
                       exposure_planned=0.0, exposure_flown=0.0, fuel_planned_kg=10.0,
                       fuel_flown_kg=10.0, duration_planned_s=100.0, duration_flown_s=100.0,
                       replans=0, fallback_unsafe=False, supervised=False,
                       detection_delays_s=(), landing=ld)
    out = flight_checks(m, reserve_kg=30.0, checks=Checks(), expect=Expectations())
    assert [c.name for c in out if not c.passed] == failing


@pytest.mark.slow
def test_a_flight_from_brake_release_to_a_stop(tmp_path):
    proc = bench("run", str(SMOKE_WHOLE), "--json", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    ld = out["landing"]
    assert ld["stopped"] and ld["stopped_on_runway"] and not ld["structure_contact"]
    lo, hi = ld["touchdown_zone_m"]
    assert lo <= ld["touchdown_from_threshold_m"] <= hi
    assert 0.0 < ld["sink_rate_mps"] < 1.0 and abs(ld["centreline_m"]) < 3.0
    # the landing from the FAF flies as calibrated: the same code, the known wind along it
    assert ld["landing_time_flown_s"] == pytest.approx(ld["landing_time_planned_s"], rel=0.03)
    assert ld["landing_fuel_flown_kg"] == pytest.approx(ld["landing_fuel_planned_kg"],
                                                        rel=0.10)
    # the mission's totals run from brake release to the stop, the arrival included
    legs = out["legs"]
    assert legs[-1]["from"] == "LW1" and legs[-1]["to"] == ld["runway"]
    assert out["fuel_flown_kg"] == pytest.approx(sum(r["fuel_flown_kg"] for r in legs),
                                                 abs=0.02)
    assert out["duration_flown_s"] == pytest.approx(
        out["takeoff"]["time_flown_s"] + sum(r["time_flown_s"] for r in legs[1:]), abs=2.0)
    assert out["verdict"] == "pass"
    names = {c["name"] for c in out["checks"]}
    assert {"touchdown_zone", "touchdown_sink_rate", "touchdown_centreline",
            "stopped_on_runway"} <= names
    from bench.mcaplog.reader import read_run

    run = read_run(out["mcap"])
    try:
        steps = [(m["phase"], m.get("sub_phase")) for m in run.topic("/supervisor")]
        last = list(run.topic("/state"))[-1]
    finally:
        run.close()
    lw_steps = [s for p, s in steps if p == "GO2LW" and s is not None]
    assert lw_steps == ["approach", "final", "flare", "touchdown", "rollout", "stopped"]
    assert steps[-1][0] == "END" and last["gs_mps"] < 1.0
