"""The run's acceptance checks as a function of what was measured and of the scenario's
tolerances: the same flight can be re-judged under other tolerances without flying it again."""

from __future__ import annotations

from dataclasses import dataclass

from bench.scenario import Checks, Expectations


@dataclass(frozen=True)
class CheckResult:
    """One acceptance check: measured value against its limit."""

    name: str
    passed: bool
    value: float
    limit: float
    unit: str

    def as_dict(self) -> dict:
        """The check as logged on /checks and printed under `checks`."""
        return {"name": self.name, "passed": bool(self.passed), "value": float(self.value),
                "limit": float(self.limit), "unit": self.unit}


@dataclass(frozen=True)
class LandingMeasures:
    """What the landing checks judge (m, m/s): where the wheels touched against the runway's
    touchdown zone, the sink rate against the gear's limit, the centreline, the stop."""

    touchdown_along_m: float
    touchdown_zone_m: tuple[float, float]
    sink_rate_mps: float
    sink_limit_mps: float
    centreline_m: float  # at touchdown, |xtrack|
    centreline_limit_m: float
    stopped_on_runway: bool


#: how far the flown glide's height may lie from the predicted one (m): the glide's measured
#: spread is -2..+13 m over seven JSBSim glides of 20-30 km in 15 kt of wind
#: (tests/guidance/test_glide_flown.py); 100 m is about 4 % of the 2,700 m such a glide uses and
#: half an orbit's height loss, what an engine-out approach's circuit height can absorb
GLIDE_HEIGHT_TOL_M = 100.0


@dataclass(frozen=True)
class GlideMeasures:
    """What the engine-out checks judge (m MSL): the prediction (reachable or not, the height
    over the field or where the glide ended) against what was flown."""

    predicted_reachable: bool
    reached: bool  # flown: abeam the field at or above the approach height
    height_error_m: float  # flown - predicted, abeam the field or where the glide ended
    landing_attempted: bool = False  # a dead-stick landing was flown after the glide


@dataclass(frozen=True)
class FlightMeasures:
    """What the checks judge (kg, s, Σλ·s, %); `detection_delays_s` is (failure id, delay)."""

    landed: bool
    fuel_min_kg: float
    worst_window_s: float  # largest arrival outside a node's window (s; <= 0 inside all)
    exposure_planned: float
    exposure_flown: float
    fuel_planned_kg: float
    fuel_flown_kg: float
    duration_planned_s: float
    duration_flown_s: float
    replans: int  # replans that took over or were answered (superseded ones not counted)
    fallback_unsafe: bool
    supervised: bool  # the scenario has events: replan count and safety are judged
    detection_delays_s: tuple[tuple[str, float], ...]
    landing: LandingMeasures | None = None  # a landing was flown to the end
    glide: GlideMeasures | None = None  # the flight ended with an engine-out glide
    #: a take-off was flown: (where it lifted off, the runway's length), m from the threshold
    takeoff_liftoff_m: tuple[float, float] | None = None

    @property
    def fuel_error_pct(self) -> float:
        """|flown − planned| / planned fuel, %."""
        return abs(self.fuel_flown_kg - self.fuel_planned_kg) / self.fuel_planned_kg * 100.0

    @property
    def time_error_pct(self) -> float:
        """|flown − planned| / planned duration, %."""
        return (abs(self.duration_flown_s - self.duration_planned_s)
                / self.duration_planned_s * 100.0)


def glide_checks(m: FlightMeasures, *, checks: Checks, expect: Expectations
                 ) -> list[CheckResult]:
    """An engine-out flight is judged on what the stop leaves to judge: the arrivals and the
    exposure before it, the stop's detection delay, the glide reaching the field when it was
    predicted to (and not when it was not), the flown height against the predicted one, and
    the scenario's expectation of reach when it states one. The powered mission's fuel, time,
    reserve, landing and replan count are not judged: the glide replaced them."""
    g = m.glide
    assert g is not None
    expo_limit = m.exposure_planned * (1 + checks.exposure_rel_tol) + checks.exposure_abs_tol
    out = [
        CheckResult("time_windows", m.worst_window_s <= checks.window_tol_s, m.worst_window_s,
                    checks.window_tol_s, "s"),
        CheckResult("danger_exposure", m.exposure_flown <= expo_limit, m.exposure_flown,
                    expo_limit, "lambda*s"),
    ]
    for fid, delay in m.detection_delays_s:
        out.append(CheckResult(f"detection_delay[{fid}]",
                               delay <= expect.detection_delay_max_s, delay,
                               expect.detection_delay_max_s, "s"))
    out += [
        CheckResult("glide_reached", g.reached == g.predicted_reachable, float(g.reached),
                    float(g.predicted_reachable), "bool"),
        CheckResult("glide_prediction", abs(g.height_error_m) <= GLIDE_HEIGHT_TOL_M,
                    g.height_error_m, GLIDE_HEIGHT_TOL_M, "m"),
    ]
    out += _landing_checks(m)  # the dead-stick landing after the glide, when flown
    if g.landing_attempted and m.landing is None:  # flown, but never came to a stop
        out.append(CheckResult("stopped_on_runway", False, 0.0, 1.0, "bool"))
    if expect.glide_reachable is not None:
        out.append(CheckResult("glide_reachable_expected",
                               g.predicted_reachable == expect.glide_reachable,
                               float(g.predicted_reachable), float(expect.glide_reachable),
                               "bool"))
    return out


