"""`bench report`: figures and summary from a log alone, checked on a synthetic log of known
content (written with RunLogWriter, schemas validated): two straight legs east of the origin,
a replan mid-way, alarms, supervisor phases, checks with one failure."""

import math
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bench.cli import main
from bench.mcaplog import (
    LogLevel,
    RunLogWriter,
    Topic,
    danger_zone_features,
    geojson_message,
    location_fix,
    log_message,
    path_features,
)
from bench.report import FIGURES, load_run, write_report
from bench.report.map import map_figure
from bench.report.profiles import planned_altitude, planned_fuel
from bench.report.timeline import event_rows, phase_spans

ROOT = Path(__file__).resolve().parents[2]
LAT0, LON0 = 43.6, 1.4
DEG_PER_M_LON = 1.0 / (111_320.0 * math.cos(math.radians(LAT0)))  # about right; shape only
TOML = f"""name = "synthetic"
[aircraft]
fuel_kg = 250.0
payload_kg = 200.0
reserve_kg = 30.0
[[waypoints]]
id = "TOW"
lat_deg = {LAT0}
lon_deg = {LON0}
alt_m = 1500.0
[[waypoints]]
id = "A"
lat_deg = {LAT0}
lon_deg = {LON0 + 24_000 * DEG_PER_M_LON}
alt_m = 3000.0
[[waypoints]]
id = "LW"
lat_deg = {LAT0}
lon_deg = {LON0 + 44_000 * DEG_PER_M_LON}
alt_m = 1500.0
"""
CHECKS = [("landing_reached", True, 1.0, 1.0, "bool"), ("fuel_reserve", True, 235.5, 30.0, "kg"),
          ("mission_fuel_error", False, 3.75, 3.0, "%"),
          ("mission_time_error", True, 0.125, 2.0, "%")]
STATS = {"nodes_developed": 4, "first_admissible_g": -100.0, "best_g": -100.0}
LEGS = [("TOW", "A", 3.0, 3.03, 600.0, 601.5), ("A", "LW", 2.0, 2.02, 400.0, 398.5)]


