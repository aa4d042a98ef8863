"""Option types and output helpers shared by the sub-commands.

The `type=` functions raise `argparse.ArgumentTypeError`, so a bad value ends in argparse's
one-line usage error and exit 2 before anything runs. `dumps_json` is the one way a command
prints JSON: RFC 8259 (no NaN or Infinity: non-finite numbers are null, `bench.run.json_safe`).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from bench.errors import InputError

__all__ = ["algorithm_name", "budget_nodes", "budget_seconds", "dumps_json", "job_count",
           "load_scenario_input", "seed", "variant_list"]


def _integer(text: str) -> int:
    try:
        return int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def seed(text: str) -> int:
    """A random seed: an integer >= 0 (numpy refuses negative seeds mid-run)."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value}: must be >= 0")
    return value


def budget_nodes(text: str) -> int:
    """A developed-node budget: an integer >= 1 (0 would mean no search at all)."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: must be >= 1")
    return value


def job_count(text: str) -> int:
    """A number of worker processes: an integer >= 1."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: must be >= 1")
    return value


def budget_seconds(text: str) -> float:
    """A wall-time budget in seconds: a finite number > 0 (nan or inf would mean no limit)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text}: must be a finite number > 0 (s)")
    return value


def algorithm_name(text: str) -> str:
    """A planner variant, checked by the planner's own parser (`planner.strategy`)."""
    from planner.strategy import parse_strategy

    try:
        parse_strategy(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def variant_list(text: str) -> tuple[str, ...]:
    """Comma-separated planner variants, each checked as `algorithm_name`."""
    names = tuple(v.strip() for v in text.split(",") if v.strip())
    if not names:
        raise argparse.ArgumentTypeError(f"{text!r}: no variant named")
    return tuple(algorithm_name(n) for n in names)


def dumps_json(obj: Any) -> str:
    """`obj` as RFC 8259 JSON (keys sorted; NaN and infinities as null)."""
    from bench.run import json_safe

    return json.dumps(json_safe(obj), sort_keys=True, allow_nan=False)


def load_scenario_input(path: Path):
    """`bench.scenario.load_scenario(path)`; input nested too deeply to parse is bad input."""
    from bench.scenario import load_scenario

    try:
        return load_scenario(path)
    except RecursionError:
        raise InputError(f"{path}: nested too deeply to read") from None
