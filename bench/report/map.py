"""The map: planned path(s) against the flown track, with danger zones and waypoints, in local
ENU kilometres about the first waypoint of the first plan (pymap3d, WGS84, on the ellipsoid)."""

from __future__ import annotations

import numpy as np
import pymap3d
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from bench.report.figures import FLOWN, LATEST_PLAN, OLD_PLAN, at, legend, new_figure, no_data
from bench.report.figures import plan_style as _style
from bench.report.load import PlanRecord, RunData

KM = 1000.0


def map_origin(run: RunData) -> tuple[float, float]:
    """(lat_deg, lon_deg) of the map's origin: the first plan's first waypoint when known,
    else the first logged position, else any waypoint (0, 0 when the log has none)."""
    if run.plans and run.plans[0].path[0] in run.waypoints:
        w = run.waypoints[run.plans[0].path[0]]
        return w.lat_deg, w.lon_deg
    if run.flown.time_s.size:
        return float(run.flown.lat_deg[0]), float(run.flown.lon_deg[0])
    for w in run.waypoints.values():
        return w.lat_deg, w.lon_deg
    return 0.0, 0.0


def to_local_km(lat_deg, lon_deg, origin: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """East and north of `origin`, km, of points on the ellipsoid."""
    e, n, _ = pymap3d.geodetic2enu(np.asarray(lat_deg, float), np.asarray(lon_deg, float), 0.0,
                                   origin[0], origin[1], 0.0)
    return np.asarray(e) / KM, np.asarray(n) / KM


def plan_lonlat(plan: PlanRecord, run: RunData) -> np.ndarray:
    """(lon_deg, lat_deg) of the plan's nodes; a first node that is no waypoint (a replan made
    mid-leg) is where the aircraft was then; other unknown nodes are left out."""
    pts = []
    for k, node in enumerate(plan.path):
        if node in run.waypoints:
            w = run.waypoints[node]
            pts.append((w.lon_deg, w.lat_deg))
        elif k == 0 and run.flown.time_s.size:
            pts.append((at(plan.time_s, run.flown.time_s, run.flown.lon_deg),
                        at(plan.time_s, run.flown.time_s, run.flown.lat_deg)))
    return np.array(pts, dtype=float).reshape(-1, 2)


def map_figure(run: RunData) -> Figure:
    """Planned paths (every plan, the latest emphasised), flown track, zones and waypoints."""
    fig = new_figure(8.0, 7.0)
    ax = fig.add_subplot()
    origin = map_origin(run)
    for zone in run.zones:
        e, n = to_local_km(zone.ring_lonlat[:, 1], zone.ring_lonlat[:, 0], origin)
        ax.add_patch(Polygon(np.column_stack([e, n]), closed=True, fc="tab:red", alpha=0.15,
                             ec="tab:red", lw=1.0))
        ax.text(float(np.mean(e[:-1])), float(np.mean(n[:-1])), zone.name, color="tab:red",
                ha="center", va="center", fontsize=8)
    if run.plans:
        for plan in run.plans:
            pts = plan_lonlat(plan, run)
            if len(pts):
                e, n = to_local_km(pts[:, 1], pts[:, 0], origin)
                ax.plot(e, n, **_style(plan, run.plans[-1]))
    else:  # no /plan message: the map layer of the plan, if any
        for k, line in enumerate(run.plan_paths_lonlat):
            e, n = to_local_km(line[:, 1], line[:, 0], origin)
            last = k == len(run.plan_paths_lonlat) - 1
            ax.plot(e, n, color=LATEST_PLAN if last else OLD_PLAN, lw=2.0 if last else 1.0,
                    ls="-" if last else "--", label=f"planned path {k}")
    if run.flown.time_s.size:
        e, n = to_local_km(run.flown.lat_deg, run.flown.lon_deg, origin)
        ax.plot(e, n, color=FLOWN, lw=1.0, label="flown track", zorder=4)
    on_plan = set(run.plans[-1].path) if run.plans else set()
    for w in run.waypoints.values():
        e, n = to_local_km(w.lat_deg, w.lon_deg, origin)
        filled = w.id in on_plan
        ax.plot(float(e), float(n), marker="^", ms=6, ls="none", mec="k",
                mfc="k" if filled else "none", zorder=5)
        ax.annotate(w.id, (float(e), float(n)), textcoords="offset points", xytext=(4, 4),
                    fontsize=7, color="k" if filled else "0.5")
    if not (run.flown.time_s.size or run.plans or run.waypoints):
        no_data(ax, "position")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"east of {origin[0]:.4f}°, {origin[1]:.4f}°, km")
    ax.set_ylabel("north, km")
    ax.set_title(f"{run.scenario}: planned path vs flown track (▲ waypoints, filled: on the "
                 "latest plan)", fontsize=10)
    ax.grid(alpha=0.3)
    legend(ax)
    return fig
