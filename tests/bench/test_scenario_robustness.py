"""A hundred corrupted scenario files (mutations of the shipped ones: wrong types, missing
keys, garbage bytes, truncation) all give a ScenarioError naming the file, or load cleanly;
nothing else escapes. A sample through the CLI: exit 2, one line, no traceback."""

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.errors import ScenarioError
from bench.scenario import load_scenario

SCENARIOS = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.toml"))
TEXTS = [p.read_text() for p in SCENARIOS]


@st.composite
def corrupted(draw) -> bytes:
    text = draw(st.sampled_from(TEXTS))
    lines = text.splitlines()
    kind = draw(st.sampled_from(["drop", "retype", "garbage", "truncate", "duplicate"]))
    i = draw(st.integers(0, len(lines) - 1))
    if kind == "drop":
        del lines[i]
    elif kind == "retype" and "=" in lines[i]:
        key = lines[i].split("=")[0]
        value = draw(st.sampled_from(['"text"', "-1", "1e400", "[]", "{}", "true", "nan",
                                      '["x", 1]', "-999999.0"]))
        lines[i] = f"{key}= {value}"
    elif kind == "garbage":
        return "\n".join(lines).encode()[: draw(st.integers(0, len(text)))] + draw(
            st.binary(min_size=1, max_size=40))
    elif kind == "truncate":
        return text.encode()[: draw(st.integers(0, len(text)))]
    else:
        lines.insert(i, lines[i])
    return "\n".join(lines).encode()


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(data=corrupted())
def test_corrupted_files_fail_only_with_scenario_errors(tmp_path, data):
    path = tmp_path / "mutant.toml"
    path.write_bytes(data)
    try:
        load_scenario(path)
    except ScenarioError as exc:
        assert str(path) in str(exc) and "\n" not in str(exc)


@pytest.mark.parametrize("payload", [b"\x00\x01\x02", b"name = 'x'\n[origin]\nlat_deg = 'n'\n",
                                     b"[[waypoints]]\nid = 1\n", b"name = \"x\"\n" * 3])
def test_cli_on_corrupted_files_is_one_line_exit_2(tmp_path, payload):
    path = tmp_path / "bad.toml"
    path.write_bytes(payload)
    out = subprocess.run([sys.executable, "-m", "bench", "run", str(path)], capture_output=True,
                         text=True)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