def write_log(path: Path, *, with_toml: bool = True) -> Path:
    """A 1,000 s run at 1 Hz: TOW->A (600 s, 3 kg planned) then A->LW (400 s, 2 kg), flown at
    1 % more fuel; replan at 700 s from a mid-leg node X0; alarm at 650 s."""
    meta = {"scenario": {"path": "synthetic.toml", "toml": TOML}} if with_toml else {}
    with RunLogWriter(path, scenario="synthetic", seed=3, metadata=meta, validate=True) as log:
        log.write(Topic.PLAN, 0.0, {
            "time_s": 0.0, "plan_index": 0, "reason": "initial", "algorithm": "FH2E1R4",
            "path": ["TOW", "A", "LW"], "durations_s": [600.0, 400.0],
            "speeds_mps": [40.0, 50.0], "fuel_kg": [3.0, 2.0], "g": -100.0, "statistics": STATS})
        log.write(Topic.MAP_PLAN, 0.0, geojson_message(path_features(
            [("TOW", LAT0, LON0), ("LW", LAT0, LON0 + 44_000 * DEG_PER_M_LON)])))
        log.write(Topic.MAP_DANGER_ZONES, 0.0, geojson_message(danger_zone_features(
            [("DG1", LAT0 + 0.05, LON0 + 0.2, 5000.0)])))
        log.write(Topic.SUPERVISOR, 0.0, {"time_s": 0.0, "marking": {"GO": 1}, "fired": None,
                                          "phase": "GO2A"})
        for t in range(1001):
            fuel = 250.0 - 1.01 * (3.0 * min(t, 600) / 600 + 2.0 * max(t - 600, 0) / 400)
            alt = 1500.0 + 1500.0 * min(t, 600) / 600 - 1500.0 * max(t - 600, 0) / 400
            lon = LON0 + (40.0 * min(t, 600) + 50.0 * max(t - 600, 0)) * DEG_PER_M_LON
            log.write(Topic.STATE, float(t), {
                "time_s": float(t), "lat_deg": LAT0, "lon_deg": lon, "alt_m": alt,
                "tas_mps": 40.0 if t < 600 else 50.0, "gs_mps": 40.0 if t < 600 else 50.0,
                "heading_rad": math.pi / 2, "roll_rad": 0.0, "pitch_rad": 0.0, "vs_mps": 0.0,
                "fuel_kg": fuel, "fuel_flow_kg_s": 0.005, "throttle": 0.7, "rpm": 5000.0})
            log.write(Topic.TRACK, float(t), location_fix(t, LAT0, lon, alt))
            log.write(Topic.SETPOINTS, float(t), {
                "time_s": float(t), "leg_from": "TOW" if t < 600 else "A",
                "leg_to": "A" if t < 600 else "LW", "tas_mps": 40.0 if t < 600 else 50.0,
                "alt_m": 3000.0 if t < 600 else 1500.0, "course_rad": math.pi / 2})
            if t % 100 == 50:  # the leak alarm is active from 650 s on
                log.write(Topic.AWARENESS, float(t), {
                    "time_s": float(t), "fuel_est_kg": fuel, "fuel_std_kg": 0.5,
                    "leak_est_kg_s": 0.0, "leak_std_kg_s": 1e-5,
                    "alarms": ["fuel_leak"] if t >= 650 else []})
            if t == 600:
                log.write(Topic.EVENTS, 600.0, log_message(600.0, LogLevel.INFO, "reached A",
                                                           name="guidance"))
                log.write(Topic.SUPERVISOR, 600.0, {"time_s": 600.0, "marking": {"GO": 1},
                                                    "fired": "at_A", "phase": "GO2LW"})
            if t == 650:
                log.write(Topic.EVENTS, 650.0, log_message(650.0, LogLevel.WARNING,
                                                           "alarm: fuel leak", name="awareness"))
            if t == 700:
                log.write(Topic.PLAN, 700.0, {
                    "time_s": 700.0, "plan_index": 1, "reason": "leak", "algorithm": "FH2E1R4",
                    "path": ["X0", "LW"], "durations_s": [300.0], "speeds_mps": [50.0],
                    "fuel_kg": [1.5], "g": -50.0, "statistics": STATS})
        log.write(Topic.EVENTS, 1000.0, log_message(1000.0, LogLevel.INFO, "reached LW",
                                                    name="guidance"))
        for k, (a, b, fp, ff, tp, tf) in enumerate(LEGS):
            log.write(Topic.COMPARISON, 600.0 * (k + 1), {
                "time_s": 600.0 * (k + 1), "leg_index": k, "from": a, "to": b,
                "fuel_planned_kg": fp, "fuel_flown_kg": ff, "time_planned_s": tp,
                "time_flown_s": tf, "arrival_error_s": tf - tp, "xtrack_rms_m": 1.0,
                "xtrack_max_m": 2.0, "alt_err_rms_m": 3.0, "tas_err_rms_kt": 0.5})
        for name, passed, value, limit, unit in CHECKS:
            log.write(Topic.CHECKS, 1000.0, {"time_s": 1000.0, "name": name, "passed": passed,
                                             "value": value, "limit": limit, "unit": unit})
    return path


def write_log_empty(path: Path) -> Path:
    """A log that was opened and closed with no message (e.g. a run stopped at once)."""
    with RunLogWriter(path, scenario="empty", seed=0, validate=True):
        pass
    return path


@pytest.fixture(scope="module")
def log_path(tmp_path_factory) -> Path:
    return write_log(tmp_path_factory.mktemp("report") / "synthetic-seed3.mcap")


