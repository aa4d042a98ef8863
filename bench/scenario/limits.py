"""The bounds a scenario's values must keep, each with its unit and the reason for it (a value
beyond one would be rejected, crash or be silently wrong later, in the planner, the flight or
the log)."""

from __future__ import annotations

import re

from pymap3d import vincenty

from aircraft.calibrate import EMPTY_MASS_KG, Grid

NAME_PATTERN = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]{0,99}")
"""A scenario name: 1-100 letters, digits, `-`, `_`, `.`, not starting with `.`. The run log is
`logs/NAME-seedN.mcap`: no separator, no control character, no hidden file, no `..` escaping the
output folder, and well below the 255-byte file-name limit of common file systems."""

MTOW_KG = max(Grid().mass_kg)
"""Maximum take-off mass, kg: the top mass of the performance table's grid (1,016 kg); a heavier
aircraft would be clamped to it silently by the table's interpolation."""

MIN_MASS_KG = min(Grid().mass_kg)
"""Lowest mass of the performance table's grid (600 kg): the lightest mass a plan may fly,
empty + payload + reserve, must not lie below it, or the table would clamp it silently."""

AIRCRAFT_EMPTY_MASS_KG = EMPTY_MASS_KG
"""Empty mass, kg (the calibration's): total mass = empty + payload + fuel."""

MAX_RANGE_FROM_ORIGIN_KM = 1000.0
"""Farthest a waypoint, a zone or an event's position may lie from the origin, km (great circle).
The mission is planned in one flat ENU frame at the origin: a point at distance d is projected at
R·sin(d/R), a length error of about d²/(6R²), 0.4 % at 1,000 km, a fifth of the tightest check
tolerance (time, 2 %); the farthest shipped waypoint is at 316 km (long.toml)."""

MAX_ZONE_RADIUS_KM = 500.0
"""Largest danger-zone radius (initial zones and threat events), km. The zones model air-defence
envelopes (the shipped ones 4-15 km; the longest-range surface-to-air systems reach ~400 km);
500 km is half the frame's range limit, so a zone stays within the region where the flat frame
holds, and far below an Earth quadrant (10,008 km), where the log's circle drawing
(great-circle destination points) breaks down."""

MAX_TIME_S = 2 * 86400.0
"""Latest time in an arrival or observation window, s from the start: two days, beyond any
flight of the aircraft (300 kg of fuel lasts about 30 h at the table's lowest fuel flow)."""

MAX_REL_TOL = 1.0
"""Largest relative tolerance of a check (fuel, time, exposure): 100 % of the planned value; a
larger one passes anything and only hides a broken comparison."""

MAX_WINDOW_TOL_S = 3600.0
"""Largest lateness or earliness allowed at a window, s: one hour, beyond which a window check
no longer checks anything on missions of 0.7-20 h."""

MAX_EXPOSURE_ABS_TOL = 1.0
"""Largest absolute exposure tolerance, λ·s (the hazard integral): 1 is a survival factor of
e⁻¹ = 37 %, already more than any plan would accept."""

MAX_DETECTION_DELAY_S = 3600.0
"""Longest onset-to-alarm delay that may be required, s: an alarm an hour late is no alarm on
these missions (the shipped scenarios ask for 600-900 s)."""

MAX_REPLANS = 1000
"""Largest replan-count bound: the default `replans_max`, i.e. no limit in practice."""

MAX_BUDGET_NODES = 1_000_000
"""Largest node budget of a search: the nominal mission develops 84 nodes for its best plan and
the 25-waypoint mission a few thousand; a million developed nodes is hours of planning, beyond
which a budget is a typing error that would only look like a hung run."""

MAX_LATENCY_S = 600.0
"""Longest replan latency, s: a plan that takes over ten minutes after its request was
computed for a point several tens of km back; the scenarios use 2 and 20 s."""

def great_circle_m(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float) -> float:
    """Geodesic distance on the WGS84 ellipsoid, m (pymap3d's Vincenty)."""
    return float(vincenty.vdist(lat1_deg, lon1_deg, lat2_deg, lon2_deg)[0])


MAX_STATION_RANGE_KM = 400.0
"""Longest range of a ground station, km: a station's data link is line of sight, and the radio
horizon (4/3 Earth radius) of an aircraft at the performance table's ceiling, 8,000 m, is
sqrt(2 · 4/3 · R · h) = 369 km, plus about 20 km for a 30 m mast. A longer range is not a
line-of-sight link (a satellite link has no range: give no station and flag the EXOs)."""

