"""Every command exits 0, 1, 2 or 3 with one line on stderr, never a traceback: known errors
with their own message, bad flags through argparse, the file system's refusals, signals, and
anything else as an internal error whose trace is saved to a file."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bench.cli import main
from bench.mcaplog import read_run

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.toml"
OPTW = ROOT / "tests" / "planner" / "data" / "optw_r10.txt"


def bench(*argv: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """`python -m bench ARGV...` from the repository root."""
    return subprocess.run([sys.executable, "-m", "bench", *argv], capture_output=True,
                          text=True, cwd=ROOT, timeout=timeout)


def one_line(err: str) -> str:
    """The single line of `err` (asserting there is one and no traceback)."""
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


# -- flags: argparse's one-line usage error, exit 2, before anything runs -------------------
BAD_FLAGS = [
    (("run", str(SMOKE), "--seed", "-1"), "argument --seed: -1: must be >= 0"),
    (("run", str(SMOKE), "--seed", "x"), "argument --seed: 'x' is not an integer"),
    (("run", str(SMOKE), "--algorithm", "ZZZ"), "argument --algorithm: bad algorithm name"),
    (("plan", str(SMOKE), "--budget-nodes", "0"), "argument --budget-nodes: 0: must be >= 1"),
    (("plan", str(SMOKE), "--budget-s", "nan"), "argument --budget-s: nan: must be a finite"),
    (("plan", str(SMOKE), "--budget-s", "inf"), "argument --budget-s: inf: must be a finite"),
    (("plan", str(SMOKE), "--budget-s", "0"), "argument --budget-s: 0: must be a finite"),
    (("plan", str(SMOKE), "--algorithm", "F"), "argument --algorithm: bad algorithm name"),
    (("plan", "--optw", str(OPTW), "--seed", "-3"), "argument --seed: -3: must be >= 0"),
    (("algorithms", str(SMOKE), "--budget-nodes", "-5"),
     "argument --budget-nodes: -5: must be >= 1"),
    (("algorithms", str(SMOKE), "--budget-s=-inf"), "argument --budget-s: -inf: must be"),
    (("algorithms", str(SMOKE), "--variants", "FH2E1R4,NOPE"),
     "argument --variants: bad algorithm name 'NOPE'"),
]


@pytest.mark.parametrize(("argv", "message"), BAD_FLAGS, ids=[" ".join(a[:1] + a[2:])
                                                              for a, _ in BAD_FLAGS])
def test_a_bad_flag_is_argparse_usage_error_and_exit_2(argv, message, tmp_path):
    out = bench(*argv, "--out", str(tmp_path / "out")) if argv[0] in ("run", "calibrate") \
        else bench(*argv)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr and out.stdout == ""
    last = out.stderr.strip().splitlines()[-1]
    assert last.startswith(f"bench {argv[0]}: error: {message}"), last
    assert not (tmp_path / "out").exists()  # refused before anything ran


# -- known errors: their code and their one line --------------------------------------------
def test_a_flight_plan_error_is_exit_3_one_line(monkeypatch, capsys):
    import bench.run
    from guidance.flight_plan import FlightPlanError

    def refuse(*args, **kwargs):
        raise FlightPlanError("leg TOW->ENU1: too fast")

    monkeypatch.setattr(bench.run, "run_scenario", refuse)
    assert main(["run", str(SMOKE)]) == 3
    assert one_line(capsys.readouterr().err) == "bench run: failed: leg TOW->ENU1: too fast"


def test_an_unknown_exception_is_an_internal_error_with_its_trace_saved(tmp_path, monkeypatch,
                                                                        capsys):
    import bench.run

    def bug(*args, **kwargs):
        return {}["missing key"]

    monkeypatch.setattr(bench.run, "run_scenario", bug)
    assert main(["run", str(SMOKE), "--out", str(tmp_path), "--seed", "4"]) == 3
    line = one_line(capsys.readouterr().err)
    trace = tmp_path / "smoke-seed4.trace.txt"
    assert line == (f"bench run: internal error: KeyError: 'missing key' (trace saved to "
                    f"{trace})")
    text = trace.read_text()
    assert text.startswith("Traceback") and "def bug" not in text and "in bug" in text
    assert main(["run", str(SMOKE), "--out", str(tmp_path), "--seed", "4"]) == 3
    assert "smoke-seed4-2.trace.txt" in capsys.readouterr().err  # the first trace is kept


def test_an_internal_error_without_out_dir_saves_its_trace_in_the_cwd(tmp_path, monkeypatch,
                                                                       capsys):
    import bench.commands.aircraft_card as card

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(card, "run", lambda args: 1 / 0)
    assert main(["aircraft"]) == 3
    line = one_line(capsys.readouterr().err)
    assert line.startswith("bench aircraft: internal error: ZeroDivisionError: division by zero"
                           " (trace saved to ")
    assert (tmp_path / "bench-aircraft.trace.txt").is_file()


@pytest.mark.parametrize("code", [7, "a message", True])
def test_a_handler_returning_or_exiting_with_another_code_gives_3(code, monkeypatch, capsys,
                                                                   tmp_path):
    import bench.commands.aircraft_card as card

    monkeypatch.chdir(tmp_path)  # where the internal error's trace goes
    def weird(args):
        if isinstance(code, str):
            sys.exit(code)
        return code

    monkeypatch.setattr(card, "run", weird)
    assert main(["aircraft"]) == 3
    capsys.readouterr()


# -- the file system: one line naming the path, exit 3 --------------------------------------
def test_out_is_a_file_or_below_a_file(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("not a folder")
    for out in (afile, afile / "below"):
        done = bench("run", str(SMOKE), "--out", str(out))
        assert done.returncode == 3, done.stderr
        line = one_line(done.stderr)
        assert line.startswith(f"bench run: failed: run log: {out}: cannot create the log "
                               "folder: "), line
    assert afile.read_text() == "not a folder"


def test_read_only_out_is_one_line_naming_the_log(tmp_path, monkeypatch, capsys):
    import bench.mcaplog.writer as writer

    real_open = os.open

    def read_only(path, flags, mode=0o777, **kw):
        if str(path).startswith(str(tmp_path)) and flags & os.O_CREAT:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
        return real_open(path, flags, mode, **kw)

    monkeypatch.setattr(writer.os, "open", read_only)
    assert main(["run", str(SMOKE), "--out", str(tmp_path)]) == 3
    assert one_line(capsys.readouterr().err) == (
        f"bench run: failed: run log: {tmp_path / 'smoke-seed0.mcap.partial'}: cannot create "
        "the log: Permission denied")


def test_a_full_disk_is_one_line_naming_the_log(tmp_path, monkeypatch, capsys):
    import bench.mcaplog.writer as writer

    real_fdopen = os.fdopen

    def full_disk(fd, *args, **kwargs):
        os.close(fd)
        return real_fdopen(os.open("/dev/full", os.O_WRONLY), *args, **kwargs)

    monkeypatch.setattr(writer.os, "fdopen", full_disk)
    assert main(["run", str(SMOKE), "--out", str(tmp_path)]) == 3
    assert one_line(capsys.readouterr().err) == (
        f"bench run: failed: run log: {tmp_path / 'smoke-seed0.mcap.partial'}: cannot write "
        "the log: No space left on device")


def test_a_scenario_nested_too_deeply_is_bad_input(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text('name = "deep"\nx = ' + "[" * 50_000 + "]" * 50_000 + "\n")
    for argv in (("run", str(deep), "--out", str(tmp_path / "o")), ("plan", str(deep))):
        done = bench(*argv)
        assert done.returncode == 2, done.stderr
        assert one_line(done.stderr).startswith(f"bench {argv[0]}: error: {deep}")


# -- signals: SIGTERM as SIGINT, a second one too: exit 3, one line, a finished log ---------
def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # a background job starts with SIGINT ignored


def _flying(out: Path) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "bench", "run", str(SMOKE), "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT, preexec_fn=_default_sigint)
    partial = out / "smoke-seed0.mcap.partial"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if partial.exists() and partial.stat().st_size > 20_000:
            return proc
        time.sleep(0.05)
    proc.kill()
    raise AssertionError(f"the run did not get into its flight: {proc.communicate()}")


@pytest.mark.parametrize("signals", [(signal.SIGTERM,), (signal.SIGINT, signal.SIGINT),
                                     (signal.SIGTERM, signal.SIGINT)],
                         ids=["SIGTERM", "SIGINT twice", "SIGTERM then SIGINT"])
def test_stop_signals_give_3_one_line_and_a_finished_log(tmp_path, signals):
    proc = _flying(tmp_path)
    for s in signals:
        proc.send_signal(s)
        # CPython runs the handlers of signals pending together in signal-number order
        # (SIGINT before SIGTERM, whatever came first): space them so the first is handled
        # first (at 10 ms, SIGTERM then SIGINT once read "interrupted (SIGINT)" on a clean CI)
        time.sleep(0.25)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 3, err
    name = signal.Signals(signals[0]).name
    assert one_line(err) == f"bench run: interrupted ({name})"
    with read_run(tmp_path / "smoke-seed0.mcap") as log:
        assert log.status == "interrupted"
