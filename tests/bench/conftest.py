"""Flights shared by the bench tests: each distinct mission is flown once per test session.

A run is deterministic given its scenario and seed, so every test that reads the smoke flight
reads the same one. The tolerance runs fly the smoke mission again with the fuel check's
tolerance set from the error measured on the first flight (half of it, twice it): the check
must fail below its measured value and pass above it, and the flights, made in other processes,
must log what the first one logged."""

from __future__ import annotations

import json
import signal

import pytest
from shared_flights import (
    SMOKE,
    CliRun,
    ToleranceRuns,
    bench,
    smoke_with_events,
    smoke_with_fuel_tolerance,
)


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> CliRun:
    """scenarios/smoke.toml flown once by `bench run --json` (seed 0)."""
    out = tmp_path_factory.mktemp("smoke-run")
    proc = bench("run", str(SMOKE), "--out", str(out), "--json")
    assert proc.stdout, proc.stderr
    return CliRun(proc, json.loads(proc.stdout), out)


@pytest.fixture(scope="session")
def tolerance_runs(smoke_run, tmp_path_factory) -> ToleranceRuns:
    """smoke flown twice more by `run_batch` (2 workers), fuel_rel_tol at half and at twice the
    error measured on smoke_run, plus a broken file (refused at load: no flight)."""
    from bench.batch import run_batch

    measured = float(smoke_run.checks["mission_fuel_error"]["value"])
    assert measured > 0.0, "a zero error cannot be put outside a tolerance"
    folder = tmp_path_factory.mktemp("tolerance")
    below = smoke_with_fuel_tolerance(folder, "smoke_below", 0.5 * measured / 100.0)
    above = smoke_with_fuel_tolerance(folder, "smoke_above", 2.0 * measured / 100.0)
    broken = folder / "broken.toml"
    broken.write_text("name = 3\n")
    rows = run_batch([below, above, broken], jobs=2, out_dir=folder / "logs")
    return ToleranceRuns(measured, below, above, broken, rows)


@pytest.fixture(scope="session")
def smoke_replan_run(tmp_path_factory) -> CliRun:
    """smoke with a wind event at 900 s (one replan) and one due long after the flight's end,
    flown once by `bench run --json` (seed 0)."""
    out = tmp_path_factory.mktemp("smoke-replan-run")
    proc = bench("run", str(smoke_with_events(out)), "--out", str(out), "--json")
    assert proc.stdout, proc.stderr
    return CliRun(proc, json.loads(proc.stdout), out)


@pytest.fixture
def default_handlers():
    """Python's own SIGINT handler and SIG_DFL for SIGTERM during the test, then as before.

    (A process started in the background may inherit SIGINT ignored; these tests need the
    ordinary dispositions.)
    """
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    yield
    for s, handler in before.items():
        signal.signal(s, handler)
