"""Crash safety: SIGINT and SIGTERM finish the log; SIGKILL leaves its flushed chunks readable."""

from __future__ import annotations

import signal
import struct
import subprocess
import sys
import textwrap
import time

import pytest

from bench.mcaplog import (
    RunLogWriter,
    Topic,
    WriterStateError,
    partial_path,
    read_run,
    recover_partial,
    salvage,
)
from bench.mcaplog.examples import state_message


def _spin():
    """Run some bytecode so that a pending Python-level signal handler gets its turn."""
    total = 0
    for i in range(1000):
        total += i
    return total


# -- in-process ----------------------------------------------------------------------------------
def test_sigint_finishes_the_log_restores_handlers_and_raises_keyboard_interrupt(
        tmp_path, default_handlers):
    path = tmp_path / "run.mcap"
    log = RunLogWriter(path, scenario="int", seed=1)
    with pytest.raises(KeyboardInterrupt), log:
        assert signal.getsignal(signal.SIGINT) == log._on_signal
        for i in range(20):
            log.write(Topic.STATE, i / 10, state_message(i / 10, i))
        signal.raise_signal(signal.SIGINT)
        _spin()
        pytest.fail("KeyboardInterrupt did not reach the caller")
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    assert path.exists() and not partial_path(path).exists()
    with read_run(path) as run:
        assert (run.status, run.metadata["run_end"]["reason"]) == ("interrupted", "SIGINT")
        assert run.topic(Topic.STATE) == [state_message(i / 10, i) for i in range(20)]


def test_sigterm_is_passed_on_to_the_callers_handler_after_finishing(tmp_path,
                                                                      default_handlers):
    class TerminatedError(Exception):
        pass

    seen = []

    def on_term(signum, frame):
        seen.append(signum)
        raise TerminatedError

    signal.signal(signal.SIGTERM, on_term)
    path = tmp_path / "run.mcap"
    with pytest.raises(TerminatedError), RunLogWriter(path, scenario="term", seed=1) as log:
        log.write(Topic.STATE, 0.0, state_message(0.0))
        signal.raise_signal(signal.SIGTERM)
        _spin()
    assert seen == [signal.SIGTERM]
    assert signal.getsignal(signal.SIGTERM) is on_term
    with read_run(path) as run:
        assert (run.status, run.metadata["run_end"]["reason"]) == ("interrupted", "SIGTERM")


def test_an_ignored_signal_still_finishes_the_log_and_the_caller_goes_on(tmp_path,
                                                                         default_handlers):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    path = tmp_path / "run.mcap"
    log = RunLogWriter(path, scenario="ign", seed=1).open()
    log.write(Topic.STATE, 0.0, state_message(0.0))
    signal.raise_signal(signal.SIGTERM)
    _spin()
    assert not log.is_open and log.status == "interrupted" and path.exists()
    with pytest.raises(WriterStateError, match="not open"):
        log.write(Topic.STATE, 1.0, state_message(1.0))
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_IGN


def test_a_signal_during_a_write_is_deferred_until_the_write_is_complete(
        tmp_path, default_handlers, monkeypatch):
    original = RunLogWriter._register
    calls = []

    def register(self, topic, schema_name):  # the SDK channel's log, under fire
        channel = original(self, topic, schema_name)
        sdk_log = self._logs[topic]

        def log_under_fire(*args):
            calls.append(1)
            if len(calls) == 3:  # the signal arrives while the writer is inside its 3rd write
                signal.raise_signal(signal.SIGINT)
                _spin()  # the handler runs here, in the middle of the write
            return sdk_log(*args)

        self._logs[topic] = log_under_fire
        return channel

    monkeypatch.setattr(RunLogWriter, "_register", register)
    path = tmp_path / "run.mcap"
    # each message handed to the SDK as it is written: the signal comes within the 3rd write
    with pytest.raises(KeyboardInterrupt), RunLogWriter(path, scenario="mid", seed=1,
                                                        batch_messages=1) as log:
        for i in range(10):
            log.write(Topic.STATE, float(i), state_message(float(i), i))
    with read_run(path) as run:  # the interrupted write went in whole, and nothing after it
        assert run.topic(Topic.STATE) == [state_message(float(i), i) for i in range(3)]
        assert run.status == "interrupted"


def test_no_handlers_are_installed_when_asked_not_to(tmp_path, default_handlers):
    with RunLogWriter(tmp_path / "run.mcap", scenario="t", seed=1, handle_signals=False):
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# -- in a child process --------------------------------------------------------------------------
CHILD = textwrap.dedent("""
    import signal, sys, time
    from bench.mcaplog import RunLogWriter, Topic
    from bench.mcaplog.examples import state_message

    signal.signal(signal.SIGINT, signal.default_int_handler)  # whatever the parent had
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    path, mode = sys.argv[1], sys.argv[2]
    if mode == "flushed":  # 500 messages flushed, 30 more in the open chunk, then wait
        with RunLogWriter(path, scenario="kill", seed=5, flush_interval_s=1e9) as log:
            for i in range(530):
                log.write(Topic.STATE, i / 10, state_message(i / 10, i))
                if i == 499:
                    log.flush()
            print("ready", flush=True)
            time.sleep(60)
    else:  # write for ever in chunks of 4 KiB
        with RunLogWriter(path, scenario="loop", seed=5, chunk_size_bytes=4096) as log:
            i = 0
            while True:
                log.write(Topic.STATE, i / 10, state_message(i / 10, i))
                i += 1
                if i == 3000:
                    print("ready", flush=True)
""")


