"""`bench.errors`: every exception class of every layer gets the exit code its meaning says."""

from __future__ import annotations

import pytest

from aircraft import errors as air
from bench import errors as be
from bench.batch import _run_one
from bench.cli import main
from bench.errors import ExitCode, exit_code_of, message_of
from bench.mcaplog import errors as log
from guidance.flight_plan import FlightPlanError

CASES = [
    (be.InputError("x"), ExitCode.BAD_INPUT),
    (be.ScenarioError("s.toml", "mission.nodes", "missing"), ExitCode.BAD_INPUT),
    (be.ReportError("run.mcap: no such log file"), ExitCode.BAD_INPUT),
    (be.UsageError("--jobs 0"), ExitCode.BAD_INPUT),
    (be.RunError("x"), ExitCode.RUN_FAILED),
    (be.SupervisorError("net"), ExitCode.RUN_FAILED),
    (air.InputError("x"), ExitCode.BAD_INPUT),
    (air.ModelLoadError("no model"), ExitCode.BAD_INPUT),
    (air.InitialConditionError("alt"), ExitCode.BAD_INPUT),
    (air.PropertyError("prop"), ExitCode.BAD_INPUT),
    (air.PerformanceTableError("stale"), ExitCode.BAD_INPUT),
    (air.AircraftError("x"), ExitCode.RUN_FAILED),
    (air.TrimFailure("stall"), ExitCode.RUN_FAILED),
    (air.SimulationDiverged("nan"), ExitCode.RUN_FAILED),
    (FlightPlanError("leg A->B: too fast"), ExitCode.RUN_FAILED),
    (log.LogReadError("run.mcap: bad magic"), ExitCode.BAD_INPUT),
    (log.McapLogError("x"), ExitCode.RUN_FAILED),
    (log.MessageValidationError("/state", "lat", "not a number"), ExitCode.RUN_FAILED),
    (log.UnknownTopicError("/nowhere"), ExitCode.RUN_FAILED),
    (log.WriterStateError("not open"), ExitCode.RUN_FAILED),
    (KeyboardInterrupt(), ExitCode.RUN_FAILED),
    (NotImplementedError("bypass arcs"), ExitCode.RUN_FAILED),
    (ZeroDivisionError("internal"), ExitCode.RUN_FAILED),
]


@pytest.mark.parametrize(("exc", "code"), CASES, ids=[type(e).__name__ for e, _ in CASES])
def test_each_class_has_the_code_its_meaning_says(exc, code):
    assert exit_code_of(exc) is code


def test_bench_errors_are_not_aircraft_errors():
    for cls in (be.BenchError, be.InputError, be.RunError, be.ScenarioError, be.ReportError,
                be.UsageError, be.SupervisorError):
        assert not issubclass(cls, air.AircraftError), cls
    assert issubclass(be.ScenarioError, be.InputError)
    assert issubclass(be.SupervisorError, be.RunError)


def test_scenario_error_keeps_its_constructor_and_message():
    exc = be.ScenarioError("s.toml", "wind.speed_mps", "must be >= 0")
    assert str(exc) == "s.toml: wind.speed_mps: must be >= 0"
    assert (exc.path, exc.key, exc.reason) == ("s.toml", "wind.speed_mps", "must be >= 0")


def test_messages_as_the_cli_prints_them():
    assert message_of(be.ScenarioError("f", "k", "r")) == "error: f: k: r"
    assert message_of(air.TrimFailure("stall")) == "failed: stall"
    assert message_of(KeyboardInterrupt()) == "interrupted"
    assert message_of(log.WriterStateError("not open")) == "failed: run log: not open"
    assert message_of(NotImplementedError("bypass")) == "failed: not supported: bypass"


def test_cli_exits_2_on_a_scenario_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[mission]\nnodes = 3\n")
    assert main(["run", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"bench run: error: {bad}") and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_cli_exits_3_on_a_run_error(monkeypatch, capsys):
    import bench.commands.report as report_cmd

    def broken(args):
        raise be.SupervisorError("plan_ready before start()")

    monkeypatch.setattr(report_cmd, "run", broken)
    assert main(["report", "whatever.mcap"]) == 3
    assert capsys.readouterr().err == "bench report: failed: plan_ready before start()\n"


def test_batch_worker_gives_2_for_a_scenario_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("not toml [")
    row = _run_one(str(bad), 0, str(tmp_path))
    assert row.exit_code == ExitCode.BAD_INPUT and str(bad) in row.error


def test_planner_input_errors_are_bad_input():
    from planner.optw import OptwFormatError
    from planner.search import MissionTooLargeError

    assert exit_code_of(OptwFormatError("f.txt", 3, "x", "must be finite")) == ExitCode.BAD_INPUT
    assert exit_code_of(MissionTooLargeError("500 waypoints above 400")) == ExitCode.BAD_INPUT
