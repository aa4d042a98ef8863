"""A `bench run` killed with SIGKILL mid-flight leaves a log readable up to its last flushed
chunk; SIGINT ends the run cleanly with a finished, renamed log."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from bench.mcaplog import read_run, recover_partial

NOMINAL = Path(__file__).resolve().parents[2] / "scenarios" / "nominal.toml"


def _default_sigint() -> None:
    # A shell's background job (and so a CI step run with `&`) starts with SIGINT ignored,
    # which Python inherits; give the child the default disposition, as a terminal would.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "bench", "run", str(NOMINAL), "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=_default_sigint)


def _wait_for_flight(partial: Path, proc: subprocess.Popen, min_bytes: int = 200_000) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if partial.exists() and partial.stat().st_size > min_bytes:
            return
        time.sleep(0.2)
    raise AssertionError("the run did not get into its flight")


def test_sigkill_mid_flight_leaves_the_flushed_chunks_readable(tmp_path):
    proc = _start(tmp_path)
    partial = tmp_path / "nominal-seed0.mcap.partial"
    _wait_for_flight(partial, proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    rec = recover_partial(partial)
    assert not rec.finished
    states = rec.topic("/state")
    assert len(states) > 100
    times = [s["time_s"] for s in states]
    assert times == sorted(times) and times[-1] > 60.0
    assert rec.topic("/plan")  # the plan went out first


def test_sigint_finishes_and_renames_the_log(tmp_path):
    proc = _start(tmp_path)
    _wait_for_flight(tmp_path / "nominal-seed0.mcap.partial", proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 3
    assert "interrupted" in err and "Traceback" not in err
    with read_run(tmp_path / "nominal-seed0.mcap") as run:
        assert run.status == "interrupted"
        assert run.message_counts["/state"] > 100
