"""The Markdown summary written beside the figures: verdict, checks (value, limit, unit),
mission and per-leg planned-vs-flown tables, plans and events."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from bench.report.load import RunData

MAX_EVENTS = 60  # events listed in the summary; the timeline figure shows them all


def fmt(x: Any, digits: int = 4) -> str:
    """A number for a table cell: 4 significant digits, '–' for missing or non-finite."""
    if x is None or isinstance(x, bool):
        return "–" if x is None else str(x)
    if isinstance(x, int | float):
        return f"{x:.{digits}g}" if math.isfinite(x) else "–"
    return str(x)


def _table(header: Sequence[str], rows: list[Sequence[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    return out + ["| " + " | ".join(r) + " |" for r in rows]


def _pct(flown: float, planned: float) -> str:
    if not (math.isfinite(flown) and math.isfinite(planned)) or planned == 0:
        return "–"
    return f"{100.0 * (flown - planned) / planned:+.2f}"


def summary_markdown(run: RunData, figures: Sequence[str] = ()) -> str:
    """The whole summary as Markdown text; `figures` are PNG file names beside it."""
    lines = [f"# Run report: {run.scenario} (seed {fmt(run.seed)})", "",
             f"- log: `{run.path}` (status: {run.status or 'unknown'})",
             f"- verdict: **{run.verdict.upper()}**"
             + (f" — failed: {', '.join(c.name for c in run.checks if not c.passed)}"
                if run.verdict == "fail" else ""),
             f"- plans: {len(run.plans)} (replans: {max(len(run.plans) - 1, 0)})"]
    if run.reserve_kg is not None:
        lines.append(f"- fuel reserve: {run.reserve_kg:g} kg")
    lines += [f"- note: {n}" for n in run.notes]
    lines += ["", "## Checks", ""]
    if run.checks:
        lines += _table(["check", "result", "value", "limit", "unit"], [
            [c.name, "pass" if c.passed else "**FAIL**", fmt(c.value), fmt(c.limit), c.unit]
            for c in run.checks])
    else:
        lines.append("No check was logged (the run did not finish).")
    lines += ["", "## Mission, planned vs flown (sum over the compared legs)", ""]
    if run.legs:
        fp = sum(leg["fuel_planned_kg"] for leg in run.legs)
        ff = sum(leg["fuel_flown_kg"] for leg in run.legs)
        tp = sum(leg["time_planned_s"] for leg in run.legs)
        tf = sum(leg["time_flown_s"] for leg in run.legs)
        lines += _table(["quantity", "planned", "flown", "error %"], [
            ["fuel, kg", fmt(fp), fmt(ff), _pct(ff, fp)],
            ["time, s", fmt(tp, 6), fmt(tf, 6), _pct(tf, tp)]])
        lines += ["", "## Legs", ""]
        lines += _table(
            ["#", "leg", "fuel plan kg", "fuel flown kg", "fuel err %", "time plan s",
             "time flown s", "arrival err s", "xtrack rms m", "xtrack max m", "alt err rms m",
             "TAS err rms kt"],
            [[str(leg["leg_index"]), f"{leg['from']}→{leg['to']}", fmt(leg["fuel_planned_kg"]),
              fmt(leg["fuel_flown_kg"]), _pct(leg["fuel_flown_kg"], leg["fuel_planned_kg"]),
              fmt(leg["time_planned_s"], 5), fmt(leg["time_flown_s"], 5),
              fmt(leg["arrival_error_s"], 3), fmt(leg["xtrack_rms_m"], 3),
              fmt(leg["xtrack_max_m"], 3), fmt(leg["alt_err_rms_m"], 3),
              fmt(leg["tas_err_rms_kt"], 3)] for leg in run.legs])
    else:
        lines.append("No leg comparison was logged.")
    if run.plans:
        lines += ["", "## Plans", ""]
        lines += _table(["#", "time s", "reason", "algorithm", "path", "g"], [
            [str(p.index), fmt(p.time_s, 6), p.reason, p.algorithm, " ".join(p.path), fmt(p.g, 6)]
            for p in run.plans])
    if run.events or run.phases:
        lines += ["", "## Events", ""]
        items = [(e.time_s, e.source, e.message) for e in run.events]
        items += [(p.time_s, "supervisor", f"phase {p.phase}"
                   + (f" ({p.fired})" if p.fired else "")) for p in run.phases]
        items.sort(key=lambda i: i[0])
        lines += _table(["time s", "source", "event"],
                        [[fmt(t, 6), s, m.replace("|", "/")] for t, s, m in items[:MAX_EVENTS]])
        if len(items) > MAX_EVENTS:
            lines.append(f"\n… and {len(items) - MAX_EVENTS} more (see the timeline figure).")
    if figures:
        lines += ["", "## Figures", ""]
        lines += [f"![{name.removesuffix('.png')}]({name})" for name in figures]
    return "\n".join(lines) + "\n"
