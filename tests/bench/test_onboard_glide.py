"""The on-board glide decision after an engine stop, without flying: the fields built from the
scenario (an LW's runway when it has one, else the LW at the default field elevation, the
circuit height as the approach height), the verdict's text against the prediction's numbers,
the supervisor's "glide" sub-phase after the fallback, and the engine-out checks."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import pytest

from aircraft.glide import GlidePolar
from aircraft.performance import PerformanceTable
from bench.errors import ScenarioError
from bench.evaluation.checks import (
    GLIDE_HEIGHT_TOL_M,
    FlightMeasures,
    GlideMeasures,
    flight_checks,
)
from bench.evaluation.flown import glide_measures
from bench.evaluation.record import GlideRecord
from bench.onboard.glide import FieldSource, decide_glide, landing_fields
from bench.onboard.supervisor.mission_net import SUB_PHASES, Supervisor
from bench.run import glide_fields_of
from bench.scenario import Checks, Expectations, load_scenario
from bench.scenario.mission import build_mission
from planner.glide import GlideStart, LandingField

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
TABLE = PerformanceTable()


def test_fields_are_the_lws_runways_or_the_lws_at_the_default_elevation():
    # whole_flight: landing flown, each LW gets a derived runway at field_elevation_m (150 m)
    sc = load_scenario(SCENARIOS / "whole_flight.toml")
    mission = build_mission(sc, TABLE)
    fields = {f.id: f for f in glide_fields_of(sc, mission)}
    assert set(fields) == {"LW1", "LW2"}
    for lw_id, f in fields.items():
        rw = sc.runway_of(lw_id)
        assert rw is not None
        assert (f.east_m, f.north_m, f.elevation_m) == (rw.east_m, rw.north_m, rw.elevation_m)
        assert f.elevation_m == 150.0 and f.approach_height_m == sc.flight.pattern_agl_m
    # nominal: no runways; the LW's own position at the default field elevation (0 m)
    sc = load_scenario(SCENARIOS / "nominal.toml")
    mission = build_mission(sc, TABLE)
    for f in glide_fields_of(sc, mission):
        e, n, _ = mission.node(f.id).pos_m
        assert (f.east_m, f.north_m, f.elevation_m) == (e, n, 0.0)
        assert f.approach_height_m == 300.0
    # a runway given for one LW only: that LW's threshold, the other's own position
    got = landing_fields([("A", 1.0, 2.0), ("B", 3.0, 4.0)],
                         {"A": FieldSource("A", (10.0, 20.0), 55.0)},
                         field_elevation_m=7.0, approach_height_m=250.0)
    assert got == (LandingField("A", 10.0, 20.0, 55.0, 250.0),
                   LandingField("B", 3.0, 4.0, 7.0, 250.0))
    with pytest.raises(ValueError, match="no landing waypoint"):
        landing_fields([], {}, field_elevation_m=0.0, approach_height_m=300.0)


@pytest.fixture(scope="module")
def polar() -> GlidePolar:
    return GlidePolar(propeller="feathered")


def test_the_verdict_says_which_field_is_reached_and_by_how_much(polar):
    # 2,000 m, heading north at 40 m/s, calm; a field 8 km north (L/D ~15: ~1,800 m of
    # height reaches ~27 km) and one 200 km east
    start = GlideStart(0.0, 0.0, 2000.0, 850.0, 0.0, 40.0)
    fields = (LandingField("LW1", 0.0, 8000.0, 100.0, 300.0),
              LandingField("LW2", 200000.0, 0.0, 100.0, 300.0))
    d = decide_glide(12.0, start, (0.0, 0.0), fields, polar)
    assert d.reachable and d.field.id == "LW1" and d.time_s == 12.0
    m = re.fullmatch(r"LW1 within glide reach: over its field at (\d+) m, margin (\d+) m",
                     d.message)
    assert m is not None, d.message
    height, margin = int(m[1]), int(m[2])
    assert abs(height - margin - 300) <= 1  # the margin is above the approach height
    # independent arithmetic: 8 km at L/D between 12 and 18 from 1,900 m above the field
    assert 1900.0 - 8000.0 / 12.0 <= height <= 1900.0 - 8000.0 / 18.0
    # out of reach of both: the nearest in height, with how far short it falls
    far = (LandingField("LW1", 0.0, 90000.0, 100.0, 300.0),
           LandingField("LW2", 200000.0, 0.0, 100.0, 300.0))
    d = decide_glide(0.0, start, (0.0, 0.0), far, polar)
    assert not d.reachable and d.field.id == "LW1"
    m = re.fullmatch(r"no LW within glide reach: LW1 the nearest in height, ([\d.]+) km "
                     r"short; gliding towards it", d.message)
    assert m is not None, d.message
    # 1,600 m of height to the approach height at L/D 12..18: 19..29 km of the 90 km
    assert 90.0 - 1.6 * 18 - 0.5 <= float(m[1]) <= 90.0 - 1.6 * 12 + 0.5


def test_the_glide_is_a_sub_phase_of_go2lw_after_the_fallback():
    assert "glide" in SUB_PHASES["GO2LW"]
    sup = Supervisor()
    sup.start(0.0)
    sup.plan_ready(0.0)
    sup.leg_started(1.0, "TOW", "ENU")
    assert sup.replanning_request(2.0, "abort") == "abort"
    assert (sup.phase, sup.planning) == ("GO2LW", "FALLBACK")
    sup.enter_sub_phase(2.0, "glide")
    assert sup.sub_phase == "glide"


MEASURED = FlightMeasures(
    landed=False, fuel_min_kg=200.0, worst_window_s=-5.0, exposure_planned=0.0,
    exposure_flown=0.0, fuel_planned_kg=50.0, fuel_flown_kg=20.0, duration_planned_s=8000.0,
    duration_flown_s=2000.0, replans=0, fallback_unsafe=False, supervised=True,
    detection_delays_s=(("STOP", 3.0),),
    glide=GlideMeasures(predicted_reachable=True, reached=True, height_error_m=-2.0))


def _checks(m: FlightMeasures, expect: Expectations | None = None) -> dict:
    return {c.name: c for c in flight_checks(m, reserve_kg=30.0, checks=Checks(),
                                             expect=expect or Expectations())}


def test_an_engine_out_flight_is_judged_on_its_glide_not_on_the_powered_mission():
    c = _checks(MEASURED)
    assert set(c) == {"time_windows", "danger_exposure", "detection_delay[STOP]",
                      "glide_reached", "glide_prediction"}
    assert all(x.passed for x in c.values())
    # predicted reachable but not reached; or reached when predicted out of reach: fails
    for predicted, reached in ((True, False), (False, True)):
        g = GlideMeasures(predicted_reachable=predicted, reached=reached, height_error_m=0.0)
        assert not _checks(dataclasses.replace(MEASURED, glide=g))["glide_reached"].passed
    # predicted out of reach and not reached: the bench predicted right
    g = GlideMeasures(predicted_reachable=False, reached=False, height_error_m=0.0)
    assert _checks(dataclasses.replace(MEASURED, glide=g))["glide_reached"].passed
    # the height tolerance, either side
    for err, passed in ((GLIDE_HEIGHT_TOL_M - 1.0, True), (-GLIDE_HEIGHT_TOL_M - 1.0, False)):
        g = GlideMeasures(predicted_reachable=True, reached=True, height_error_m=err)
        assert _checks(dataclasses.replace(MEASURED, glide=g))["glide_prediction"].passed \
            is passed
    # the scenario's expectation of reach, when it states one
    c = _checks(dataclasses.replace(MEASURED, glide=g), Expectations(glide_reachable=False))
    assert not c["glide_reachable_expected"].passed


def _record(**kw) -> GlideRecord:
    base = dict(field_id="LW2", reachable=False, message="", decided_s=0.0,
                field_elevation_m=100.0, approach_alt_m=400.0, predicted_arrival_alt_m=-600.0,
                margin_m=-1000.0, distance_m=30000.0, reach_m=15000.0, start_sim_s=0.0,
                end_sim_s=1.0, arrival_alt_m=None, end_alt_m=200.0, end_distance_m=12000.0,
                end_phase="track", finished=False)
    return GlideRecord(**(base | kw))


def test_the_flown_height_is_compared_abeam_the_field_or_where_the_glide_ended():
    # out of reach: 1,000 m lost over the last 15 km (66.7 m/km): 18 km along (12 km from the
    # field), 3 km past the approach height's point, 200 m MSL is predicted; flown 150 m there
    m = glide_measures(_record(end_alt_m=150.0))
    assert not m.reached and m.height_error_m == pytest.approx(150.0 - (400.0 - 200.0))
    # abeam the field: flown minus predicted arrival; reached at or above the approach height
    m = glide_measures(_record(reachable=True, predicted_arrival_alt_m=700.0,
                               arrival_alt_m=690.0, margin_m=300.0, reach_m=30000.0))
    assert m.reached and m.height_error_m == pytest.approx(-10.0)
    m = glide_measures(_record(arrival_alt_m=390.0))
    assert not m.reached and math.isfinite(m.height_error_m)


def test_the_expectation_of_reach_is_read_from_checks(tmp_path):
    base = SCENARIOS / "smoke.toml"
    ok = tmp_path / "ok.toml"
    ok.write_text(f'extends = "{base}"\nname = "x"\n[checks]\nglide_reachable = false\n')
    assert load_scenario(ok).expect.glide_reachable is False
    assert load_scenario(base).expect.glide_reachable is None
    bad = tmp_path / "bad.toml"
    bad.write_text(f'extends = "{base}"\nname = "x"\n[checks]\nglide_reachable = 1\n')
    with pytest.raises(ScenarioError, match=r"checks\.glide_reachable"):
        load_scenario(bad)
