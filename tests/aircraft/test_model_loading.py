"""The model loads from the project's own root, and bad input gives a clear error."""

import subprocess
import sys
from pathlib import Path

import pytest

from aircraft.errors import InitialConditionError, ModelLoadError, PropertyError
from aircraft.sim import PROJECT_ROOT, Aircraft


def test_model_loads_from_project_root_in_fresh_process():
    code = (
        "from aircraft.sim import Aircraft\n"
        "ac = Aircraft('male')\n"
        "print(ac._fdm.get_full_aircraft_path())\n"
        "print(ac.get('metrics/Sw-sqft'), ac.get('metrics/bw-ft'))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd="/")
    path, metrics = out.stdout.strip().splitlines()[-2:]
    assert Path(path).resolve() == (PROJECT_ROOT / "aircraft" / "male").resolve()
    area_ft2, span_ft = (float(v) for v in metrics.split())
    assert area_ft2 * 0.3048**2 == pytest.approx(13.0, rel=1e-4)
    assert span_ft * 0.3048 == pytest.approx(16.8, rel=1e-4)


def test_empty_mass_and_loading_match_public_figures(ac):
    ac.set_loading(fuel_kg=300.0, payload_kg=204.0)
    ac.run_ic()
    assert ac.fuel_kg == pytest.approx(300.0, rel=1e-6)
    assert ac.mass_kg == pytest.approx(512.0 + 204.0 + 300.0, rel=1e-6)
    ac.set_loading(fuel_kg=0.0, payload_kg=0.0)
    ac.run_ic()
    assert ac.mass_kg == pytest.approx(512.0, rel=1e-6)


def test_unknown_model_names_the_model():
    with pytest.raises(ModelLoadError, match=r"unknown aircraft model 'nosuch'.*male"):
        Aircraft("nosuch")


def test_missing_model_file_names_the_file(tmp_path):
    (tmp_path / "aircraft" / "male").mkdir(parents=True)
    with pytest.raises(ModelLoadError, match=str(tmp_path / "aircraft" / "male" / "male.xml")):
        Aircraft("male", root=tmp_path)


@pytest.mark.parametrize(
    ("field", "kwargs"),
    [
        ("alt_m", {"alt_m": 40000.0}),
        ("tas_mps", {"tas_mps": -5.0}),
        ("lat_rad", {"lat_rad": 2.0}),
        ("alt_m", {"alt_m": 2.0}),  # below the terrain
    ],
)
def test_impossible_initial_condition_names_the_field(ac, field, kwargs):
    ic = {"lat_rad": 0.7, "lon_rad": 0.1, "alt_m": 3000.0, "tas_mps": 40.0, "heading_rad": 0.0}
    ic.update(kwargs)
    with pytest.raises(InitialConditionError, match=field):
        ac.set_initial_conditions(**ic)


def test_overfull_tanks_are_refused(ac):
    with pytest.raises(InitialConditionError, match="fuel_kg = 400"):
        ac.set_loading(fuel_kg=400.0, payload_kg=204.0)


def test_writes_are_guarded_against_the_catalogue(ac):
    with pytest.raises(PropertyError, match="not in the catalogue"):
        ac.set("fcs/elevator-cmd-nrom", 0.1)  # typo: JSBSim would silently create it
    with pytest.raises(PropertyError, match="read-only"):
        ac.set("velocities/vtrue-kts", 100.0)
    with pytest.raises(PropertyError, match="non-finite"):
        ac.set("fcs/elevator-cmd-norm", float("nan"))


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["aircraft", "--model", "nosuch"], "unknown aircraft model 'nosuch'"),
        (["calibrate", "--jobs", "0"], "--jobs 0"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(argv, needle):
    out = subprocess.run([sys.executable, "-m", "bench", *argv], capture_output=True, text=True)
    assert out.returncode == 2
    assert needle in out.stderr
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
