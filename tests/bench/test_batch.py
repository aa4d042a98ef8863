"""`bench batch`: scenarios in parallel, worst exit code, JUnit with one case per check and a
violated check as a failure carrying its value and limit. The batch is the session's
tolerance runs (tests/bench/conftest.py): smoke with fuel_rel_tol at half and at twice the
error measured on the session's smoke flight, and a file the loader refuses."""

import xml.etree.ElementTree as ET

import pytest

from bench.batch import junit_xml, row_dicts, summary_lines, worst_exit

pytestmark = pytest.mark.slow


def test_batch_reports_each_run_and_the_worst_exit(tolerance_runs):
    rows = tolerance_runs.rows
    assert [r.path for r in rows] == [str(tolerance_runs.below), str(tolerance_runs.above),
                                      str(tolerance_runs.broken)]
    assert [r.exit_code for r in rows] == [1, 0, 2]
    assert worst_exit(rows) == 2
    assert rows[2].error.endswith("name: expected a string, got int") and not rows[2].result
    assert [d["exit_code"] for d in row_dicts(rows)] == [1, 0, 2]


def test_junit_has_one_case_per_check_and_the_failure_carries_value_and_limit(tolerance_runs):
    rows = tolerance_runs.rows
    below, above, _ = rows
    root = ET.fromstring(junit_xml(rows))
    suites = {s.get("name"): s for s in root}
    assert set(suites) == {"smoke_below", "smoke_above", "broken"}
    for row in (below, above):
        suite = suites[row.result["scenario"]]
        assert [c.get("name") for c in suite] == [c["name"] for c in row.result["checks"]]
        failed = [c["name"] for c in row.result["checks"] if not c["passed"]]
        assert int(suite.get("failures")) == len(failed)
        assert [c.get("name") for c in suite if c.find("failure") is not None] == failed
    assert suites["smoke_above"].get("failures") == "0"
    (fuel,) = [c for c in below.result["checks"] if c["name"] == "mission_fuel_error"]
    failure = suites["smoke_below"].find("testcase[@name='mission_fuel_error']/failure")
    assert failure is not None
    assert failure.get("message") == (
        f"mission_fuel_error: {fuel['value']} % against limit {fuel['limit']}")
    assert fuel["limit"] == pytest.approx(0.5 * tolerance_runs.measured_pct, rel=1e-12)
    assert suites["broken"].get("errors") == "1"
    assert suites["broken"].find("testcase[@name='run']/error") is not None


def test_summary_names_the_failed_check_and_the_load_error(tolerance_runs):
    _, above, broken = tolerance_runs.rows
    _, *lines = summary_lines(tolerance_runs.rows)
    assert len(lines) == 3
    assert lines[0].split()[:2] == ["smoke_below", "1"] and lines[0].endswith(
        "mission_fuel_error")
    assert lines[1].split()[:2] == ["smoke_above", "0"]
    assert f"{above.result['fuel_flown_kg']:.2f}" in lines[1]
    assert lines[2].split()[:2] == ["broken", "2"] and lines[2].endswith(broken.error)
