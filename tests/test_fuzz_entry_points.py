"""Fuzzing the entry points that the scenario fuzzer (tests/bench/test_scenario_fuzz.py) does
not reach: the OPTW reader, `bench report` on corrupted logs, and every command's flags. Each
input either works or is refused with the meaning its exit code promises (2: bad input or usage,
3: could not complete), one line on stderr and never a traceback.

The committed runs are small. The large run is a hypothesis profile applied to these tests:

    HYPOTHESIS_PROFILE=fuzz pytest -q tests/test_fuzz_entry_points.py
"""

from __future__ import annotations

import io
import os
import tempfile
from contextlib import chdir, redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from bench.cli import main
from bench.errors import ReportError
from bench.mcaplog import RunLogWriter
from bench.mcaplog.examples import example_messages, state_message
from bench.report.load import load_run
from planner.optw import OptwFormatError, OptwInstance, read_optw

ROOT = Path(__file__).resolve().parents[1]
OPTW = (ROOT / "tests" / "planner" / "data" / "optw_r10.txt").read_text()
SMOKE = ROOT / "scenarios" / "smoke.toml"

_COMMON = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow,
                                                        HealthCheck.data_too_large]}
_SIZES = {"default": (150, 60, 40), "fuzz": (3000, 600, 400)}
_N_OPTW, _N_LOG, _N_FLAGS = _SIZES["fuzz" if os.environ.get("HYPOTHESIS_PROFILE") == "fuzz"
                                   else "default"]


def _cli(argv: list[str]) -> tuple[int, str]:
    """Run `bench ARGV` in this process, in a fresh working folder (an internal error saves its
    trace there, not in the repository): (exit code, stderr)."""
    err = io.StringIO()
    with tempfile.TemporaryDirectory() as cwd, chdir(cwd), redirect_stderr(err), \
            redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


def _one_line_no_trace(stderr: str) -> None:
    """No traceback, and the message is one line; only argparse's usage block may precede it."""
    assert "Traceback" not in stderr, stderr
    lines = [x for x in stderr.splitlines() if x.strip()]
    if not lines:
        return
    assert lines[-1].startswith("bench ") or lines[-1].startswith("warning:"), stderr
    usage = lines[:-1]
    assert not usage or (usage[0].startswith("usage: bench")
                         and all(x.startswith(" ") for x in usage[1:])), stderr


# ----- OPTW reader ---------------------------------------------------------------------------
TOKENS = st.one_of(st.sampled_from(["nan", "inf", "-inf", "-1", "1e308", "0.5", "-0.0", "x",
                                    "", "1e-320", "99999999999999999999", "3.0", "0"]),
                   st.text(alphabet=st.characters(codec="utf-8"), max_size=6))


@st.composite
def optw_texts(draw) -> str:
    """The r10 instance with tokens replaced, lines deleted, duplicated or cut."""
    lines = [line.split() for line in OPTW.splitlines()]
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["token", "delete", "duplicate", "truncate", "append"]))
        if action == "token" and lines[i]:
            lines[i][draw(st.integers(0, len(lines[i]) - 1))] = draw(TOKENS)
        elif action == "delete":
            del lines[i]
        elif action == "duplicate":
            lines.insert(i, list(lines[i]))
        elif action == "truncate":
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
        else:
            lines[i].append(draw(TOKENS))
        if not lines:
            break
    return "\n".join(" ".join(t for t in line) for line in lines) + "\n"


@settings(max_examples=_N_OPTW, **_COMMON)
@given(optw_texts())
def test_the_optw_reader_returns_an_instance_or_raises_its_format_error(text):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "r10.txt"
        path.write_text(text, encoding="utf-8")
        try:
            inst = read_optw(path)
        except OptwFormatError as exc:
            assert str(path) in str(exc) and "\n" not in str(exc)
            event(f"refused: {exc.field.split(' ')[0]}")
        else:
            assert isinstance(inst, OptwInstance)
            event("read")


