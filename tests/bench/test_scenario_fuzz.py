"""Fuzzing the scenario loader with hypothesis: random mutations of scenarios/smoke.toml and
nominal.toml (deleted keys, wrong types, NaN/inf/huge/negative numbers, duplicate ids, random
strings with control characters, random events, `extends` chains in temporary folders) either
load into a Scenario or raise ScenarioError, never anything else; through `bench plan` the exit
code is 0, 1 or 2 and stderr is at most one line, without a traceback.

The committed runs are small (a few seconds). The large run is a hypothesis settings profile:

    HYPOTHESIS_PROFILE=fuzz pytest -q tests/bench/test_scenario_fuzz.py   # 3,000 + 600 cases

(`HYPOTHESIS_PROFILE=fuzz-quick` for 500 + 100). The profiles are applied to these tests only
(as their settings' parent), not loaded globally.
"""

from __future__ import annotations

import copy
import io
import math
import os
import tempfile
import tomllib
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from bench.cli import main
from bench.errors import ScenarioError
from bench.scenario import EventKind, Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[2] / "scenarios"
BASES = {name: tomllib.loads((ROOT / name).read_text()) for name in ("smoke.toml", "nominal.toml")}

_COMMON = {"deadline": None,
           "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much,
                                     HealthCheck.data_too_large]}
settings.register_profile("scenario-fuzz-default", max_examples=120, **_COMMON)
settings.register_profile("scenario-fuzz-cli-default", max_examples=15, **_COMMON)
settings.register_profile("scenario-fuzz-fuzz", max_examples=3000, **_COMMON)
settings.register_profile("scenario-fuzz-cli-fuzz", max_examples=600, **_COMMON)
settings.register_profile("scenario-fuzz-fuzz-quick", max_examples=500, **_COMMON)
settings.register_profile("scenario-fuzz-cli-fuzz-quick", max_examples=100, **_COMMON)
_PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "default")
if _PROFILE not in ("fuzz", "fuzz-quick"):
    _PROFILE = "default"
LOAD_SETTINGS = settings.get_profile(f"scenario-fuzz-{_PROFILE}")
CLI_SETTINGS = settings.get_profile(f"scenario-fuzz-cli-{_PROFILE}")


# --- a small TOML writer (the documents are tables of scalars, lists and inline tables) --------

def _string(s: str) -> str:
    out = []
    for ch in s:
        code = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif code < 0x20 or code == 0x7F:
            out.append(f"\\u{code:04x}")
        elif 0xD800 <= code <= 0xDFFF:  # a lone surrogate cannot be written to a UTF-8 file
            out.append("?")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_string(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(doc: dict[str, Any]) -> str:
    """TOML text of `doc`: scalars first, then [tables], then [[arrays of tables]]."""
    lines = [f"{_string(k)} = {_value(v)}" for k, v in doc.items()
             if not isinstance(v, dict) and not _is_table_array(v)]
    for k, v in doc.items():
        if isinstance(v, dict):
            lines += ["", f"[{_string(k)}]"] + [f"{_string(a)} = {_value(b)}" for a, b in v.items()]
    for k, v in doc.items():
        if _is_table_array(v):
            for item in v:
                lines += ["", f"[[{_string(k)}]]"] + [f"{_string(a)} = {_value(b)}"
                                                      for a, b in item.items()]
    return "\n".join(lines) + "\n"


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


# --- mutations ------------------------------------------------------------------------------

NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e300, -1.0, 0.0,
                           -0.0, 1e-320, 5e-324, 2.0**63, 1e6, 1e9, 0.5, 1016.0, 512.0,
                           3600.0, 172800.0, 172800.5, 500.0, 500.1, 1000.0]) | st.floats()
INTEGERS = st.sampled_from([0, -1, 1, 2**63 - 1, -(2**63), 10**6, 1000, 1001]) | st.integers(
    -(2**63), 2**63 - 1)
TEXT = (st.text(max_size=12) | st.sampled_from(
    ["", "/", "../x", "a/b", "\x00", "\x1b[31m", "x" * 300, ".", "..", "FH9E1R4", "FH2E1R4",
     "TOW", "W_LW", "W_ENO1", "W_EXO1", "O1", "DG1", "LW1", "EXO11", "nominal.toml",
     "smoke.toml", "é", "\u202e", "\t", " "]))
SCALARS = NUMBERS | INTEGERS | TEXT | st.booleans()
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=3)
                      | st.dictionaries(st.sampled_from(["id", "lat_deg", "lon_deg", "alt_m",
                                                         "x"]), inner, max_size=3), max_leaves=6)

EVENT_KEYS = ["id", "type", "at_s", "after", "detect_km", "delay_s", "lat_deg", "lon_deg",
              "radius_km", "kill_rate_per_h", "profit", "entry", "exit", "reachable_from",
              "leads_to", "window_s", "waypoint", "wind_from_deg", "wind_kt", "forecast",
              "rate_kg_h", "tank", "power_fraction"]


