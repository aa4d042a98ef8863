"""Hostile-input review: every value that would be rejected, crash or be silently wrong later is
a ScenarioError at load, naming the file, the key path and the reason (one test per finding)."""

import io
import math
from contextlib import redirect_stderr
from pathlib import Path

import pytest

from bench.cli import main
from bench.errors import ScenarioError
from bench.scenario import ThreatEvent, Trigger, load_scenario
from bench.scenario.limits import MAX_ZONE_RADIUS_KM, MTOW_KG, NAME_PATTERN
from bench.sim.timeline import Timeline
from guidance.frames import LocalFrame
from planner.strategy import parse_strategy

ROOT = Path(__file__).resolve().parents[2] / "scenarios"
SMOKE = ROOT / "smoke.toml"
SMOKE_TEXT = SMOKE.read_text()

THREAT = """
[[events]]
id = "T1"
type = "threat"
at_s = 60.0
lat_deg = 43.7
lon_deg = 2.0
radius_km = 5.0
kill_rate_per_h = 3.6
"""

OBJECTIVE = """
[[events]]
id = "O3"
type = "objective"
after = "EXO11"
profit = 20000.0
entry = [{ id = "ENO31", lat_deg = 43.8, lon_deg = 2.2, alt_m = 3000.0 }]
exit = [{ id = "EXO31", lat_deg = 43.9, lon_deg = 2.1, alt_m = 3000.0 }]
reachable_from = ["W_EXO1"]
leads_to = ["W_EXU"]
"""

TIME_WINDOW = """
[[events]]
id = "TW"
type = "time_window"
at_s = 10.0
waypoint = "EXU1"
window_s = [100.0, 5000.0]
"""


def _load(tmp_path: Path, text: str, name: str = "bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path, load_scenario(path)


def _refused(tmp_path: Path, text: str) -> ScenarioError:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.path == str(path)
    assert "\n" not in str(info.value)
    return info.value


def _edit(old: str, new: str, text: str = SMOKE_TEXT) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def test_the_edited_baselines_load(tmp_path):
    """The fragments the tests below break are valid as given (so each test fails for its one
    reason)."""
    for extra in (THREAT, OBJECTIVE, TIME_WINDOW):
        _load(tmp_path, SMOKE_TEXT + extra)


# --- duplicate ids of every kind -------------------------------------------------------------

SUBSET_DUP = '\n[[subsets]]\nid = "W_LW"\nnodes = ["LW1"]\ndisjunctive = false\nsuccessors = []\n'
OBJECTIVE_DUP = ('\n[[objectives]]\nid = "O1"\nprofit = 1.0\nentry = "W_ENO1"\n'
                 'exit = "W_EXO1"\n')
ZONE_DUP = ('\n[[danger_zones]]\nid = "DG1"\nlat_deg = 43.7\nlon_deg = 1.6\nradius_km = 2.0\n'
            'kill_rate_per_h = 0.1\n')
WAYPOINT_DUP = ('\n[[waypoints]]\nid = "LW1"\ntype = "LW"\nlat_deg = 43.7\nlon_deg = 1.4\n'
                'alt_m = 1500.0\n')


@pytest.mark.parametrize(("extra", "key", "dup"), [
    (SUBSET_DUP, "subsets[6].id", "W_LW"),
    (OBJECTIVE_DUP, "objectives[1].id", "O1"),
    (ZONE_DUP, "danger_zones[1].id", "DG1"),
    (WAYPOINT_DUP, "waypoints[6].id", "LW1"),
    (THREAT + THREAT, "events[1].id", "T1"),
])
def test_duplicate_ids_are_refused(tmp_path, extra, key, dup):
    err = _refused(tmp_path, SMOKE_TEXT + extra)
    assert err.key == key and repr(dup) in err.reason and "duplicate" in err.reason


def test_objective_event_cannot_reuse_an_objective_id(tmp_path):
    err = _refused(tmp_path, SMOKE_TEXT + OBJECTIVE.replace('id = "O3"', 'id = "O1"'))
    assert err.key == "events[0].id" and "already an objective" in err.reason


def test_duplicate_ids_within_an_extending_file_name_that_file(tmp_path):
    (tmp_path / "base.toml").write_text(SMOKE_TEXT)
    child = tmp_path / "child.toml"
    child.write_text('extends = "base.toml"\nname = "child"\n' + ZONE_DUP + ZONE_DUP)
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), "danger_zones[1].id")


