"""Scenarios made to violate a check (`scenarios/violations/CHECK.toml`) fail with exit 1,
and `bench run` prints that check as FAIL with the value and limit its log records."""

import pytest
from shared_flights import ROOT, bench

from bench.mcaplog import read_run

VIOLATIONS = sorted((ROOT / "scenarios" / "violations").glob("*.toml"))


@pytest.mark.slow
@pytest.mark.parametrize("path", VIOLATIONS, ids=[p.stem for p in VIOLATIONS])
def test_violation_scenario_fails_its_check(path, tmp_path):
    proc = bench("run", str(path), "--out", str(tmp_path))
    assert proc.returncode == 1, proc.stderr
    (log,) = tmp_path.glob("*.mcap")
    with read_run(log) as run:
        checks = {c["name"]: c for c in run.topic("/checks")}
    failed = checks[path.stem]
    assert failed["passed"] is False
    # the printed line is the logged check: FAIL, its value and limit as `bench run` formats them
    (line,) = [ln for ln in proc.stdout.splitlines() if f" {path.stem} " in ln]
    assert line.split()[:2] == ["FAIL", path.stem]
    assert f"{failed['value']:12.4g}" in line and line.endswith(f"limit {failed['limit']:.4g}")
    # and it is the only failing line when it is the only failed check
    fails = sorted(name for name, c in checks.items() if not c["passed"])
    assert sorted(ln.split()[1] for ln in proc.stdout.splitlines()
                  if ln.strip().startswith("FAIL")) == fails
