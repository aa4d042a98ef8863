"""`bench batch`: scenarios in parallel, worst exit code, JUnit with one case per check and a
violated check as a failure carrying its value and limit."""

import xml.etree.ElementTree as ET
from pathlib import Path

from bench.batch import junit_xml, run_batch, summary_lines, worst_exit

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"


def test_batch_reports_each_run_and_the_worst_exit(tmp_path):
    strict = tmp_path / "strict.toml"
    strict.write_text(SMOKE.read_text().replace('name = "smoke"', 'name = "strict"')
                      + "\n[checks]\nfuel_rel_tol = 0.00001\n")
    broken = tmp_path / "broken.toml"
    broken.write_text("name = 3\n")
    rows = run_batch([SMOKE, strict, broken], jobs=2, out_dir=tmp_path)
    assert [r.exit_code for r in rows] == [0, 1, 2]
    assert worst_exit(rows) == 2
    root = ET.fromstring(junit_xml(rows))
    suites = {s.get("name"): s for s in root}
    assert suites["smoke"].get("failures") == "0"
    failure = suites["strict"].find("testcase[@name='mission_fuel_error']/failure")
    assert failure is not None and "against limit 0.001" in failure.get("message")
    assert suites["broken"].get("errors") == "1"
    table = "\n".join(summary_lines(rows))
    assert "mission_fuel_error" in table and "expected a string" in table
