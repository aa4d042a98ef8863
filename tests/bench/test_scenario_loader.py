"""Scenario files are validated at the boundary: every defect gives exit 2 and one line naming
the file, the key path and the reason; never a traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

from bench.errors import ScenarioError
from bench.scenario import load_scenario

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"


def test_smoke_scenario_loads():
    sc = load_scenario(SMOKE)
    assert sc.name == "smoke"
    assert sc.waypoints[0].type == "TOW"
    assert sc.checks.fuel_rel_tol == 0.015


@pytest.mark.parametrize(
    ("old", "new", "key", "reason"),
    [
        ('name = "smoke"', 'name = "smoke"\ncolour = "red"', "colour", "unknown key"),
        ("fuel_kg = 250.0", 'fuel_kg = "lots"', "aircraft.fuel_kg", "expected a number"),
        ("fuel_kg = 250.0", "", "aircraft.fuel_kg", "missing"),
        ('successors = ["W_LW"]', 'successors = ["W_NOWHERE"]', "subsets[4].successors",
         "'W_NOWHERE' names no subset"),
        ("radius_km = 6.0", "radius_km = -6.0", "danger_zones[0].radius_km",
         "-6.0: outside (0, 500] km"),
        ('id = "ENU1"\ntype = "ENU"', 'id = "ENU1"\ntype = "ENU"\nwindow_s = [900.0, 100.0]',
         "waypoints[1].window_s", "closes (100.0 s) before it opens (900.0 s)"),
        ('type = "EXU"', 'type = "EXIT"', "waypoints[4].type", "not one of"),
        ("[origin]", "[origin", "(syntax)", ""),
        ("alt_m = 1500.0", "alt_m = true", "waypoints[0].alt_m", "got a boolean"),
    ],
)
def test_defects_name_key_and_reason(tmp_path, old, new, key, reason):
    text = SMOKE.read_text()
    assert old in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(old, new, 1))
    with pytest.raises(ScenarioError) as info:
        load_scenario(bad)
    assert info.value.key == key
    assert reason in info.value.reason
    assert str(bad) in str(info.value)


def test_cli_gives_exit_2_and_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b"\x00\xff garbage \x89PNG")
    out = subprocess.run([sys.executable, "-m", "bench", "run", str(bad)], capture_output=True,
                         text=True)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert str(bad) in out.stderr


def test_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "none.toml")
