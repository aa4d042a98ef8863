"""`extends`: a scenario written as the changes to a base file. Tables merge key by key, arrays
of tables by id, events are appended; defects name the file and key path where they are written."""

import dataclasses
from pathlib import Path

import pytest

from bench.errors import ScenarioError
from bench.scenario import load_scenario

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"

EVENT = """
[[events]]
id = "{id}"
type = "abort"
at_s = {at_s}
"""


@pytest.fixture
def base(tmp_path) -> Path:
    """The smoke scenario as a base in tmp_path/bases/, with one event."""
    folder = tmp_path / "bases"
    folder.mkdir()
    path = folder / "base.toml"
    path.write_text(SMOKE.read_text() + EVENT.format(id="BASE_ABORT", at_s=100.0))
    return path


def _child(folder: Path, text: str, name: str = "child.toml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def _fields(sc) -> dict:
    return {f.name: getattr(sc, f.name) for f in dataclasses.fields(sc)
            if f.name not in ("path", "name", "text", "sources")}


def test_a_child_with_only_a_name_is_its_base(base):
    child = _child(base.parent, 'extends = "base.toml"\nname = "child"\n')
    sc, ref = load_scenario(child), load_scenario(base)
    assert sc.name == "child" and ref.name == "smoke"
    assert _fields(sc) == {**_fields(ref), "description": ""}  # description is not inherited
    assert sc.text == child.read_text()
    assert sc.sources == ((str(base), base.read_text()), (str(child), child.read_text()))


def test_keys_of_plain_tables_are_overridden_one_by_one(base):
    child = _child(base.parent, 'extends = "base.toml"\nname = "c"\n\n[aircraft]\n'
                   'fuel_kg = 120.0\n\n[planner]\nbudget_nodes = 7\n\n[checks]\nreplans_max = 3\n')
    sc = load_scenario(child)
    assert (sc.fuel_kg, sc.payload_kg, sc.reserve_kg) == (120.0, 204.0, 30.0)
    assert (sc.budget_nodes, sc.algorithm) == (7, "FH2E1R4")
    assert sc.expect.replans_max == 3 and sc.expect.replans_min == 0


def test_same_id_replaces_in_place_and_a_new_id_is_appended(base):
    child = _child(base.parent, '''extends = "base.toml"
name = "c"

[[waypoints]]
id = "ENU1"
type = "ENU"
lat_deg = 43.6
lon_deg = 1.8
alt_m = 2500.0

[[waypoints]]
id = "LW2"
type = "LW"
lat_deg = 43.7
lon_deg = 1.3
alt_m = 1500.0

[[subsets]]
id = "W_LW"
nodes = ["LW1", "LW2"]
disjunctive = false
successors = []

[[danger_zones]]
id = "DG1"
lat_deg = 43.6
lon_deg = 1.9
radius_km = 2.0
kill_rate_per_h = 0.05
''')
    sc, ref = load_scenario(child), load_scenario(base)
    assert [w.id for w in sc.waypoints] == [w.id for w in ref.waypoints] + ["LW2"]
    enu1 = sc.waypoints[1]
    assert (enu1.id, enu1.lon_deg, enu1.alt_m) == ("ENU1", 1.8, 2500.0)
    assert sc.waypoints[0] == ref.waypoints[0]
    assert [s.id for s in sc.subsets] == [s.id for s in ref.subsets]
    assert sc.subsets[-1].nodes == ("LW1", "LW2")
    assert sc.zones[0].radius_m == 2000.0 and len(sc.zones) == 1
    assert sc.objectives == ref.objectives


def test_events_are_appended_to_the_bases(base):
    child = _child(base.parent, 'extends = "base.toml"\nname = "c"\n'
                   + EVENT.format(id="CHILD_ABORT", at_s=200.0))
    assert [e.id for e in load_scenario(child).events] == ["BASE_ABORT", "CHILD_ABORT"]


def test_a_chain_merges_base_first(base):
    middle = _child(base.parent, 'extends = "base.toml"\nname = "m"\n[aircraft]\nfuel_kg = 100.0\n'
                    "payload_kg = 100.0\n" + EVENT.format(id="MID", at_s=150.0), "middle.toml")
    sub = base.parent / "sub"
    sub.mkdir()
    top = _child(sub, 'extends = "../middle.toml"\nname = "t"\n[aircraft]\nfuel_kg = 90.0\n')
    sc = load_scenario(top)
    assert (sc.fuel_kg, sc.payload_kg, sc.reserve_kg) == (90.0, 100.0, 30.0)
    assert [e.id for e in sc.events] == ["BASE_ABORT", "MID"]
    assert [p for p, _ in sc.sources] == [str(base), str(middle), str(top)]


def test_a_cycle_is_refused(tmp_path):
    a = _child(tmp_path, 'extends = "b.toml"\nname = "a"\n', "a.toml")
    _child(tmp_path, 'extends = "a.toml"\nname = "b"\n', "b.toml")
    with pytest.raises(ScenarioError) as info:
        load_scenario(a)
    assert info.value.key == "extends" and info.value.path == str(tmp_path / "b.toml")
    assert info.value.reason.startswith("cycle: ") and info.value.reason.endswith("a.toml")


def test_a_file_extending_itself_is_a_cycle(tmp_path):
    a = _child(tmp_path, 'extends = "a.toml"\nname = "a"\n', "a.toml")
    with pytest.raises(ScenarioError, match="cycle"):
        load_scenario(a)


def test_a_chain_too_deep_is_refused(base):
    previous = "base.toml"
    for k in range(9):
        _child(base.parent, f'extends = "{previous}"\nname = "c{k}"\n', f"c{k}.toml")
        previous = f"c{k}.toml"
    assert load_scenario(base.parent / "c6.toml").name == "c6"  # 8 files
    with pytest.raises(ScenarioError) as info:
        load_scenario(base.parent / "c7.toml")  # 9 files
    assert info.value.key == "extends" and "longer than 8" in info.value.reason


def test_a_missing_base_names_the_extending_file(tmp_path):
    child = _child(tmp_path, 'extends = "nowhere.toml"\nname = "c"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), "extends")
    assert "nowhere.toml: no such file" in info.value.reason


def test_an_unreadable_base_names_the_extending_file(tmp_path):
    (tmp_path / "bin.toml").write_bytes(b"\x00\xff\x89PNG")
    child = _child(tmp_path, 'extends = "bin.toml"\nname = "c"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), "extends")
    assert "cannot read" in info.value.reason


def test_the_base_path_is_relative_to_the_child_not_the_cwd(base, tmp_path, monkeypatch):
    child = _child(base.parent, 'extends = "base.toml"\nname = "c"\n')
    (tmp_path / "base.toml").write_text("this is not the base")  # what a cwd lookup would find
    monkeypatch.chdir(tmp_path)
    assert load_scenario(child).fuel_kg == 250.0


def test_extends_must_be_a_string(tmp_path):
    child = _child(tmp_path, 'extends = 3\nname = "c"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), "extends")


def test_the_child_must_give_its_own_name(base):
    child = _child(base.parent, 'extends = "base.toml"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key, info.value.reason) == (str(child), "name", "missing")


@pytest.mark.parametrize(
    ("text", "key", "reason"),
    [
        ('[aircraft]\nfuel_kgs = 1.0\n', "aircraft.fuel_kgs", "unknown key"),
        ('colour = "red"\n', "colour", "unknown key"),
        ('[planner]\nbudget_nodes = "many"\n', "planner.budget_nodes", "expected an integer"),
        ('[[waypoints]]\nid = "ENU1"\ntype = "ENU"\nlat_deg = 43.6\nlon_deg = 1.8\nalt_m = 3.0\n',
         "waypoints[0].alt_m", "outside 100..8000 m"),
        ('[[objectives]]\nid = "O1"\nprofit = 1.0\nentry = "W_ENO1"\nexit = "W_NOWHERE"\n',
         "objectives[0].exit", "'W_NOWHERE' names no subset"),
        ('[[events]]\nid = "X"\ntype = "abort"\nat_s = 1.0\ntank = 0\n', "events[0].tank",
         "unknown key"),
        ('[[waypoints]]\ntype = "ENU"\n', "waypoints[0].id", "missing"),
        ('[[subsets]]\nid = "W_A"\nnodes = []\ndisjunctive = true\nsuccessors = []\n'
         '[[subsets]]\nid = "W_A"\nnodes = []\ndisjunctive = true\nsuccessors = []\n',
         "subsets[1].id", "duplicate id 'W_A'"),
    ],
)
def test_a_defect_in_the_child_names_the_child_and_its_key_path(base, text, key, reason):
    sub = base.parent / "sub"
    sub.mkdir()
    child = _child(sub, 'extends = "../base.toml"\nname = "c"\n\n' + text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), key)
    assert reason in info.value.reason


def test_a_subset_named_nowhere_is_reported_where_the_reference_is_written(base):
    child = _child(base.parent, '''extends = "base.toml"
name = "c"

[[events]]
id = "O9"
type = "objective"
at_s = 10.0
profit = 1.0
entry = [{ id = "ENO91", lat_deg = 43.8, lon_deg = 2.0, alt_m = 3000.0 }]
exit = [{ id = "EXO92", lat_deg = 43.9, lon_deg = 2.0, alt_m = 3000.0 }]
reachable_from = ["W_EXO1"]
leads_to = ["W_MOON"]
''')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    # merged, this is events[1] (after the base's); in the child's own text it is events[0]
    assert (info.value.path, info.value.key) == (str(child), "events[0].leads_to")
    assert info.value.reason == "'W_MOON' names no subset"


def test_a_defect_in_the_base_names_the_base(base):
    base.write_text(base.read_text().replace('successors = ["W_LW"]', 'successors = ["W_X"]'))
    child = _child(base.parent, 'extends = "base.toml"\nname = "c"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(base), "subsets[4].successors")


def test_a_replaced_entry_is_reported_in_the_file_that_replaced_it(base):
    # the child replaces W_EXU (subsets[4] of the base) with a reference to nothing
    child = _child(base.parent, 'extends = "base.toml"\nname = "c"\n\n[[subsets]]\nid = "W_EXU"\n'
                   'nodes = ["EXU1"]\ndisjunctive = true\nsuccessors = ["W_GONE"]\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(child), "subsets[0].successors")


def test_shipped_files_extend_nominal():
    root = SMOKE.parent
    power = load_scenario(root / "replan_power.toml")
    assert [p for p, _ in power.sources] == [str(root / "nominal.toml"),
                                             str(root / "replan_power.toml")]
    assert len(power.waypoints) == 13 and power.algorithm == "FH3E2R2"
    assert [e.type for e in power.events] == ["power_loss"]


@pytest.mark.parametrize("path", sorted(SMOKE.parent.glob("**/*.toml")),
                         ids=lambda p: str(p.relative_to(SMOKE.parent)))
def test_every_shipped_scenario_loads(path):
    sc = load_scenario(path)
    assert sc.sources[-1] == (str(path), path.read_text())