# --- subsets and objectives ------------------------------------------------------------------

def test_empty_subset_is_refused(tmp_path):
    err = _refused(tmp_path, _edit('nodes = ["LW1"]', "nodes = []"))
    assert err.key == "subsets[5].nodes" and "empty" in err.reason


@pytest.mark.parametrize(("old", "new", "key", "reason"), [
    ('entry = "W_ENO1"', 'entry = "W_TOW"', "objectives[0].entry",
     "subset 'W_TOW' holds 'TOW' (TOW): an objective's entry subset holds only ENO"),
    ('exit = "W_EXO1"', 'exit = "W_EXU"', "objectives[0].exit",
     "subset 'W_EXU' holds 'EXU1' (EXU): an objective's exit subset holds only EXO"),
    ('exit = "W_EXO1"', 'exit = "W_ENO1"', "objectives[0].exit", "also the entry subset"),
    ('successors = ["W_EXO1"]', 'successors = ["W_EXU"]', "objectives[0].exit",
     "'W_EXO1' is not a successor of the entry subset 'W_ENO1'"),
])
def test_objective_subsets_are_checked(tmp_path, old, new, key, reason):
    err = _refused(tmp_path, _edit(old, new))
    assert err.key == key and reason in err.reason


# --- planner algorithm -----------------------------------------------------------------------

@pytest.mark.parametrize("name", ["FH9E1R4", "", "fh2e1r4", "FH2E1R4 ", "X"])
def test_unknown_algorithm_is_refused_with_the_planners_words(tmp_path, name):
    err = _refused(tmp_path, _edit('algorithm = "FH2E1R4"', f'algorithm = "{name}"'))
    with pytest.raises(ValueError) as planner:
        parse_strategy(name)
    assert err.key == "planner.algorithm" and err.reason == str(planner.value)


# --- windows and numbers in arrays -----------------------------------------------------------

@pytest.mark.parametrize(("window", "index", "reason"), [
    ("[nan, 100.0]", 0, "must be finite"), ("[0.0, inf]", 1, "must be finite"),
    ("[-inf, 10.0]", 0, "must be finite"), ("[0.0, 1e300]", 1, "outside 0..172800 s"),
    ("[-5.0, 100.0]", 0, "outside 0..172800 s"),
])
def test_window_values_are_finite_and_bounded(tmp_path, window, index, reason):
    text = _edit('id = "ENU1"\ntype = "ENU"', f'id = "ENU1"\ntype = "ENU"\nwindow_s = {window}')
    err = _refused(tmp_path, text)
    assert err.key == f"waypoints[1].window_s[{index}]" and reason in err.reason
    objective = _edit('exit = "W_EXO1"', f'exit = "W_EXO1"\nwindow_s = {window}')
    assert _refused(tmp_path, objective).key == f"objectives[0].window_s[{index}]"
    event = SMOKE_TEXT + TIME_WINDOW.replace("[100.0, 5000.0]", window)
    assert _refused(tmp_path, event).key == f"events[0].window_s[{index}]"
    new_objective = SMOKE_TEXT + OBJECTIVE + f"window_s = {window}\n"
    assert _refused(tmp_path, new_objective).key == f"events[0].window_s[{index}]"


def test_nan_inside_a_new_waypoint_is_refused(tmp_path):
    err = _refused(tmp_path, SMOKE_TEXT + OBJECTIVE.replace("lat_deg = 43.8", "lat_deg = nan"))
    assert err.key == "events[0].entry[0].lat_deg" and "finite" in err.reason


# --- zone radii ------------------------------------------------------------------------------

def test_zone_radius_bound():
    assert 100.0 <= MAX_ZONE_RADIUS_KM < 10_008.0 / 10  # far below an Earth quadrant


