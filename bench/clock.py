"""The one conversion between clocks: JSBSim, the flight loop and guidance speak simulation
time (s since JSBSim started, trim included); everything above them speaks mission time (s since
the mission started over the take-off waypoint)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MissionClock:
    """Mission time 0 is simulation time `t0_sim_s`."""

    t0_sim_s: float

    def mission_s(self, sim_s: float) -> float:
        """Simulation time -> mission time (s)."""
        return sim_s - self.t0_sim_s

    def sim_s(self, mission_s: float) -> float:
        """Mission time -> simulation time (s)."""
        return self.t0_sim_s + mission_s