def _start(tmp_path, mode):
    path = tmp_path / "run.mcap"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(path), mode],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = child.stdout.readline()
    if line.strip() != "ready":
        child.kill()
        pytest.fail(f"child did not start: {child.stderr.read()}")
    return child, path


def _stop(child, signum):
    child.send_signal(signum)
    _, stderr = child.communicate(timeout=60)
    return child.returncode, stderr


def _assert_prefix_of_the_loop(messages, at_least):
    assert len(messages) >= at_least
    assert messages == [state_message(i / 10, i) for i in range(len(messages))]


def test_sigkill_loses_only_the_unflushed_chunk(tmp_path):
    child, path = _start(tmp_path, "flushed")
    returncode, _ = _stop(child, signal.SIGKILL)
    assert returncode == -signal.SIGKILL
    assert not path.exists() and partial_path(path).exists()
    recovered = recover_partial(partial_path(path))
    assert not recovered.finished and recovered.chunks == 1
    assert recovered.bytes_lost <= 256 * 1024  # at most the chunk being filled
    assert recovered.metadata == {"run": {"scenario": "kill", "seed": "5"}}
    assert recovered.topic(Topic.STATE) == [state_message(i / 10, i) for i in range(500)]


def test_sigkill_mid_write_leaves_every_complete_chunk_readable(tmp_path):
    child, path = _start(tmp_path, "loop")
    time.sleep(0.3)  # the child keeps writing, chunk after chunk
    returncode, _ = _stop(child, signal.SIGKILL)
    assert returncode == -signal.SIGKILL
    recovered = recover_partial(partial_path(path))
    assert not recovered.finished and recovered.chunks > 50
    # every message of every complete chunk, in order; a chunk is 4 KiB (~10 messages)
    _assert_prefix_of_the_loop(recovered.topic(Topic.STATE), at_least=3000 - 20)
    salvaged = salvage(partial_path(path))
    assert salvaged == path
    with read_run(salvaged) as run:
        assert run.status == "recovered"
        assert run.seed == 5 and run.scenario == "loop"
        assert run.topic(Topic.STATE) == recovered.topic(Topic.STATE)
        assert [m.sequence for m in run.messages()] == [m.sequence for m in recovered.messages]


def test_a_truncated_file_is_read_up_to_its_last_complete_chunk(tmp_path):
    path = tmp_path / "run.mcap"
    with RunLogWriter(path, scenario="cut", seed=1, chunk_size_bytes=4096) as log:
        for i in range(1000):
            log.write(Topic.STATE, i / 10, state_message(i / 10, i))
    whole = recover_partial(path)
    assert whole.finished and whole.bytes_lost == 0 and len(whole.messages) == 1000
    data = path.read_bytes()
    last_count = None
    for cut in range(len(data) // 2, len(data) // 2 + 3000, 97):  # cuts at many offsets
        partial = tmp_path / "cut.mcap.partial"
        partial.write_bytes(data[:cut])
        recovered = recover_partial(partial)
        assert not recovered.finished and recovered.bytes_read + recovered.bytes_lost == cut
        messages = recovered.topic(Topic.STATE)
        _assert_prefix_of_the_loop(messages, at_least=1)
        assert last_count is None or len(messages) >= last_count  # more bytes, never less data
        last_count = len(messages)


def test_a_corrupted_chunk_stops_the_recovery_there(tmp_path):
    path = tmp_path / "run.mcap"
    with RunLogWriter(path, scenario="crc", seed=1, chunk_size_bytes=4096,
                      compression="none") as log:
        for i in range(200):
            log.write(Topic.STATE, i / 10, state_message(i / 10, i))
    data = bytearray(path.read_bytes())
    # /state's time_s field (tag 0x09, a double) at 15.0 s: inside a chunk mid-file
    offset = data.rindex(b"\x09" + struct.pack("<d", 15.0))
    data[offset + 8] ^= 0x01  # 15.0 -> a neighbour: the chunk's CRC no longer matches
    (tmp_path / "bad.mcap.partial").write_bytes(bytes(data))
    recovered = recover_partial(tmp_path / "bad.mcap.partial")
    assert "unreadable record" in recovered.stopped_because
    assert "crc" in recovered.stopped_because.lower()
    messages = recovered.topic(Topic.STATE)
    _assert_prefix_of_the_loop(messages, at_least=100)
    assert all(m["time_s"] < 15.0 for m in messages)


def test_sigterm_gives_a_finished_renamed_readable_file(tmp_path):
    child, path = _start(tmp_path, "loop")
    returncode, stderr = _stop(child, signal.SIGTERM)
    assert returncode == -signal.SIGTERM, stderr  # passed on to SIG_DFL: the caller sees it
    assert path.exists() and not partial_path(path).exists()
    with read_run(path) as run:
        assert (run.status, run.metadata["run_end"]["reason"]) == ("interrupted", "SIGTERM")
        _assert_prefix_of_the_loop(run.topic(Topic.STATE), at_least=3000)
        assert run.metadata["run_end"]["messages"] == str(run.message_counts[Topic.STATE])


def test_sigint_gives_a_finished_file_and_a_keyboard_interrupt(tmp_path):
    child, path = _start(tmp_path, "loop")
    returncode, stderr = _stop(child, signal.SIGINT)
    assert returncode != 0 and "KeyboardInterrupt" in stderr
    with read_run(path) as run:
        assert (run.status, run.metadata["run_end"]["reason"]) == ("interrupted", "SIGINT")
        _assert_prefix_of_the_loop(run.topic(Topic.STATE), at_least=3000)
