"""Run logs never escape `--out` and never collide: a safe name from the scenario's, an
exclusive `.partial`, and a finished name that did not exist before (`NAME-2.mcap`, ...)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bench.mcaplog import (
    RunLogWriter,
    Topic,
    log_path,
    read_run,
    recover_partial,
    safe_log_stem,
    salvage,
)
from bench.mcaplog.errors import LogWriteError
from bench.mcaplog.examples import state_message

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "scenarios" / "smoke.toml"


@pytest.mark.parametrize("name", ["../../etc/passwd", "a/b\\c", "/abs", "..", ".hidden",
                                  "tab\there", "nul\x00byte", "bell\x07", "rtl\u202eoverride",
                                  "line\u2028sep", "x" * 500, "", "   ", "é ünïcode ok"])
def test_a_safe_stem_has_no_separator_control_character_or_leading_dot(name):
    stem = safe_log_stem(name)
    assert stem and len(stem) <= 100
    assert "/" not in stem and "\\" not in stem and not stem.startswith(".")
    assert all(c.isprintable() for c in stem)


def test_a_plain_name_is_kept():
    assert safe_log_stem("replan_threat-close 2") == "replan_threat-close 2"
    assert safe_log_stem("é ünïcode ok") == "é ünïcode ok"


@pytest.mark.parametrize("name", ["../../escape", "/etc/cron.d/x", "..", "a/../../b"])
def test_the_log_path_is_inside_out(tmp_path, name):
    path = log_path(tmp_path / "out", name, 3)
    assert path.parent == tmp_path / "out" and path.name.endswith("-seed3.mcap")
    assert Path(os.path.realpath(path)).parent == Path(os.path.realpath(tmp_path / "out"))


def _write(path: Path, n: int = 3) -> Path:
    with RunLogWriter(path, scenario="t", seed=0) as log:
        for i in range(n):
            log.write(Topic.STATE, float(i), state_message(float(i)))
    return log.path


def test_an_existing_log_is_never_overwritten(tmp_path):
    wanted = tmp_path / "t-seed0.mcap"
    wanted.write_bytes(b"another run's log")
    got = _write(wanted)
    assert got == tmp_path / "t-seed0-2.mcap"
    assert wanted.read_bytes() == b"another run's log"
    assert _write(wanted) == tmp_path / "t-seed0-3.mcap"
    with read_run(got) as log:
        assert log.status == "completed" and len(log.topic(Topic.STATE)) == 3


def test_a_stale_partial_is_kept_and_the_new_run_writes_beside_it(tmp_path):
    wanted = tmp_path / "t-seed0.mcap"
    stale = tmp_path / "t-seed0.mcap.partial"
    stale.write_bytes(b"a killed run")
    log = RunLogWriter(wanted, scenario="t", seed=0).open()
    assert log.partial_path == tmp_path / "t-seed0-2.mcap.partial"
    assert log.close() == wanted  # the finished name was free
    assert stale.read_bytes() == b"a killed run" and not log.partial_path.exists()


def test_two_writers_of_one_name_at_once_give_two_logs(tmp_path):
    wanted = tmp_path / "t-seed0.mcap"
    a = RunLogWriter(wanted, scenario="t", seed=0).open()
    b = RunLogWriter(wanted, scenario="t", seed=0).open()
    assert a.partial_path != b.partial_path
    a.write(Topic.STATE, 0.0, state_message(0.0))
    for i in range(2):
        b.write(Topic.STATE, float(i), state_message(float(i)))
    paths = {b.close(), a.close()}
    assert paths == {wanted, tmp_path / "t-seed0-2.mcap"}
    counts = set()
    for p in paths:
        with read_run(p) as log:
            counts.add(len(log.topic(Topic.STATE)))
    assert counts == {1, 2}


def test_without_hard_links_the_name_is_reserved_then_replaced(tmp_path, monkeypatch):
    import errno

    import bench.mcaplog.writer as writer

    def no_link(src, dst):
        raise OSError(errno.EPERM, "Operation not permitted")

    monkeypatch.setattr(writer.os, "link", no_link)
    wanted = tmp_path / "t-seed0.mcap"
    wanted.write_bytes(b"keep")
    assert _write(wanted) == tmp_path / "t-seed0-2.mcap"
    assert wanted.read_bytes() == b"keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t-seed0-2.mcap", "t-seed0.mcap"]


def test_salvage_never_overwrites(tmp_path):
    wanted = tmp_path / "t-seed0.mcap"
    log = RunLogWriter(wanted, scenario="t", seed=0).open()
    log.write(Topic.STATE, 0.0, state_message(0.0))
    log.flush()
    wanted.write_bytes(b"keep")
    with pytest.raises(LogWriteError, match="cannot write the salvaged log: File exists"):
        salvage(log.partial_path)
    assert wanted.read_bytes() == b"keep"
    assert recover_partial(log.partial_path).topic(Topic.STATE)
    log.close()


@pytest.mark.slow  # flies the smoke mission twice, at once
def test_two_concurrent_runs_into_one_folder_give_two_intact_logs(tmp_path):
    out = tmp_path / "logs"
    out.mkdir()
    existing = out / "smoke-seed0.mcap"
    existing.write_bytes(b"a log from before")
    cmd = [sys.executable, "-m", "bench", "run", str(SMOKE), "--out", str(out), "--json"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              cwd=ROOT) for _ in range(2)]
    results = [p.communicate(timeout=600) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [e for _, e in results]
    named = [Path(json.loads(o)["mcap"]) for o, _ in results]
    assert sorted(p.name for p in named) == ["smoke-seed0-2.mcap", "smoke-seed0-3.mcap"]
    assert existing.read_bytes() == b"a log from before"
    for path in named:
        with read_run(path) as log:
            assert log.status == "completed" and log.scenario == "smoke"
            assert log.message_counts["/state"] > 100
    assert not list(out.glob("*.partial"))
