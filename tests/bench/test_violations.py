"""Scenarios made to violate a check (`scenarios/violations/CHECK.toml`) fail with exit 1 and
name that check with its value and limit."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

VIOLATIONS = sorted((Path(__file__).resolve().parents[2] / "scenarios" / "violations")
                    .glob("*.toml"))


@pytest.mark.parametrize("path", VIOLATIONS, ids=[p.stem for p in VIOLATIONS])
def test_violation_scenario_fails_its_check(path, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "bench", "run", str(path), "--out",
                           str(tmp_path), "--json"], capture_output=True, text=True)
    assert proc.returncode == 1, proc.stderr
    checks = {c["name"]: c for c in json.loads(proc.stdout)["checks"]}
    failed = checks[path.stem]
    assert not failed["passed"]
    assert failed["value"] is not None and failed["limit"] is not None