@pytest.mark.parametrize("radius", ["1e9", "501.0", "0.0"])
def test_huge_zone_radii_are_refused(tmp_path, radius):
    err = _refused(tmp_path, _edit("radius_km = 6.0", f"radius_km = {radius}"))
    assert err.key == "danger_zones[0].radius_km" and "outside (0, 500] km" in err.reason
    err = _refused(tmp_path, SMOKE_TEXT + THREAT.replace("radius_km = 5.0",
                                                         f"radius_km = {radius}"))
    assert err.key == "events[0].radius_km" and "outside (0, 500] km" in err.reason


def test_largest_zone_radius_loads(tmp_path):
    _, sc = _load(tmp_path, SMOKE_TEXT + THREAT.replace("radius_km = 5.0", "radius_km = 500.0"))
    assert sc.events[0].radius_m == 500e3


# --- names -----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["a/b", "../../etc/x", "a\\u0000b", "a\\u001bb", "a\\nb",
                                  "x" * 101, "x" * 300, "", ".hidden", "..", "a b", "é",
                                  "a\\\\b", "a:b"])
def test_bad_names_are_refused(tmp_path, name):
    err = _refused(tmp_path, _edit('name = "smoke"', f'name = "{name}"'))
    assert err.key == "name" and "1-100 letters" in err.reason


@pytest.mark.parametrize("name", ["a", "smoke-2.v1_final", "x" * 100, "_x", "-x", "1"])
def test_good_names_load(tmp_path, name):
    _, sc = _load(tmp_path, _edit('name = "smoke"', f'name = "{name}"'))
    assert sc.name == name and NAME_PATTERN.fullmatch(name)


# --- deep nesting ----------------------------------------------------------------------------

DEEP = "deep = " + "[" * 5000 + "]" * 5000 + "\n"


def test_deep_nesting_is_a_scenario_error(tmp_path):
    err = _refused(tmp_path, DEEP + SMOKE_TEXT)
    assert err.key == "(syntax)" and "nested too deeply" in err.reason


