"""Events on a timeline: waypoints reached, alarms, other events, replans, and the supervisor's
phases (spans between marking changes, when /supervisor was logged)."""

from __future__ import annotations

from matplotlib.figure import Figure

from bench.report.figures import new_figure, time_unit
from bench.report.load import RunData

WARNING = 3  # foxglove.LogLevel.WARNING: this level and above are alarms


def event_rows(run: RunData) -> dict[str, list[tuple[float, str]]]:
    """Point events by row: (time_s, label) for waypoints, alarms, other events and replans."""
    rows: dict[str, list[tuple[float, str]]] = {"waypoints": [], "alarms": [], "events": [],
                                                "replans": []}
    for ev in run.events:
        if ev.level >= WARNING:
            rows["alarms"].append((ev.time_s, ev.message))
        elif ev.message.startswith("reached "):
            rows["waypoints"].append((ev.time_s, ev.message.removeprefix("reached ")))
        else:
            rows["events"].append((ev.time_s, ev.message))
    rows["replans"] = [(p.time_s, f"plan {p.index}: {p.reason}") for p in run.plans
                       if p.index > 0]
    return rows


def phase_spans(run: RunData, end_s: float) -> list[tuple[float, float, str]]:
    """(start_s, end_s, phase) of each supervisor phase, the last one running to `end_s`."""
    spans = []
    for k, ph in enumerate(run.phases):
        stop = run.phases[k + 1].time_s if k + 1 < len(run.phases) else end_s
        if spans and spans[-1][2] == ph.phase:  # a marking change within the same phase
            spans[-1] = (spans[-1][0], stop, ph.phase)
        else:
            spans.append((ph.time_s, stop, ph.phase))
    return spans


def timeline_figure(run: RunData) -> Figure:
    """One row per kind of event against simulated time; labels beside the markers."""
    u, unit = time_unit(run)
    rows = event_rows(run)
    end_s = max([float(run.flown.time_s[-1]) if run.flown.time_s.size else 0.0]
                + [t for r in rows.values() for t, _ in r]
                + [p.time_s for p in run.phases])
    names = ["supervisor phase", *rows] if run.phases else list(rows)
    fig = new_figure(10.0, 1.2 + 0.8 * len(names))
    ax = fig.add_subplot()
    colours = {"waypoints": "tab:blue", "alarms": "tab:red", "events": "0.3",
               "replans": "tab:purple"}
    for y, name in enumerate(names):
        if name == "supervisor phase":
            for k, (t0, t1, phase) in enumerate(phase_spans(run, end_s)):
                ax.broken_barh([(t0 / u, max(t1 - t0, 1e-9) / u)], (y - 0.3, 0.6),
                               facecolors=f"C{k % 10}", alpha=0.45)
                ax.text(t0 / u, y + 0.35, phase, fontsize=7, rotation=20, va="bottom")
            continue
        for k, (t, label) in enumerate(rows[name]):
            ax.plot(t / u, y, marker="|" if name == "waypoints" else "o", ms=12 if
                    name == "waypoints" else 6, color=colours[name], ls="none")
            ax.annotate(label[:40], (t / u, y), textcoords="offset points",
                        xytext=(3, 6 + 10 * (k % 3)), fontsize=7, rotation=20)
    if run.flown.time_s.size:
        ax.axvline(run.flown.time_s[-1] / u, color="k", lw=0.6, ls=":")
    ax.set_yticks(range(len(names)), [f"{n} ({len(rows.get(n, run.phases))})"
                                      for n in names])
    ax.set_ylim(-0.6, len(names) - 0.1)
    ax.set_xlim(-0.02 * end_s / u, 1.08 * max(end_s, 1.0) / u)
    ax.set_xlabel(f"time since start, {unit} (dotted: last logged state)")
    ax.set_title(f"{run.scenario}: events")
    ax.grid(axis="x", alpha=0.3)
    return fig