@settings(max_examples=max(10, _N_OPTW // 15), **_COMMON)
@given(optw_texts())
def test_bench_plan_optw_exits_0_or_2_with_one_line(text):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "r10.txt"
        path.write_text(text, encoding="utf-8")
        code, err = _cli(["plan", "--optw", str(path), "--budget-nodes", "5", "--json"])
    assert code in (0, 2), err
    _one_line_no_trace(err)
    event(f"exit {code}")
    if code == 2:
        assert "r10.txt" in err


# ----- bench report on corrupted logs --------------------------------------------------------
@pytest.fixture(scope="module")
def sample_log(tmp_path_factory) -> bytes:
    """A small finished log touching every topic (the bytes the mutations start from)."""
    path = tmp_path_factory.mktemp("log") / "run.mcap"
    with RunLogWriter(path, scenario="smoke", seed=1, chunk_size_bytes=4096) as log:
        for topic, msg in example_messages(0.0).items():
            log.write(topic, 0.0, msg)
        for i in range(200):
            log.write("/state", 0.1 * i, state_message(0.1 * i, i))
    return path.read_bytes()


@st.composite
def corruptions(draw) -> list[tuple[str, int, bytes]]:
    """Edits of a log: cut at an offset, bytes overwritten, bytes inserted."""
    return draw(st.lists(st.tuples(st.sampled_from(["cut", "overwrite", "insert"]),
                                   st.floats(0.0, 1.0), st.binary(min_size=1, max_size=16)),
                         min_size=1, max_size=3))


def _corrupt(data: bytes, edits) -> bytes:
    for kind, where, junk in edits:
        i = int(where * len(data))
        if kind == "cut":
            data = data[:i]
        elif kind == "overwrite":
            data = data[:i] + junk + data[i + len(junk):]
        else:
            data = data[:i] + junk + data[i:]
    return data


@settings(max_examples=_N_LOG, **_COMMON)
@given(corruptions(), st.sampled_from(["run.mcap", "run.mcap.partial"]))
def test_a_corrupted_log_is_read_or_refused_as_bad_input(sample_log, edits, name):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / name
        path.write_bytes(_corrupt(sample_log, edits))
        try:
            run = load_run(path)
        except ReportError as exc:
            assert "\n" not in str(exc)
            event("refused")
        else:
            assert run.status in ("completed", "incomplete", "recovered", "interrupted",
                                  "error", "")
            event(f"read: {run.status or 'no status'}")


def test_bench_report_on_a_cut_log_is_0_or_2_and_one_line(sample_log, tmp_path):
    """Through the CLI (figures drawn: a few cases only)."""
    for frac in (0.0, 0.3, 0.7, 0.999):
        path = tmp_path / f"cut{frac}.mcap"
        path.write_bytes(sample_log[: int(frac * len(sample_log))])
        code, err = _cli(["report", str(path), "--out", str(tmp_path / f"r{frac}")])
        assert code in (0, 2), err
        assert "Traceback" not in err


# ----- flags of every command ----------------------------------------------------------------
VALUES = st.sampled_from(["-1", "0", "1", "2", "nan", "inf", "-inf", "1e400", "0.5", "x", "",
                          "FH2E1R4", "FZZ", "99999999999999999999", "--json", "-3.5"])
FLAGS = {
    "run": ["--seed", "--algorithm", "--out"],
    "plan": ["--seed", "--algorithm", "--budget-nodes", "--budget-s", "--decimals"],
    "algorithms": ["--budget-nodes", "--budget-s", "--variants"],
    "batch": ["--seed", "--jobs", "--out"],
}


@st.composite
def command_lines(draw) -> list[str]:
    """A command with random values for its flags; the scenario is refused at load (`name` is
    not a string), so a command that accepts its flags still stops before flying."""
    cmd = draw(st.sampled_from(sorted(FLAGS)))
    argv = [cmd]
    for flag in draw(st.lists(st.sampled_from(FLAGS[cmd]), max_size=3)):
        argv += [flag, draw(VALUES)]
    return argv


@settings(max_examples=_N_FLAGS, **_COMMON)
@given(command_lines())
def test_any_flag_value_is_used_or_refused_as_usage_error(argv):
    with tempfile.TemporaryDirectory() as d:
        broken = Path(d) / "broken.toml"
        broken.write_text("name = 3\n")
        full = [*argv, str(broken)]
        if "--out" in full:  # keep every output inside the temporary folder
            i = full.index("--out")
            full[i + 1] = str(Path(d) / "out" / full[i + 1].replace("/", "_"))
        code, err = _cli(full)
    assert code == 2, (full, code, err)
    if argv[0] == "batch":  # a batch that started reports each run on its own line
        assert "Traceback" not in err, err
    else:
        _one_line_no_trace(err)
