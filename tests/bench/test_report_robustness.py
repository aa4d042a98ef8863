"""`bench report` on crafted and cut logs: a cut `.mcap` is read up to its last complete chunk
(a warning says how much was lost); numbers no flight can have, nesting too deep for the
parsers and messages of the wrong shape are one line and exit 2, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.writer import Writer

from bench.cli import main
from bench.mcaplog import RunLogWriter, Topic, schemas
from bench.mcaplog.examples import state_message
from bench.mcaplog.writer import LIBRARY

ROOT = Path(__file__).resolve().parents[2]
DEPTH = 100_000  # far beyond Python's recursion limit (1,000)


def craft(path: Path, messages: list[tuple[str, float, str]],
          metadata: dict[str, dict[str, str]] | None = None) -> Path:
    """An MCAP file as the bench writes it, but with any message text (no encoder checks)."""
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="", library=LIBRARY)
        for name, data in (metadata or {"run": {"scenario": "crafted", "seed": "0"}}).items():
            w.add_metadata(name, data)
        ids: dict[str, int] = {}
        for topic, t, text in messages:
            if topic not in ids:
                name = schemas.DEFAULT_TOPICS[topic]
                sid = w.register_schema(name, schemas.SCHEMA_ENCODING, schemas.schema_bytes(name))
                ids[topic] = w.register_channel(topic, schemas.MESSAGE_ENCODING, sid)
            ns = int(t * 1e9)
            w.add_message(ids[topic], ns, text.encode(), ns, 0)
        w.add_metadata("run_end", {"status": "completed", "reason": "", "messages": "1"})
        w.finish()
    return path


def state(t: float, **fields) -> str:
    return json.dumps({**state_message(t), **fields})


def states(n: int = 10, **fields) -> list[tuple[str, float, str]]:
    return [(Topic.STATE, float(t), state(float(t), **fields)) for t in range(n)]


def plan(**fields) -> tuple[str, float, str]:
    return (Topic.PLAN, 0.0, json.dumps({
        "time_s": 0.0, "plan_index": 0, "reason": "initial", "algorithm": "FH2E1R4",
        "path": ["A", "B"], "durations_s": [100.0], "speeds_mps": [40.0], "fuel_kg": [1.0],
        "g": -1.0, **fields}))


def report(path: Path, tmp_path: Path, capsys) -> tuple[int, str, str]:
    code = main(["report", str(path), "--out", str(tmp_path / f"out-{path.stem}")])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return code, captured.out, captured.err


CRAFTED = {
    "latitude 1e308": (states(lat_deg=1e308), None, "/state lat_deg: value 1e+308 outside"),
    "time infinite": ([(Topic.STATE, 0.0, state(0.0).replace('"time_s":0.0', '"time_s":1e999')
                        .replace('"time_s": 0.0', '"time_s": 1e999'))], None,
                      "/state time_s: value inf outside"),
    "time 1e300": ([(Topic.STATE, 0.0, state(1e300))], None, "/state time_s: value 1e+300"),
    "fuel with 400 digits": ([(Topic.STATE, 0.0, state(0.0)[:-1] + ', "fuel_kg": 1'
                               + "0" * 400 + "}")], None, "OverflowError"),
    "plan duration 1e308": ([*states(), plan(durations_s=[1e+308])], None,
                            "/plan durations_s: value 1e+308 outside"),
    "plan index 10**400": ([*states(), plan(plan_index=10 ** 400)], None, "OverflowError"),
    "event at 1e30 s": ([*states(1), (Topic.EVENTS, 0.0, json.dumps({
        "timestamp": {"sec": 10**30, "nsec": 0}, "level": 2, "name": "x", "message": "m"}))],
        None, "/events time: value 1e+30 outside"),
    "message nested too deeply": ([(Topic.STATE, 0.0, '{"a":' * DEPTH + "1" + "}" * DEPTH)],
                                  None, "RecursionError"),
    "geojson nested too deeply": ([*states(1), (Topic.MAP_PLAN, 0.0, json.dumps(
        {"geojson": "[" * DEPTH}))], None, "RecursionError"),
    "geojson features not a list": ([*states(1), (Topic.MAP_PLAN, 0.0, json.dumps(
        {"geojson": json.dumps({"features": "abc"})}))], None, "AttributeError"),
    "scenario TOML nested too deeply": (states(), {"run": {"scenario": "c", "seed": "0"},
                                                   "scenario": {"toml": "a = " + "[" * DEPTH
                                                                + "]" * DEPTH}},
                                        "RecursionError"),
    "scenario TOML tables nested too deeply": (
        states(), {"run": {"scenario": "c", "seed": "0"},
                   "scenario": {"toml": "a = " + "{b = " * 5000 + "1" + "}" * 5000}},
        "RecursionError"),
    "seed of 5000 digits": (states(), {"run": {"scenario": "c", "seed": "9" * 5000}},
                            "ValueError"),
}


@pytest.mark.parametrize("case", list(CRAFTED))
def test_a_crafted_log_is_one_line_and_exit_2(case, tmp_path, capsys):
    messages, metadata, reason = CRAFTED[case]
    path = craft(tmp_path / "crafted.mcap", messages, metadata)
    code, out, err = report(path, tmp_path, capsys)
    assert code == 2 and out == "", err
    assert err.count("\n") == 1 and err.startswith(f"bench report: error: {path}: "), err
    assert reason in err
    assert len(err) < 700


def test_a_crafted_log_within_bounds_is_reported(tmp_path, capsys):
    path = craft(tmp_path / "fine.mcap", [*states(), plan()])
    code, out, _ = report(path, tmp_path, capsys)
    assert code == 0 and "verdict incomplete" in out


def _long_log(path: Path) -> Path:
    with RunLogWriter(path, scenario="cut", seed=1, chunk_size_bytes=4096) as log:
        for i in range(600):
            log.write(Topic.STATE, float(i), state_message(float(i)))
    return path


@pytest.mark.parametrize("fraction", [0.3, 0.6, 0.95])
def test_a_cut_mcap_is_read_up_to_its_last_complete_chunk(fraction, tmp_path, capsys):
    data = _long_log(tmp_path / "whole.mcap").read_bytes()
    cut = tmp_path / "cut-seed1.mcap"
    cut.write_bytes(data[: int(len(data) * fraction)])
    code, out, err = report(cut, tmp_path, capsys)
    assert code == 0, err
    assert "verdict incomplete" in out
    warnings = [line for line in err.splitlines() if "truncated log" in line]
    assert len(warnings) == 1 and warnings[0].startswith(f"bench report: warning: {cut}: ")
    assert "complete chunks read" in warnings[0] and "bytes lost" in warnings[0]


def test_a_cut_mcap_with_nothing_complete_is_one_line(tmp_path, capsys):
    data = _long_log(tmp_path / "whole.mcap").read_bytes()
    cut = tmp_path / "head.mcap"
    cut.write_bytes(data[:200])
    code, _, err = report(cut, tmp_path, capsys)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(f"bench report: error: {cut}: truncated log with no readable message")


def test_crafted_logs_in_a_subprocess_show_no_traceback(tmp_path):
    path = craft(tmp_path / "deep.mcap", [(Topic.STATE, 0.0, '{"a":' * DEPTH + "1"
                                           + "}" * DEPTH)])
    done = subprocess.run([sys.executable, "-m", "bench", "report", str(path), "--out",
                           str(tmp_path / "o")], capture_output=True, text=True, cwd=ROOT,
                          timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.count("\n") == 1