@pytest.fixture(scope="module")
def report(log_path, tmp_path_factory):
    return write_report(log_path, tmp_path_factory.mktemp("out"))


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from the IHDR chunk; asserts the PNG signature."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_every_figure_is_a_png_with_more_drawn_than_for_an_empty_run(report, tmp_path):
    empty = write_report(write_log_empty(tmp_path / "empty.mcap"), tmp_path / "empty")
    assert set(report.figures) == set(FIGURES)
    for name, path in report.figures.items():
        (w, h), (w0, h0) = png_size(path), png_size(empty.figures[name])
        assert w == w0 and h >= h0 > 300  # the timeline grows with its rows
        density, density0 = (path.stat().st_size / (w * h),
                             empty.figures[name].stat().st_size / (w0 * h0))
        assert density > 1.2 * density0, name  # compressed bytes per pixel: more was drawn


def test_an_empty_log_still_gives_every_figure_and_says_nothing_was_flown(tmp_path, capsys):
    log = write_log_empty(tmp_path / "empty.mcap")
    assert main(["report", str(log), "--out", str(tmp_path / "out")]) == 0
    assert "nothing was flown" in capsys.readouterr().err
    text = (tmp_path / "out" / "summary.md").read_text()
    assert "verdict: **INCOMPLETE**" in text and "No check was logged" in text
    for name in FIGURES:
        png_size(tmp_path / "out" / f"{name}.png")


def test_summary_lists_every_check_with_value_limit_and_unit(report):
    text = report.summary.read_text()
    rows = {line.split("|")[1].strip(): line for line in text.splitlines()
            if line.startswith("| ")}
    for name, passed, value, limit, unit in CHECKS:
        cells = [c.strip() for c in rows[name].split("|")[1:-1]]
        assert cells == [name, "pass" if passed else "**FAIL**", f"{value:g}", f"{limit:g}",
                         unit]
    assert "verdict: **FAIL** — failed: mission_fuel_error" in text
    for name in FIGURES:
        assert f"({name}.png)" in text


def test_summary_compares_each_leg_and_the_mission(report):
    text = report.summary.read_text()
    for a, b, fp, ff, _tp, _tf in LEGS:
        row = next(line for line in text.splitlines() if f"| {a}→{b} |" in line)
        assert f"{100 * (ff - fp) / fp:+.2f}" in row
    mission = next(line for line in text.splitlines() if line.startswith("| fuel, kg"))
    assert f"{100 * (5.05 - 5.0) / 5.0:+.2f}" in mission


def test_planned_fuel_is_piecewise_linear_from_the_flown_fuel_at_plan_time(report):
    run = report.run
    t0, f0 = planned_fuel(run.plans[0], run)
    np.testing.assert_allclose(t0, [0.0, 600.0, 1000.0])
    np.testing.assert_allclose(f0, [250.0, 247.0, 245.0])
    t1, f1 = planned_fuel(run.plans[1], run)
    flown_at_700 = 250.0 - 1.01 * (3.0 + 2.0 * 100 / 400)
    np.testing.assert_allclose(t1, [700.0, 1000.0])
    np.testing.assert_allclose(f1, [flown_at_700, flown_at_700 - 1.5])
    assert run.reserve_kg == 30.0


def test_planned_altitude_uses_waypoints_and_the_flown_altitude_at_a_mid_leg_start(report):
    run = report.run
    _, alt0 = planned_altitude(run.plans[0], run.waypoints, run)
    np.testing.assert_allclose(alt0, [1500.0, 3000.0, 1500.0])
    _, alt1 = planned_altitude(run.plans[1], run.waypoints, run)
    np.testing.assert_allclose(alt1, [3000.0 - 1500.0 * 100 / 400, 1500.0])