def test_deep_nesting_in_a_base_names_the_base(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text(DEEP + SMOKE_TEXT)
    child = tmp_path / "child.toml"
    child.write_text('extends = "base.toml"\nname = "child"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(base), "(syntax)")


def test_deep_nesting_through_the_cli_is_one_line(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("x = " + "{a = " * 5000 + "1" + "}" * 5000 + "\n")
    err = io.StringIO()
    with redirect_stderr(err):
        code = main(["plan", str(path)])
    assert code == 2
    assert len(err.getvalue().strip().splitlines()) == 1 and "Traceback" not in err.getvalue()
    assert str(path) in err.getvalue()


# --- mass ------------------------------------------------------------------------------------

def test_mtow_is_the_tables_top_mass():
    from aircraft.performance import PerformanceTable
    assert MTOW_KG == 1016.0 == max(PerformanceTable()._mass_axis)


def test_total_mass_above_mtow_is_refused(tmp_path):
    err = _refused(tmp_path, _edit("payload_kg = 204.0", "payload_kg = 300.0"))
    assert err.key == "aircraft"
    assert err.reason == ("total mass 1062 kg (empty 512 + payload 300 + fuel 250) is above "
                          "MTOW 1016 kg (the performance table's top mass)")


def test_total_mass_at_mtow_loads(tmp_path):
    _, sc = _load(tmp_path, _edit("fuel_kg = 250.0", "fuel_kg = 300.0"))
    assert 512 + sc.payload_kg + sc.fuel_kg == MTOW_KG


# --- check tolerances ------------------------------------------------------------------------

@pytest.mark.parametrize(("key", "value", "reason"), [
    ("fuel_rel_tol", "1e308", "outside (0, 1]"), ("fuel_rel_tol", "0.0", "outside (0, 1]"),
    ("time_rel_tol", "1.5", "outside (0, 1]"), ("window_tol_s", "3601.0", "outside (0, 3600] s"),
    ("window_tol_s", "-1.0", "outside (0, 3600] s"),
    ("exposure_rel_tol", "2.0", "outside (0, 1]"),
    ("exposure_abs_tol", "10.0", "outside (0, 1] (hazard integral)"),
    ("detection_delay_max_s", "1e9", "outside (0, 3600] s"),
    ("replans_max", "1001", "outside 0..1000"), ("replans_min", "-1", "outside 0..1000"),
])
def test_check_tolerances_have_ranges(tmp_path, key, value, reason):
    err = _refused(tmp_path, SMOKE_TEXT.replace("[[waypoints]]", f"[checks]\n{key} = {value}\n\n"
                                                "[[waypoints]]", 1))
    assert err.key == f"checks.{key}" and reason in err.reason


def test_check_tolerances_at_their_limits_load(tmp_path):
    limits = ("fuel_rel_tol = 1.0\ntime_rel_tol = 1.0\nwindow_tol_s = 3600.0\n"
              "exposure_rel_tol = 1.0\nexposure_abs_tol = 1.0\ndetection_delay_max_s = 3600.0\n"
              "replans_min = 1000\nreplans_max = 1000\n")
    _, sc = _load(tmp_path, SMOKE_TEXT.replace("[[waypoints]]", f"[checks]\n{limits}\n"
                                               "[[waypoints]]", 1))
    assert sc.checks.window_tol_s == 3600.0 and sc.expect.replans_min == 1000


# --- delay_s on a detection trigger ----------------------------------------------------------

def test_detect_km_with_delay_fires_delay_after_detection():
    frame = LocalFrame(43.6, 1.4, 0.0)
    trigger = Trigger(detect_m=20e3, delay_s=600.0)
    assert trigger.describe() == "within 20.0 km + 600 s"
    threat = ThreatEvent("T1", trigger, lat_deg=43.6, lon_deg=1.8, radius_m=5e3,
                         kill_rate_per_s=1e-3)
    e0, n0, _ = frame.to_enu(43.6, 1.8, 0.0)
    timeline = Timeline([threat], frame)
    assert timeline.due(50.0, {}, e0 - 30e3, n0) == []  # out of range
    assert timeline.due(100.0, {}, e0 - 15e3, n0) == []  # detected at 100 s
    assert timeline.due(699.0, {}, e0 + 90e3, n0) == []  # still waiting, now far away
    assert timeline.due(700.0, {}, e0 + 90e3, n0) == [threat]
    assert timeline.waiting == ()


def test_detect_km_without_delay_fires_on_detection():
    frame = LocalFrame(43.6, 1.4, 0.0)
    threat = ThreatEvent("T1", Trigger(detect_m=20e3), lat_deg=43.6, lon_deg=1.8,
                         radius_m=5e3, kill_rate_per_s=1e-3)
    e0, n0, _ = frame.to_enu(43.6, 1.8, 0.0)
    timeline = Timeline([threat], frame)
    assert timeline.due(10.0, {}, e0 - 21e3, n0) == []
    assert timeline.due(11.0, {}, e0 - 19e3, n0) == [threat]


def test_detect_km_with_delay_loads(tmp_path):
    text = SMOKE_TEXT + THREAT.replace("at_s = 60.0", "detect_km = 20.0\ndelay_s = 600.0")
    _, sc = _load(tmp_path, text)
    assert sc.events[0].trigger == Trigger(detect_m=20e3, delay_s=600.0)


# --- range from the origin -------------------------------------------------------------------

def test_far_origin_is_refused(tmp_path):
    err = _refused(tmp_path, _edit("[origin]\nlat_deg = 43.6", "[origin]\nlat_deg = 20.0"))
    assert err.key == "waypoints[0]"
    km, rest = err.reason.split(" km from the origin, ", 1)
    assert rest.startswith("beyond 1000 km")
    # the loader measures on the ellipsoid; the mean sphere (haversine) agrees within 0.5 %
    sc = load_scenario(SMOKE)
    w = sc.waypoints[0]
    p1, p2 = math.radians(20.0), math.radians(w.lat_deg)
    dl = math.radians(w.lon_deg - sc.origin_lon_deg)
    h = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    sphere_km = 2 * 6371.0088 * math.asin(math.sqrt(h))
    assert abs(float(km) - sphere_km) / sphere_km < 0.005


@pytest.mark.parametrize(("text", "key"), [
    (_edit("lat_deg = 43.61664", "lat_deg = 53.61664"), "danger_zones[0]"),
    (SMOKE_TEXT + THREAT.replace("lat_deg = 43.7", "lat_deg = -10.0"), "events[0]"),
    (SMOKE_TEXT + OBJECTIVE.replace("lat_deg = 43.9", "lat_deg = 80.0"), "events[0].exit[0]"),
])
def test_far_zones_and_event_positions_are_refused(tmp_path, text, key):
    err = _refused(tmp_path, text)
    assert err.key == key and "beyond 1000 km" in err.reason


def test_range_is_great_circle_across_the_antimeridian(tmp_path):
    """Longitudes 179.9 and -179.9 (or 180.1) are 16 km apart, not 40,000."""
    text = _edit("[origin]\nlat_deg = 43.6\nlon_deg = 1.4", "[origin]\nlat_deg = 43.6\n"
                 "lon_deg = -179.9")
    text = text.replace("lon_deg = 1.", "lon_deg = 179.").replace("lon_deg = 2.", "lon_deg = 179.")
    _, sc = _load(tmp_path, text)
    assert math.isclose(sc.origin_lon_deg, -179.9)


# --- through the CLI -------------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    _edit('name = "smoke"', 'name = "../escape"'),
    _edit('algorithm = "FH2E1R4"', 'algorithm = "ZZ"'),
    SMOKE_TEXT + THREAT.replace("radius_km = 5.0", "radius_km = 1e12"),
])
def test_cli_gives_exit_2_and_one_line(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    err = io.StringIO()
    with redirect_stderr(err):
        code = main(["plan", str(path)])
    assert code == 2
    lines = err.getvalue().strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "Traceback" not in lines[0]


@pytest.mark.parametrize(("key", "value", "why"), [
    ("budget_nodes", 0, "outside 1..1000000 nodes"),
    ("budget_nodes", 10**18, "outside 1..1000000 nodes"),
    ("close_budget_nodes", 10**7, "outside 1..1000000 nodes"),
    ("replan_latency_s", 1e9, "outside 0..600 s"),
    ("close_latency_s", -1.0, "outside 0..600 s"),
])
def test_planner_budgets_and_latencies_have_ranges(tmp_path, key, value, why):
    text = _edit("budget_nodes = 500\n", f"budget_nodes = 500\n{key} = {value!r}\n"
                 if key != "budget_nodes" else f"budget_nodes = {value!r}\n")
    err = _refused(tmp_path, text)
    assert err.key == f"planner.{key}" and why in err.reason


def test_an_objective_event_may_not_add_a_subset_the_mission_has(tmp_path):
    """The event's subsets are W_<id>_ENO and W_<id>_EXO (the names the on-board mission change
    gives them): one that exists already is refused at load, not in flight."""
    taken = _edit('id = "W_ENU"\n', 'id = "W_O3_ENO"\n')
    taken = taken.replace('"W_ENU"', '"W_O3_ENO"')
    _load(tmp_path, taken, "renamed.toml")  # the renamed mission itself is valid
    err = _refused(tmp_path, taken + OBJECTIVE)
    assert err.key == "events[0].id"
    assert err.reason == "the event adds subset 'W_O3_ENO', which the mission already has"
    event = _load(tmp_path, SMOKE_TEXT + OBJECTIVE, "ok.toml")[1].events[0]
    assert (event.entry_subset_id, event.exit_subset_id) == ("W_O3_ENO", "W_O3_EXO")


def test_a_mass_below_the_table_is_refused(tmp_path):
    """Empty 512 + payload 50 + reserve 30 = 592 kg is below the table's 600 kg."""
    err = _refused(tmp_path, _edit("payload_kg = 204.0", "payload_kg = 50.0"))
    assert err.key == "aircraft"
    assert err.reason == ("lightest mass flown 592 kg (empty 512 + payload 50 + reserve 30) is "
                          "below the performance table's lowest mass 600 kg")
    _load(tmp_path, _edit("payload_kg = 204.0", "payload_kg = 58.0"), "at_limit.toml")
