"""Mission supervisor: a small Petri-net engine and the paper's MISSION net (Fig. 2)."""

from bench.onboard.supervisor.mission_net import MISSION_NET, Supervisor, mission_net
from bench.onboard.supervisor.petri import PetriNet, PetriPlayer, SupervisorError, Transition

__all__ = ["MISSION_NET", "PetriNet", "PetriPlayer", "Supervisor", "SupervisorError",
           "Transition", "mission_net"]
