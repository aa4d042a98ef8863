"""`bench report` on a real log: the smoke scenario flown once by `bench run` (what run.py
writes today), its report checked against the run's own `--json` result."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bench.cli import main
from bench.report import FIGURES, load_run

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.toml"


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("smoke")
    proc = subprocess.run([sys.executable, "-m", "bench", "run", str(SMOKE), "--out", str(out),
                           "--json"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    return result, Path(result["mcap"])


@pytest.mark.slow
def test_report_of_a_flown_run_agrees_with_the_runs_result(smoke, tmp_path, capsys):
    result, log = smoke
    assert main(["report", str(log), "--out", str(tmp_path)]) == 0
    assert f"verdict {result['verdict']}" in capsys.readouterr().out
    assert {p.name for p in tmp_path.iterdir()} == {f"{n}.png" for n in FIGURES} | {"summary.md"}
    run = load_run(log)
    assert [(c.name, c.passed, c.value, c.limit, c.unit) for c in run.checks] == [
        (c["name"], c["passed"], c["value"], c["limit"], c["unit"]) for c in result["checks"]]
    assert [leg["fuel_flown_kg"] for leg in run.legs] == [
        leg["fuel_flown_kg"] for leg in result["legs"]]
    assert run.reserve_kg == 30.0  # aircraft.reserve_kg of scenarios/smoke.toml
    assert run.plans[0].path == tuple(result["path"])
    reached = [e.message.removeprefix("reached ") for e in run.events]
    assert reached == result["path"][1:]
    text = (tmp_path / "summary.md").read_text()
    for c in result["checks"]:
        assert f"| {c['name']} | {'pass' if c['passed'] else '**FAIL**'} |" in text
