"""Figure plumbing shared by the report's figures: Agg canvases, no pyplot state.

Every figure is a `matplotlib.figure.Figure` with its own `FigureCanvasAgg`, so drawing never
touches matplotlib's global backend or pyplot's figure registry and is safe in any process.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from bench.report.load import PlanRecord, RunData

FLOWN = "tab:red"
LATEST_PLAN = "tab:blue"
OLD_PLAN = "0.6"  # grey: plans superseded by a replan
COMMAND = "tab:green"
DPI = 110


def new_figure(width_in: float = 9.0, height_in: float = 5.0) -> Figure:
    """A blank figure on an Agg canvas (no pyplot)."""
    fig = Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig: Figure, path: Path) -> Path:
    """Write `fig` as PNG to `path` and return the path."""
    fig.savefig(path, format="png")
    return path


def plan_style(plan: PlanRecord, latest: PlanRecord) -> dict:
    """Line style of a plan: the latest emphasised, earlier ones thin grey dashes."""
    if plan is latest:
        return {"color": LATEST_PLAN, "lw": 2.0, "ls": "-", "zorder": 3,
                "label": f"plan {plan.index} ({plan.reason or 'latest'})"}
    return {"color": OLD_PLAN, "lw": 1.0, "ls": "--", "zorder": 2,
            "label": f"plan {plan.index} ({plan.reason})"}


def no_data(ax, what: str) -> None:
    """Mark an empty axes so that a figure with nothing to draw still says why."""
    ax.text(0.5, 0.5, f"no {what} in the log", transform=ax.transAxes, ha="center",
            va="center", color="0.4")


def at(t_s: float, time_s: np.ndarray, values: np.ndarray) -> float:
    """Value of a logged series at time `t_s` (linear interpolation; NaN if empty)."""
    if time_s.size == 0:
        return float("nan")
    return float(np.interp(t_s, time_s, values))


def legend(ax) -> None:
    """A legend when something labelled was drawn (matplotlib warns on an empty one)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8)


def time_unit(run: RunData) -> tuple[float, str]:
    """Seconds per unit of the time axes and the unit's name: min up to 4 h of run, else h."""
    ends = [float(run.flown.time_s[-1])] if run.flown.time_s.size else []
    ends += [float(p.node_times_s[-1]) for p in run.plans]
    ends += [e.time_s for e in run.events]
    return (3600.0, "h") if max(ends, default=0.0) > 4 * 3600.0 else (60.0, "min")
