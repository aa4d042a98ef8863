"""The batch summary figure: per scenario, fuel and time planned against flown, and their
errors in % against each scenario's tolerance band (the limits of its mission_fuel_error and
mission_time_error checks). Drawn from the `bench batch --json` objects alone."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from bench.report.figures import FLOWN, LATEST_PLAN, new_figure, save

MIN = 60.0  # s per minute


def _num(x: Any) -> float:
    return float(x) if isinstance(x, int | float) and not isinstance(x, bool) else math.nan


def _limit(result: Mapping[str, Any], check: str) -> float:
    for c in result.get("checks", []):
        if c.get("name") == check:
            return _num(c.get("limit"))
    return math.nan


def scenario_label(result: Mapping[str, Any]) -> str:
    """The scenario's name, else its file's stem (`scenario_path`; `path` is the planned
    waypoint list of a `bench run --json` object, never a file)."""
    if result.get("scenario"):
        return str(result["scenario"])
    return Path(str(result.get("scenario_path") or "?")).stem


def signed_error_pct(flown: float, planned: float) -> float:
    """(flown − planned) / planned in %, NaN when either is missing or planned is 0."""
    if not (math.isfinite(flown) and math.isfinite(planned)) or planned == 0:
        return math.nan
    return 100.0 * (flown - planned) / planned


def batch_figure(results: Sequence[Mapping[str, Any]]) -> Figure:
    """2×2 panels: fuel and time planned vs flown (bars), their errors with tolerance bands.

    `results` are the objects of `bench batch --json` (a `bench run --json` object with
    `scenario_path`, `exit_code`, `error`); a run without results is marked by its exit code.
    """
    names = [scenario_label(r) for r in results]
    x = np.arange(len(results))
    fig = new_figure(max(8.0, 1.0 + 0.9 * len(results)), 7.5)
    (af, at), (ef, et) = fig.subplots(2, 2, sharex=True)
    panels = ((af, ef, "fuel_planned_kg", "fuel_flown_kg", 1.0, "mission fuel, kg",
               "mission_fuel_error"),
              (at, et, "duration_planned_s", "duration_flown_s", MIN, "mission time, min",
               "mission_time_error"))
    for top, bottom, planned_key, flown_key, scale, label, check in panels:
        planned = np.array([_num(r.get(planned_key)) for r in results]) / scale
        flown = np.array([_num(r.get(flown_key)) for r in results]) / scale
        top.bar(x - 0.2, planned, 0.4, color=LATEST_PLAN, label="planned")
        top.bar(x + 0.2, flown, 0.4, color=FLOWN, label="flown")
        top.set_ylabel(label)
        top.legend(fontsize=8)
        err = np.array([signed_error_pct(f, p) for f, p in zip(flown, planned, strict=True)])
        tol = np.array([_limit(r, check) for r in results])
        for k in range(len(results)):
            if math.isfinite(tol[k]):
                bottom.add_patch(Rectangle((k - 0.45, -tol[k]), 0.9, 2 * tol[k], fc="tab:green",
                                           alpha=0.15, lw=0))
        outside = ~(np.abs(err) <= tol)  # NaN tolerance: no band, drawn as outside
        bottom.bar(x, np.nan_to_num(err), 0.5,
                   color=["tab:red" if o else "tab:gray" for o in outside])
        bottom.axhline(0.0, color="k", lw=0.6)
        bottom.set_ylabel(f"{label.split(',')[0]} error, % (band: tolerance)")
        span = np.nanmax(np.abs(np.concatenate([err, tol, [1.0]])))
        bottom.set_ylim(-1.15 * span, 1.15 * span)
        for k, r in enumerate(results):
            if not math.isfinite(err[k]):
                bottom.text(k, 0.0, f"no result\n(exit {r.get('exit_code', '?')})",
                            ha="center", va="center", fontsize=7, color="tab:red")
        for ax in (top, bottom):
            ax.grid(axis="y", alpha=0.3)
    for ax in (ef, et):
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
    if not results:
        af.text(0.5, 0.5, "no scenario", transform=af.transAxes, ha="center")
    fig.suptitle("batch: planned vs flown per scenario")
    return fig


def write_batch_figure(results: Sequence[Mapping[str, Any]], path: str | Path) -> Path:
    """Draw `batch_figure(results)` into the PNG file `path`."""
    return save(batch_figure(results), Path(path))
