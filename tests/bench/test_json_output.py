"""Every command's `--json` is RFC 8259 JSON: no NaN or Infinity (non-finite numbers are null)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from bench.cli import main
from bench.commands.options import dumps_json

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.toml"
OPTW = ROOT / "tests" / "planner" / "data" / "optw_r10.txt"


def _refuse(constant: str):
    raise ValueError(f"not RFC 8259 JSON: {constant}")


def strict(text: str):
    """`json.loads` that refuses NaN, Infinity and -Infinity."""
    return json.loads(text, parse_constant=_refuse)


def test_dumps_json_writes_non_finite_numbers_as_null():
    text = dumps_json({"a": math.nan, "b": [-math.inf, 1.5, (math.inf,)], "c": {"d": 2}})
    assert strict(text) == {"a": None, "b": [None, 1.5, [None]], "c": {"d": 2}}


def test_strict_parsing_refuses_what_json_dumps_writes_by_default():
    with pytest.raises(ValueError, match="NaN"):
        strict(json.dumps({"a": math.nan}))


def test_plan_json_with_non_finite_statistics_is_valid(monkeypatch, capsys):
    import planner.report

    real = planner.report.result_to_dict

    def with_nan(result):
        out = real(result)
        return {**out, "g": math.nan, "best": {"g": -math.inf, "time_s": math.inf}}

    monkeypatch.setattr(planner.report, "result_to_dict", with_nan)
    assert main(["plan", str(SMOKE), "--budget-nodes", "50", "--json"]) == 0
    out = strict(capsys.readouterr().out)
    assert out["g"] is None and out["best"] == {"g": None, "time_s": None}


def test_optw_json_with_non_finite_values_is_valid(monkeypatch, capsys):
    import planner.report

    real = planner.report.optw_to_dict
    monkeypatch.setattr(planner.report, "optw_to_dict", lambda *a, **k: {
        **real(*a, **k), "g": -math.inf, "end_time_s": math.nan})
    assert main(["plan", "--optw", str(OPTW), "--budget-nodes", "20", "--json"]) == 0
    out = strict(capsys.readouterr().out)
    assert out["g"] is None and out["end_time_s"] is None


def test_an_optw_file_with_non_finite_numbers_is_bad_input(tmp_path, capsys):
    bad = tmp_path / "bad.txt"
    bad.write_text("1 2 2 1\n0 0\n0 0 0 0 0 0 0 0 100\n1 1 1 1 inf 0 0 0 50\n"
                   "2 2 2 1 nan 0 0 0 50\n")
    assert main(["plan", "--optw", str(bad), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == (f"bench plan: error: --optw {bad}:4:5: S (profit): must be finite, "
                            "got 'inf'\n")


@pytest.mark.parametrize("argv", [
    ("plan", str(SMOKE), "--budget-nodes", "50", "--json"),
    ("plan", "--optw", str(OPTW), "--budget-nodes", "20", "--json"),
    ("algorithms", str(SMOKE), "--variants", "FH2E1R4,FH3E2R2", "--budget-nodes", "30",
     "--json"),
    pytest.param(("aircraft", "--json"), marks=pytest.mark.slow),  # trims the card (~7 s)
], ids=["plan", "plan-optw", "algorithms", "aircraft"])
def test_each_command_prints_strict_json(argv):
    done = subprocess.run([sys.executable, "-m", "bench", *argv], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)
    assert done.returncode in (0, 1), done.stderr
    assert isinstance(strict(done.stdout), dict)


@pytest.mark.slow  # flies the smoke mission
def test_run_prints_strict_json(smoke_run):
    obj = strict(smoke_run.proc.stdout)
    assert obj["scenario"] == "smoke" and Path(obj["mcap"]).is_file()