@st.composite
def events(draw) -> dict[str, Any]:
    """A random event: a plausible one with some keys changed, dropped or added."""
    kind = draw(st.sampled_from([k.value for k in EventKind]))
    ev: dict[str, Any] = {"id": draw(st.sampled_from(["E1", "E2", "O1", "T"])), "type": kind,
                          "at_s": 60.0}
    ev.update({
        "threat": {"lat_deg": 43.7, "lon_deg": 2.0, "radius_km": 5.0, "kill_rate_per_h": 1.0},
        "objective": {"profit": 1e4, "entry": [{"id": "N1", "lat_deg": 43.8, "lon_deg": 2.1,
                                                "alt_m": 3000.0}],
                      "exit": [{"id": "N2", "lat_deg": 43.9, "lon_deg": 2.1, "alt_m": 3000.0}],
                      "reachable_from": ["W_ENU"], "leads_to": ["W_EXU"]},
        "time_window": {"waypoint": "EXU1", "window_s": [0.0, 9000.0]},
        "wind": {"wind_from_deg": 270.0, "wind_kt": 20.0},
        "fuel_leak": {"rate_kg_h": 30.0}, "power_loss": {"power_fraction": 0.6},
    }.get(kind, {}))
    for _ in range(draw(st.integers(0, 3))):
        key = draw(st.sampled_from(EVENT_KEYS))
        if draw(st.booleans()) and key in ev:
            del ev[key]
        else:
            ev[key] = draw(VALUES)
    return ev


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _parent(doc: Any, path: tuple) -> Any:
    for step in path[:-1]:
        doc = doc[step]
    return doc


@st.composite
def documents(draw) -> dict[str, Any]:
    """One shipped scenario with 0-4 random mutations (a number scaled by 0.5-1.5 is often still
    valid, so that some mutants load and reach the planner)."""
    doc = copy.deepcopy(BASES[draw(st.sampled_from(sorted(BASES)))])
    for _ in range(draw(st.integers(0, 4))):
        paths = _paths(doc)
        op = draw(st.sampled_from(["delete", "set", "set", "duplicate", "event", "id", "scale",
                                   "scale", "scale"]))
        if op == "event":
            doc.setdefault("events", []).append(draw(events()))
            continue
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _parent(doc, path)
        if op == "scale":
            numbers = [q for q in paths if isinstance(_parent(doc, q)[q[-1]], float)]
            if numbers:
                q = draw(st.sampled_from(numbers))
                _parent(doc, q)[q[-1]] *= draw(st.floats(0.5, 1.5))
        elif op == "delete":
            del parent[path[-1]]
        elif op == "set":
            parent[path[-1]] = draw(VALUES)
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(path[-1], copy.deepcopy(parent[path[-1]]))
        elif op == "id":  # an existing id given to another entry of any array of tables
            arrays = [k for k, v in doc.items() if _is_table_array(v) and len(v) > 1]
            if arrays:
                items = doc[draw(st.sampled_from(sorted(arrays)))]
                a, b = draw(st.permutations(range(len(items))))[:2]
                if "id" in items[b]:  # (an id deleted by an earlier mutation has none to give)
                    items[a]["id"] = items[b]["id"]
    return doc


@st.composite
def scenario_files(draw) -> list[tuple[str, str]]:
    """(file name, text) to write in one folder; the last is loaded. Sometimes an `extends`
    chain: a mutated base and a child that changes a few keys (or a cycle)."""
    doc = draw(documents())
    if draw(st.sampled_from([True, True, False])):  # hypothesis favours small integers
        return [("mutant.toml", to_toml(doc))]
    child: dict[str, Any] = {"extends": draw(st.sampled_from(
        ["base.toml"] * 6 + ["child.toml", "missing.toml", "", "../base.toml"])),
        "name": draw(st.sampled_from(["child"] * 6 + ["child/x", "", ".c"]))}
    for key in draw(st.lists(st.sampled_from(sorted(doc)), max_size=3, unique=True)):
        other = draw(documents())
        child[key] = other[key] if key in other and draw(st.booleans()) else doc[key]
    base_doc = copy.deepcopy(BASES["smoke.toml"]) if draw(st.booleans()) else doc
    if draw(st.sampled_from([False] * 5 + [True])):
        base_doc = {"extends": "child.toml", **base_doc}  # a cycle
    return [("base.toml", to_toml(base_doc)), ("child.toml", to_toml(child))]


def _section(key: str) -> str:
    """The top-level part of a key path ('waypoints' of 'waypoints[3].alt_m')."""
    return key.split(".", 1)[0].split("[", 1)[0]


def _write(folder: str, files: list[tuple[str, str]]) -> Path:
    for name, text in files:
        (Path(folder) / name).write_text(text, encoding="utf-8")
    return Path(folder) / files[-1][0]


# --- the properties ---------------------------------------------------------------------------

@settings(LOAD_SETTINGS)
@given(files=scenario_files())
def test_loader_returns_a_scenario_or_raises_scenario_error(files):
    with tempfile.TemporaryDirectory() as folder:
        path = _write(folder, files)
        try:
            sc = load_scenario(path)
        except ScenarioError as exc:
            assert "\n" not in str(exc) and str(exc).startswith(exc.path)
            event(f"refused at {_section(exc.key)}")
        else:
            assert isinstance(sc, Scenario)
            event("loaded")


@settings(CLI_SETTINGS)
@given(files=scenario_files())
def test_plan_command_exits_0_1_or_2_with_one_line(files):
    with tempfile.TemporaryDirectory() as folder:
        path = _write(folder, files)
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            code = main(["plan", "--budget-nodes", "30", str(path)])
        assert code in (0, 1, 2), err.getvalue()
        event(f"exit {code}")
        assert "Traceback" not in err.getvalue()
        assert len(err.getvalue().strip().splitlines()) <= 1, err.getvalue()
        if code == 2:
            assert str(Path(folder)) in err.getvalue()


def test_the_writer_round_trips_the_shipped_scenarios():
    """The fuzzer's TOML writer is faithful: an unmutated document loads as the shipped file."""
    with tempfile.TemporaryDirectory() as folder:
        for name, doc in BASES.items():
            path = _write(folder, [(name, to_toml(doc))])
            assert tomllib.loads(path.read_text()) == doc
            a, b = load_scenario(path), load_scenario(ROOT / name)
            assert (a.waypoints, a.subsets, a.objectives, a.zones) == (
                b.waypoints, b.subsets, b.objectives, b.zones)