def test_map_draws_every_plan_with_the_latest_emphasised(report):
    ax = map_figure(report.run).axes[0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    old, latest = lines["plan 0 (initial)"], lines["plan 1 (leak)"]
    assert latest.get_linewidth() > old.get_linewidth()
    assert len(latest.get_xdata()) == 2 and len(old.get_xdata()) == 3
    assert len(ax.patches) == 1  # DG1
    east_km = lines["flown track"].get_xdata()
    assert east_km[-1] == pytest.approx(44.0, rel=0.01)  # 600 s at 40 m/s + 400 s at 50 m/s


def test_timeline_rows_and_supervisor_phases(report):
    rows = event_rows(report.run)
    assert [label for _, label in rows["waypoints"]] == ["A", "LW"]
    # the logged alarm and the onset of the awareness alarm (once, though logged 4 times)
    assert [(t, label) for t, label in rows["alarms"]] == [(650.0, "alarm: fuel leak"),
                                                         (650.0, "alarm: fuel_leak")]
    assert rows["replans"] == [(700.0, "plan 1: leak")]
    assert phase_spans(report.run, 1000.0) == [(0.0, 600.0, "GO2A"), (600.0, 1000.0, "GO2LW")]


def test_reserve_falls_back_to_the_reserve_check_without_scenario_text(tmp_path):
    run = load_run(write_log(tmp_path / "bare.mcap", with_toml=False))
    assert run.reserve_kg == 30.0  # the fuel_reserve check's limit
    assert set(run.waypoints) == {"TOW", "LW"}  # from the map plan's points
    assert any("no scenario text" in n for n in run.notes)


def test_default_output_folder_is_logs_report_run_name(log_path, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["report", str(log_path)]) == 0
    out = tmp_path / "logs" / "report-synthetic-seed3"
    assert {p.name for p in out.iterdir()} == {f"{n}.png" for n in FIGURES} | {"summary.md"}
    assert "verdict fail" in capsys.readouterr().out


@pytest.mark.parametrize("content", [None, b"", b"not an mcap file at all\n" * 50])
def test_missing_or_unreadable_log_is_one_line_and_exit_2(tmp_path, capsys, content):
    path = tmp_path / "run.mcap"
    if content is not None:
        path.write_bytes(content)
    assert main(["report", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"bench report: error: {path}: ")
    assert not (tmp_path / "out").exists()


def test_partial_log_is_reported_up_to_its_last_complete_chunk(log_path, tmp_path, capsys):
    data = log_path.read_bytes()
    partial = tmp_path / "killed.mcap.partial"
    partial.write_bytes(data[: len(data) * 2 // 3])  # a writer killed two thirds in
    assert main(["report", str(partial), "--out", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    assert "unfinished log" in captured.err and "verdict incomplete" in captured.out
    text = (tmp_path / "out" / "summary.md").read_text()
    assert "verdict: **INCOMPLETE**" in text
    head = tmp_path / "head.mcap.partial"
    head.write_bytes(data[:200])  # nothing but the header: nothing to report
    assert main(["report", str(head), "--out", str(tmp_path / "out2")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_report_process_leaves_pyplot_alone_and_errors_without_traceback(log_path, tmp_path):
    code = ("import sys; from bench.report import write_report; "
            f"write_report({str(log_path)!r}, {str(tmp_path / 'o')!r}); "
            "print('matplotlib.pyplot' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0 and done.stdout.strip() == "False", done.stderr
    done = subprocess.run([sys.executable, "-m", "bench", "report", str(tmp_path / "no.mcap")],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip() == f"bench report: error: {tmp_path / 'no.mcap'}: no such log file"


def test_corrupted_bytes_give_a_report_error_naming_the_file_never_another_exception(
        log_path, tmp_path):
    from bench.report import ReportError

    data = log_path.read_bytes()
    rng = np.random.default_rng(5)
    refused = 0
    for k in range(20):
        bad = bytearray(data)
        at = int(rng.integers(16, len(data) - 64))
        bad[at:at + 48] = rng.integers(0, 256, 48, dtype=np.uint8).tobytes()
        path = tmp_path / f"bad{k}.mcap"
        path.write_bytes(bytes(bad))
        try:
            load_run(path)
        except ReportError as exc:
            refused += 1
            assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
    assert refused >= 10  # 12 of these 20 (seed 5): the rest hit bytes the reader skips
