"""One valid example message per topic: documentation of the schemas, and data for tests.

Values are plausible for a MALE UAV near Toulouse; they come from nowhere but this file.
"""

from __future__ import annotations

import math
from typing import Any

from bench.mcaplog.foxglove_msgs import (
    LogLevel,
    danger_zone_features,
    geojson_message,
    location_fix,
    log_message,
    path_features,
)
from bench.mcaplog.schemas import Topic


def state_message(t_s: float, i: int = 0) -> dict[str, Any]:
    """A /state message at `t_s`, varied by the step index `i` (straight climb heading 045°)."""
    return {
        "time_s": t_s,
        "lat_deg": 43.5 + 1.0e-5 * i,
        "lon_deg": 1.4 + 1.4e-5 * i,
        "alt_m": 1500.0 + 0.25 * i,
        "tas_mps": 36.0 + 0.001 * (i % 100),
        "gs_mps": 34.5,
        "heading_rad": math.pi / 4,
        "roll_rad": 0.0,
        "pitch_rad": 0.035,
        "vs_mps": 2.5,
        "fuel_kg": max(0.0, 300.0 - 0.0012 * i),
        "fuel_flow_kg_s": 0.0071,
        "throttle": 0.72,
        "rpm": 5200.0,
    }


def example_messages(t_s: float = 12.5) -> dict[str, dict[str, Any]]:
    """A valid message for every default topic, at simulated time `t_s`."""
    waypoints = [("TOW", 43.50, 1.40), ("ENU1", 43.80, 1.90), ("EXU1", 44.10, 2.30),
                 ("LW1", 43.52, 1.45)]
    return {
        Topic.STATE: state_message(t_s),
        Topic.SETPOINTS: {
            "time_s": t_s, "leg_from": "TOW", "leg_to": "ENU1", "tas_mps": 36.0,
            "alt_m": 3000.0, "course_rad": 0.8, "roll_rad": 0.1, "xtrack_m": -12.5,
        },
        Topic.PLAN: {
            "time_s": t_s, "plan_index": 0, "reason": "initial", "algorithm": "FH2E1R4",
            "status": "optimal", "path": [w[0] for w in waypoints],
            "durations_s": [1520.0, 1410.5, 3802.25], "speeds_mps": [36.0, 41.5, 33.0],
            "fuel_kg": [9.1, 10.4, 21.7], "g": -57912.5,
            "statistics": {"nodes_developed": 1834, "first_admissible_g": -41000.0,
                           "best_g": -57912.5, "first_admissible_nodes": 12,
                           "best_nodes": 1290},
        },
        Topic.AWARENESS: {
            "time_s": t_s, "fuel_est_kg": 281.2, "fuel_std_kg": 1.6, "leak_est_kg_s": 1.0e-5,
            "leak_std_kg_s": 4.0e-5, "thrust_deficit_frac": 0.01, "alarms": [],
        },
        Topic.SUPERVISOR: {
            "time_s": t_s, "marking": {"GO2ENU": 1, "INIT_PLANNING": 0, "TO": 0},
            "fired": "take_off_done", "phase": "GO2ENU",
        },
        Topic.COMPARISON: {
            "time_s": t_s, "leg_index": 0, "from": "TOW", "to": "ENU1",
            "fuel_planned_kg": 9.1, "fuel_flown_kg": 9.25, "time_planned_s": 1520.0,
            "time_flown_s": 1526.4, "arrival_error_s": 6.4, "xtrack_rms_m": 8.2,
            "xtrack_max_m": 31.0, "alt_err_rms_m": 4.4, "tas_err_rms_kt": 0.9,
            "tas_plan_err_rms_kt": 1.2, "turn_excess_deg": 3.5, "survival_planned": 1.0,
            "survival_flown": 1.0,
        },
        Topic.CHECKS: {
            "time_s": t_s, "name": "mission_fuel_error", "passed": True, "value": 1.6,
            "limit": 3.0, "unit": "%",
        },
        Topic.TRACK: location_fix(t_s, 43.5, 1.4, 1500.0, heading_rad=math.pi / 4),
        Topic.MAP_PLAN: geojson_message(path_features(waypoints)),
        Topic.MAP_DANGER_ZONES: geojson_message(
            danger_zone_features([("DG1", 43.9, 2.0, 8000.0), ("DG2", 44.0, 2.4, 5000.0)])),
        Topic.EVENTS: log_message(t_s, LogLevel.WARNING, "alarm: fuel leak estimated 0.8 g/s",
                                  name="awareness"),
        Topic.MISSION: {
            "time_s": t_s, "reason": "initial", "origin": {"lat_deg": 43.5, "lon_deg": 1.4},
            "waypoints": [
                {"id": "TOW", "type": "TOW", "lat_deg": 43.5, "lon_deg": 1.4, "alt_m": 1500.0,
                 "window_s": [None, None], "in_station_range": True},
                {"id": "LW1", "type": "LW", "lat_deg": 43.6, "lon_deg": 1.5, "alt_m": 1500.0,
                 "window_s": [0.0, 36000.0], "in_station_range": True}],
            "subsets": [{"id": "W_TOW", "nodes": ["TOW"], "disjunctive": True,
                         "successors": ["W_LW"]},
                        {"id": "W_LW", "nodes": ["LW1"], "disjunctive": True, "successors": []}],
            "objectives": [], "zones": [{"id": "DG1", "lat_deg": 43.9, "lon_deg": 2.0,
                                         "radius_m": 8000.0, "kill_rate_per_s": 1.0e-4}],
            "wind_en_mps": [0.0, -5.0], "reserve_kg": 30.0,
            "costs": {"price": 1.0e6, "fuel_per_kg": 10.0, "time_per_s": 1.0},
            "aircraft": {"model": "male", "empty_kg": 512.0, "payload_kg": 204.0,
                         "fuel_kg": 250.0, "mass_kg": 966.0,
                         "envelope": [{"alt_m": 1500.0, "stall_mps": 25.1, "tas_min_mps": 30.1,
                                       "tas_max_mps": 58.2}]},
        },
    }