CALIBRATED_WIND_20FT_MPS = (15.0,)
"""The 20-ft winds (m/s) at which `bench calibrate --turbulence` flew the turbulence costs the
planner prices (bench.calibration.turbulence.WIND_20FT_MPS). MIL-F-8785C scales turbulence
below 2,000 ft AGL by this wind (above 2,000 ft the severity's exceedance curve alone sets
it); the calibration's points are all above (1,000-5,000 m), so another 20-ft wind changes
nothing the planner prices as long as the flight stays above 2,000 ft: below it, it would be
priced by costs nobody measured, which the loader refuses (LOW_TURBULENCE_ALT_M)."""

LOW_TURBULENCE_ALT_M = 609.6
"""2,000 ft (m; AGL, which is MSL here: no terrain model): below it MIL-F-8785C's turbulence
depends on the 20-ft wind, so a waypoint below it with turbulence on and an uncalibrated 20-ft
wind is refused."""

MAX_WIND_20FT_KT = 90.0
"""The largest 20-ft wind, kt: MIL-F-8785C's figure of low-altitude intensity spans 0-90 kt
(light 15, moderate 30, severe 45 kt)."""

WIND_20FT_TOL_KT = 0.01
"""How close to a calibrated 20-ft wind a scenario's value (in kt) must be: 15 m/s is
29.1577 kt, written 29.16."""

TURBULENCE_LEVELS = {"light": 3, "moderate": 4, "severe": 6}
"""The named turbulence levels and their JSBSim milspec index: the rows of MIL-F-8785C's
probability-of-exceedance figure (light 1e-2, moderate 1e-3, severe 1e-5)."""


RUNWAY_ELEVATION_M = (-400.0, 4500.0)
"""A runway's (and `[flight] field_elevation_m`'s) elevation, m MSL: from the lowest land
airfields (the Dead Sea shore, about -400 m) to the highest (about 4,400 m); beyond, a typing
error (feet for metres, or a sign)."""

RUNWAY_LENGTH_M = (300.0, 5000.0)
"""A runway's length, m: a short strip a MALE UAV of about 1 t still uses (300 m) to the longest
paved runways (about 5,000 m)."""

RUNWAY_WIDTH_M = (10.0, 100.0)
"""A runway's width, m: a narrow strip (10 m) to the widest paved runways (about 100 m)."""

DEFAULT_RUNWAY_WIDTH_M = 30.0
"""`width_m` when absent: a common paved runway width (ICAO code letter C or more)."""

DERIVED_RUNWAY_LENGTH_M = 1500.0
"""The length of a runway derived at a TOW or an LW (`[flight]` on, no `runway` given), m: a
plain regional runway, several times the ground roll of a MALE UAV of about 1 t."""

MAX_RUNWAY_OFFSET_KM = 30.0
"""Farthest a TOW's or an LW's runway threshold may lie from that waypoint, km (horizontal,
on the ellipsoid): the take-off climbs out to the TOW and the approach starts at the LW, a few
minutes of flight; a runway farther away is another airfield, most likely a wrong id or a
typing error in its position."""

MIN_CENTROID_DISTANCE_M = 1.0
"""A derived runway's heading is the bearing between its waypoint and a centroid of other
waypoints; closer than this (m) the bearing is undefined, and the runway must be given."""

FLIGHT_CLIMB_OUT_AGL_M = (50.0, 500.0)
"""`[flight] climb_out_agl_m`, m above the runway: where the take-off phase ends (gear and flaps
up, climb at Vy): from a low 50 m to 500 m."""

FLIGHT_PATTERN_AGL_M = (150.0, 1000.0)
"""`[flight] pattern_agl_m`, m above the runway: the circuit height, from a low 150 m (about
500 ft) to 1,000 m (about 3,300 ft)."""

FLIGHT_GLIDE_PATH_DEG = (2.5, 5.0)
"""`[flight] glide_path_deg`: a stabilised approach is flown on a 3° path; 2.5-5° spans the
published glide slopes (steep approaches up to about 5°, issue #15: 3-5°)."""

FLIGHT_CROSSWIND_LIMIT_KT = (0.0, 40.0)
"""`[flight] crosswind_limit_kt`: the demonstrated crosswinds of light aircraft and MALE UAVs
are 10-25 kt; 40 kt is beyond any of them (0: no crosswind allowed)."""
