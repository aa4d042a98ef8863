"""The planned climb can be flown (issue #12, vertical profile): the profile's rate is set at
the end of the climb that climbs worst, 70 % of the full-power rate there, so the closed loop
climbs at it without saturating the throttle and reaches the altitude when the plan says."""

from __future__ import annotations

import math

import pytest

from aircraft.flight import start_trimmed
from aircraft.loading import EMPTY_MASS_KG, NOMINAL_PAYLOAD_KG
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from bench.sim.loop import FlightLoop
from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.guide import Guidance
from planner.performance import profile_rate_mps


def test_a_climb_is_set_at_its_worst_end():
    """Closed form on the table: the rate of a 300 -> 3,000 m climb is the smaller of the two
    ends' rates (here the bottom's), a descent's the mid-altitude one."""
    table = PerformanceTable()
    tas, mass = 50.0, 1000.0
    ends = [table.climb_rate_mps(tas, a, mass) for a in (300.0, 3000.0)]
    rate, alt = profile_rate_mps(table, tas, 300.0, 3000.0, mass)
    assert rate == pytest.approx(min(ends)) and alt == 300.0
    assert ends[0] < table.climb_rate_mps(tas, 1650.0, mass)  # mid-altitude would promise more
    assert profile_rate_mps(table, tas, 3000.0, 300.0, mass) == (
        table.descent_rate_mps(tas, 1650.0, mass), 1650.0)


@pytest.mark.slow
@pytest.mark.parametrize(("alt0_m", "alt1_m", "tas_mps", "mass_kg"),
                         [(1500.0, 3000.0, 52.7, 1000.0), (300.0, 3000.0, 45.0, 1010.0)])
def test_the_planned_climb_is_flown_in_time_with_throttle_in_hand(alt0_m, alt1_m, tas_mps,
                                                                   mass_kg):
    table = PerformanceTable()
    rate, _ = profile_rate_mps(table, tas_mps, alt0_m, alt1_m, mass_kg)
    planned_s = (alt1_m - alt0_m) / rate
    ac = Aircraft()
    start_trimmed(ac, lat_rad=math.radians(45.0), lon_rad=0.0, alt_m=alt0_m, tas_mps=tas_mps,
                  heading_rad=0.0, fuel_kg=mass_kg - EMPTY_MASS_KG - NOMINAL_PAYLOAD_KG,
                  payload_kg=NOMINAL_PAYLOAD_KG)
    far_lat = 45.0 + math.degrees(1.5 * tas_mps * planned_s / 6.371e6)
    plan = FlightPlan((Waypoint("A", 45.0, 0.0, alt0_m), Waypoint("B", far_lat, 0.0, alt1_m)),
                      (LegTarget(tas_mps=tas_mps, climb_rate_mps=rate),), turn_radius_m=0.0)
    loop = FlightLoop(ac, guidance_hz=5.0, record_hz=5.0)
    throttle = ac.node("fcs/throttle-pos-norm[0]")
    reached, thr = [], []

    def watch(s, sp) -> bool:
        thr.append(throttle.get_double_value())
        if s.alt_m >= alt1_m - 3.0:
            reached.append(s.time_s - loop.start_time_s)
            return True
        return False

    loop.fly(Guidance(plan), until_time_s=loop.start_time_s + 1.3 * planned_s, monitor=watch)
    assert reached, f"not at {alt1_m:.0f} m after 1.3 x the planned {planned_s:.0f} s"
    assert reached[0] == pytest.approx(planned_s, rel=0.03)
    assert max(thr) < 0.98 - 0.02  # the autopilot's cap is 0.98: throttle left in hand
