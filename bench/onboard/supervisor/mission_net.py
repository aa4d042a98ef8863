"""The MISSION Petri net of Chanthery, Barbier & Farges 2005 (section 2, Fig. 2) as data, and
the `Supervisor` that plays it for the bench loop.

Two components, one token each, so the flight goes on while the planner works (the bench does
not freeze physics during a replan):

* PHASE: INIT_PLANNING (initial plan computation) -> TO -> GO2ENU -> ... -> GO2LW -> END.
  The phase of a leg is named after its destination (section 2.2: "navigation to the next
  waypoint"): ENU -> GO2ENU, ENO -> GO2ENO, EXO (from ENO, or from IW when a replan started
  mid-observation) -> OPE_ENO2EXO, TW -> TRANS_TW, EXU -> GO2EXU, LW -> GO2LW. GO2ENO is ours:
  the paper lists the places TO, GO2ENU, OPE_ENO2EXO, TRANS_TW, GO2EXU, GO2LW, but a leg
  ENU -> ENO, TW -> ENO or EXO -> ENO' is neither an observation (profit is earned only on
  ENO -> EXO, inside the time window) nor any other listed action, so it gets its own place
  rather than being folded into OPE_ENO2EXO. TO lasts from plan acceptance to the first leg.
  END: landed, or mission not started (initial plan rejected: "the operator is informed").
* PLANNING: NO_PLAN (none in force: before the first plan, after END), PLAN_OK, REPLANNING
  (best plan within the budget), REPLANNING_FAST (close threat < 4 km: a fast admissible plan,
  method F), FALLBACK (no admissible plan, or abort: go to the nearest reachable LW).

Events (the `Supervisor` method of the same name signals each):

| event              | context                          | effect                                   |
| ------------------ | -------------------------------- | ---------------------------------------- |
| plan_ready         | —                                | INIT_PLANNING, NO_PLAN -> TO, PLAN_OK    |
| plan_rejected      | —                                | INIT_PLANNING, NO_PLAN -> END, NO_PLAN   |
| leg_started        | from_type, to_type (NODE_TYPES)  | flying phase -> phase of the destination |
| waypoint_reached   | node_type (TOW in TO)            | none; checks the phase's destination     |
| replanning_request | reason (REASONS)                 | -> REPLANNING / REPLANNING_FAST; abort:  |
|                    |                                  | -> GO2LW, FALLBACK; in FALLBACK: none    |
| replan_done        | found (bool)                     | -> PLAN_OK; not found: -> GO2LW, FALLBACK|
| landed             | —                                | GO2LW, any planning -> END, NO_PLAN      |

A replanning_request while replanning is accepted: the bench restarts the planner on the latest
situation. The mode stays fast once a fast request is pending (a close threat does not go away
because a far one was reported after it); a best request moves PLAN_OK or REPLANNING to
REPLANNING. In FALLBACK every request is accepted and leaves the net as it is ("abort": keep
going to the nearest LW). After an abort or a failed replan the phase is GO2LW until the bench
starts the first leg of its route home (which may be IW -> EXU, then EXU -> LW).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping

from bench.onboard.supervisor.petri import (
    PetriNet,
    PetriPlayer,
    SupervisorError,
    Transition,
    enabled,
)
from planner.mission import NodeType

NODE_TYPES = tuple(t.value for t in NodeType)  # TOW ENU EXU ENO EXO TW LW IW
REASONS = ("threat_far", "threat_close", "objective", "time_window", "weather", "failure",
           "estimate_update", "abort")
DEFAULT_FAST_REASONS = frozenset({"threat_close", "failure"})
"""Reasons planned with method F: the close threat (paper), and failures (our choice: a leak or
a power loss makes every second of the old plan costly)."""

FLYING = ("TO", "GO2ENU", "GO2ENO", "OPE_ENO2EXO", "TRANS_TW", "GO2EXU", "GO2LW")
PHASES = ("INIT_PLANNING", *FLYING, "END")
PLANNING = ("NO_PLAN", "PLAN_OK", "REPLANNING", "REPLANNING_FAST", "FALLBACK")
DESTINATION = {"TO": "TOW", "GO2ENU": "ENU", "GO2ENO": "ENO", "OPE_ENO2EXO": "EXO",
               "TRANS_TW": "TW", "GO2EXU": "EXU", "GO2LW": "LW"}
"""Node type that ends the leg of each flying phase."""
_ACTIVE = ("PLAN_OK", "REPLANNING", "REPLANNING_FAST")
_MODE = {"REPLANNING": "best", "REPLANNING_FAST": "fast", "FALLBACK": "abort"}


def mission_net() -> PetriNet:
    """Fig. 2 with its two components; every transition is listed, none is implicit."""
    ts = [Transition("plan_ready", ("INIT_PLANNING", "NO_PLAN"), ("TO", "PLAN_OK"), "plan_ready"),
          Transition("plan_rejected", ("INIT_PLANNING", "NO_PLAN"), ("END", "NO_PLAN"),
                     "plan_rejected")]
    targets = [p for p in FLYING if p != "TO"]
    ts += [Transition(f"leg {p}->{q}", (p,), (q,), "leg_started", f"to_{q}")
           for p in FLYING for q in targets]
    ts += [Transition(f"reached {DESTINATION[p]} in {p}", (p,), (p,), "waypoint_reached",
                      f"at_{DESTINATION[p]}") for p in FLYING]
    for src in _ACTIVE:
        best = "REPLANNING_FAST" if src == "REPLANNING_FAST" else "REPLANNING"
        ts.append(Transition(f"request best from {src}", (src,), (best,), "replanning_request",
                             "reason_best"))
        ts.append(Transition(f"request fast from {src}", (src,), ("REPLANNING_FAST",),
                             "replanning_request", "reason_fast"))
        ts += [Transition(f"abort in {p} from {src}", (p, src), ("GO2LW", "FALLBACK"),
                          "replanning_request", "reason_abort") for p in FLYING]
    ts.append(Transition("request in FALLBACK", ("FALLBACK",), ("FALLBACK",),
                         "replanning_request"))
    for src in ("REPLANNING", "REPLANNING_FAST"):
        ts.append(Transition(f"plan found after {src}", (src,), ("PLAN_OK",), "replan_done",
                             "found"))
        ts += [Transition(f"no plan after {src} in {p}", (p, src), ("GO2LW", "FALLBACK"),
                          "replan_done", "not_found") for p in FLYING]
    ts += [Transition(f"landed from {src}", ("GO2LW", src), ("END", "NO_PLAN"), "landed")
           for src in (*_ACTIVE, "FALLBACK")]
    return PetriNet(PHASES + PLANNING, tuple(ts), (("INIT_PLANNING", 1), ("NO_PLAN", 1)))


def guard_text(fast_reasons: Collection[str] = DEFAULT_FAST_REASONS) -> dict[str, str]:
    """What each guard of `mission_net()` asks of the context, for error messages."""
    fast = sorted(fast_reasons)
    best = [r for r in REASONS if r not in fast and r != "abort"]
    text = {"reason_abort": "reason=abort", "reason_fast": f"reason in {fast}",
            "reason_best": f"reason in {best}", "found": "found=True", "not_found": "found=False",
            "to_OPE_ENO2EXO": "to_type=EXO from_type in [ENO, IW]"}
    for phase, node in DESTINATION.items():
        text[f"at_{node}"] = f"node_type={node}"
        if phase not in ("TO", "OPE_ENO2EXO"):
            text[f"to_{phase}"] = f"to_type={node}"
    return text


def mission_guards(fast_reasons: Collection[str] = DEFAULT_FAST_REASONS
                   ) -> dict[str, Callable[[Mapping], bool]]:
    """Predicates for every guard of `mission_net()`, on the contexts of the event table."""
    fast = frozenset(fast_reasons)
    g: dict[str, Callable[[Mapping], bool]] = {
        "reason_abort": lambda c: c["reason"] == "abort",
        "reason_fast": lambda c: c["reason"] in fast,
        "reason_best": lambda c: c["reason"] != "abort" and c["reason"] not in fast,
        "found": lambda c: bool(c["found"]),
        "not_found": lambda c: not c["found"],
        "to_OPE_ENO2EXO": lambda c: c["to_type"] == "EXO" and c["from_type"] in ("ENO", "IW"),
    }
    for phase, node in DESTINATION.items():
        g[f"at_{node}"] = lambda c, node=node: c["node_type"] == node
        if phase not in ("TO", "OPE_ENO2EXO"):
            g[f"to_{phase}"] = lambda c, node=node: c["to_type"] == node
    return g


MISSION_NET = mission_net()

OnChange = Callable[[float, dict[str, int], str | None, str, str | None], None]
#: The phases flown in steps of their own, and the steps (`Supervisor.sub_phase`): the take-off
#: controller's (guidance.takeoff), then the departure leg from the climb-out point to the TOW
#: (bench.departure), and the landing's
SUB_PHASES = {"TO": ("runup", "roll", "rotate", "climb", "departure"),
              "GO2LW": ("divert", "approach", "final", "flare", "touchdown", "rollout",
                        "stopped", "go_around", "glide")}
"""Steps of the phases flown in steps; GO2LW's "glide": the engine-out glide to a field, which
the on-board system enters when the glide takes over from a powered plan (after the fallback)."""


class Supervisor:
    """Plays `MISSION_NET` for the bench loop; `on_change(time_s, marking, fired, phase,
    sub_phase)` is called at start, after every firing (self-loops included: they are logged
    events) and at every sub-phase of a phase flown in steps (`SUB_PHASES`)."""

    def __init__(self, on_change: OnChange | None = None, *,
                 fast_reasons: Collection[str] = DEFAULT_FAST_REASONS):
        unknown = sorted(set(fast_reasons) - set(REASONS[:-1]))  # abort is never planned
        if unknown:
            raise ValueError(f"fast_reasons: {unknown} not among {REASONS[:-1]}")
        self._player = PetriPlayer(MISSION_NET, mission_guards(fast_reasons))
        self._guard_text = guard_text(fast_reasons)
        self._on_change = on_change
        self._time_s: float | None = None
        self.history: list[tuple[float, str]] = []
        self._sub_phase: str | None = None

    @property
    def phase(self) -> str:
        """The marked place of the PHASE component."""
        return next(p for p in PHASES if self._player.marking.tokens(p))

    @property
    def planning(self) -> str:
        """The marked place of the PLANNING component."""
        return next(p for p in PLANNING if self._player.marking.tokens(p))

    @property
    def marking(self) -> dict[str, int]:
        """Every place -> tokens."""
        return self._player.marking.as_dict()

    def start(self, time_s: float) -> None:
        """Report the initial marking (INIT_PLANNING, NO_PLAN); call once, first."""
        if self._time_s is not None:
            raise SupervisorError(f"supervisor started twice (at {self._time_s} s and {time_s} s)")
        self._time_s = float(time_s)
        self._notify(None)

    def plan_ready(self, time_s: float) -> None:
        """The initial plan is accepted (profits exceed costs): the mission starts."""
        self._signal(time_s, "plan_ready", {})

    def plan_rejected(self, time_s: float) -> None:
        """No initial plan worth flying: the operator is informed, the mission is over."""
        self._signal(time_s, "plan_rejected", {})

    def leg_started(self, time_s: float, from_type: str, to_type: str) -> None:
        """A leg from a node of `from_type` (IW: mid-leg replan point) to one of `to_type`."""
        self._check_type("from_type", from_type)
        self._check_type("to_type", to_type)
        self._signal(time_s, "leg_started", {"from_type": from_type, "to_type": to_type})

    @property
    def sub_phase(self) -> str | None:
        """The step of the phase in progress (`SUB_PHASES`), None when it has none."""
        return self._sub_phase

    def enter_sub_phase(self, time_s: float, name: str) -> None:
        """A step of the phase in progress begins (e.g. TO: "roll" at brake release); logged.
        SupervisorError when the phase has no such step."""
        steps = SUB_PHASES.get(self.phase, ())
        if name not in steps:
            raise SupervisorError(f"sub-phase {name!r} at {time_s:.1f} s: phase {self.phase} "
                                  f"has {list(steps) or 'none'}")
        self._time_s = float(time_s)
        self._sub_phase = name
        self._notify(None)

    def waypoint_reached(self, time_s: float, node_type: str) -> None:
        """The current leg's destination, of `node_type`, is reached."""
        self._check_type("node_type", node_type)
        self._signal(time_s, "waypoint_reached", {"node_type": node_type})

    def replanning_request(self, time_s: float, reason: str) -> str:
        """Ask for a new plan; returns the mode the bench must run: "best", "fast" or "abort"
        (no planning: fly to the nearest reachable LW)."""
        if reason not in REASONS:
            raise SupervisorError(f"replanning_request: reason {reason!r} not among {REASONS}")
        self._signal(time_s, "replanning_request", {"reason": reason})
        return _MODE[self.planning]

    def mode_for(self, reason: str) -> str:
        """The mode a `replanning_request(reason)` would get now, without asking: the net
        decides it, so the latency the bench waits for is the one the replan will have."""
        if reason not in REASONS:
            raise SupervisorError(f"mode_for: reason {reason!r} not among {REASONS}")
        ts = enabled(MISSION_NET, self._player.marking, "replanning_request",
                     self._player.guards, {"reason": reason})
        if len(ts) != 1:
            raise SupervisorError(f"supervisor in phase {self.phase} (planning "
                                  f"{self.planning}) does not accept replanning_request "
                                  f"{reason!r}; accepted now: {self._accepted()}")
        return _MODE[next(p for p in ts[0].outputs if p in PLANNING)]

    def replan_done(self, time_s: float, found: bool) -> None:
        """The planner answered: an admissible plan (`found`) or none (fallback to an LW)."""
        self._signal(time_s, "replan_done", {"found": bool(found)})

    def landed(self, time_s: float) -> None:
        """Touch-down at an LW: the mission is over."""
        self._signal(time_s, "landed", {})

    def _check_type(self, field: str, value: str) -> None:
        if value not in NODE_TYPES:
            raise SupervisorError(f"{field} {value!r} not among {NODE_TYPES}")

    def _signal(self, time_s: float, event: str, context: Mapping) -> None:
        if self._time_s is None:
            raise SupervisorError(f"{event} before start()")
        if time_s < self._time_s:
            raise SupervisorError(f"{event} at {time_s} s, before the last signal at "
                                  f"{self._time_s} s: time goes backwards")
        fired = self._player.signal(event, context)
        if fired is None:
            raise SupervisorError(
                f"supervisor in phase {self.phase} (planning {self.planning}) does not accept "
                f"{event} {dict(context)}; accepted now: {self._accepted()}")
        self._time_s = float(time_s)
        self.history.append((self._time_s, fired.name))
        self._notify(fired.name)

    def _accepted(self) -> str:
        m = self._player.marking
        items = sorted({f"{t.event}({self._guard_text[t.guard]})" if t.guard else t.event
                        for t in MISSION_NET.transitions if all(m.tokens(p) for p in t.inputs)})
        return ", ".join(items) or "nothing (mission over)"

    def _notify(self, fired: str | None) -> None:
        if fired is not None:
            self._sub_phase = None  # a firing ends the step (a new phase starts at its first)
        if self._on_change is not None:
            self._on_change(self._time_s, self.marking, fired, self.phase, self._sub_phase)