def flight_checks(m: FlightMeasures, *, reserve_kg: float, checks: Checks,
                  expect: Expectations) -> list[CheckResult]:
    """The checks of a flown mission, in the order they are reported (an engine-out glide's:
    `glide_checks`)."""
    if m.glide is not None:
        return glide_checks(m, checks=checks, expect=expect)
    expo_limit = m.exposure_planned * (1 + checks.exposure_rel_tol) + checks.exposure_abs_tol
    out = [
        CheckResult("landing_reached", m.landed, float(m.landed), 1.0, "bool"),
        CheckResult("fuel_reserve", m.fuel_min_kg >= reserve_kg, m.fuel_min_kg, reserve_kg,
                    "kg"),
        CheckResult("time_windows", m.worst_window_s <= checks.window_tol_s, m.worst_window_s,
                    checks.window_tol_s, "s"),
        CheckResult("danger_exposure", m.exposure_flown <= expo_limit, m.exposure_flown,
                    expo_limit, "lambda*s"),
        CheckResult("mission_fuel_error", m.fuel_error_pct <= 100 * checks.fuel_rel_tol,
                    m.fuel_error_pct, 100 * checks.fuel_rel_tol, "%"),
        CheckResult("mission_time_error", m.time_error_pct <= 100 * checks.time_rel_tol,
                    m.time_error_pct, 100 * checks.time_rel_tol, "%"),
    ]
    if m.supervised:
        out.append(CheckResult("replan_count",
                               expect.replans_min <= m.replans <= expect.replans_max,
                               float(m.replans), float(expect.replans_max), "replans"))
        out.append(CheckResult("safe_plan_held", not m.fallback_unsafe,
                               float(not m.fallback_unsafe), 1.0, "bool"))
    out += _landing_checks(m)
    for fid, delay in m.detection_delays_s:
        out.append(CheckResult(f"detection_delay[{fid}]",
                               delay <= expect.detection_delay_max_s, delay,
                               expect.detection_delay_max_s, "s"))
    return out


def _landing_checks(m: FlightMeasures) -> list[CheckResult]:
    """The take-off's and the landing's checks, when they were flown (the landing to the
    end, powered or dead-stick)."""
    out: list[CheckResult] = []
    if m.takeoff_liftoff_m is not None:
        along, length = m.takeoff_liftoff_m
        out.append(CheckResult("liftoff_on_runway", along <= length, along, length, "m"))
    ld = m.landing
    if ld is not None:
        first, last = ld.touchdown_zone_m
        inside = first <= ld.touchdown_along_m <= last  # nan (no touchdown): outside
        out += [
            CheckResult("touchdown_zone", inside, ld.touchdown_along_m, last, "m"),
            CheckResult("touchdown_sink_rate", ld.sink_rate_mps <= ld.sink_limit_mps,
                        ld.sink_rate_mps, ld.sink_limit_mps, "m/s"),
            CheckResult("touchdown_centreline", ld.centreline_m <= ld.centreline_limit_m,
                        ld.centreline_m, ld.centreline_limit_m, "m"),
            CheckResult("stopped_on_runway", ld.stopped_on_runway,
                        float(ld.stopped_on_runway), 1.0, "bool"),
        ]
    return out


def plan_checks(found: bool, violations: int | None) -> list[CheckResult]:
    """The checks of the initial plan: one was found, and the evaluator re-checked it."""
    out = [CheckResult("plan_found", found, float(found), 1.0, "bool")]
    if violations is not None:
        out.append(CheckResult("plan_verified", violations == 0, float(violations), 0.0,
                               "violations"))
    return out
