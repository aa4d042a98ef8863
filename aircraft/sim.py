"""Thin, defensive wrapper around one JSBSim `FGFDMExec` flying the project's own model.

SI in and out (m, s, kg, rad, N); conversions happen here and nowhere else. Writes are
checked against the model's property catalogue so that a typo is an error rather than a
new, silently ignored property. One `Aircraft` owns one `FGFDMExec`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from math import isfinite
from pathlib import Path

from aircraft.errors import (
    InitialConditionError,
    ModelLoadError,
    PropertyError,
    SimulationDiverged,
)
from aircraft.units import KG_PER_LB, M_PER_FT, M_PER_IN, N_PER_LBF

#: Directory that holds `aircraft/<model>/<model>.xml` (JSBSim's "root").
PROJECT_ROOT = Path(__file__).resolve().parent.parent

_STATE_PROPERTIES = {
    "time_s": "simulation/sim-time-sec",
    "lat_rad": "position/lat-geod-rad",
    "lon_rad": "position/long-gc-rad",
    "alt_ft": "position/h-sl-ft",
    "vt_fps": "velocities/vtrue-fps",
    "vn_fps": "velocities/v-north-fps",
    "ve_fps": "velocities/v-east-fps",
    "vd_fps": "velocities/v-down-fps",
    "phi_rad": "attitude/phi-rad",
    "theta_rad": "attitude/theta-rad",
    "psi_rad": "attitude/psi-rad",
    "alpha_rad": "aero/alpha-rad",
    "beta_rad": "aero/beta-rad",
    "p_rad_s": "velocities/p-rad_sec",
    "q_rad_s": "velocities/q-rad_sec",
    "r_rad_s": "velocities/r-rad_sec",
    "fuel_lb": "propulsion/total-fuel-lbs",
    "weight_lb": "inertia/weight-lbs",
    "fuel_flow_pps": "propulsion/engine[0]/fuel-flow-rate-pps",
    "throttle": "fcs/throttle-pos-norm[0]",
    "rpm": "propulsion/engine[0]/engine-rpm",
    "thrust_lbf": "propulsion/engine[0]/thrust-lbs",
}


@dataclass(frozen=True)
class AircraftState:
    """Aircraft state in SI; angles in rad, heading from true north, positive clockwise."""

    time_s: float
    lat_rad: float
    lon_rad: float
    alt_m: float
    tas_mps: float
    v_north_mps: float
    v_east_mps: float
    v_down_mps: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    alpha_rad: float
    beta_rad: float
    p_rad_s: float
    q_rad_s: float
    r_rad_s: float
    fuel_kg: float
    mass_kg: float
    fuel_flow_kg_s: float
    throttle: float
    engine_rpm: float
    thrust_n: float
    #: contents of each tank (kg, tank order of the model): what per-tank probes measure
    tank_fuel_kg: tuple[float, ...] = ()

    @property
    def ground_speed_mps(self) -> float:
        """Horizontal ground speed."""
        return math.hypot(self.v_north_mps, self.v_east_mps)

    @property
    def vs_mps(self) -> float:
        """Vertical speed, positive up."""
        return -self.v_down_mps


def _canonical(name: str) -> str:
    """JSBSim lists index 0 without brackets: `tank[0]` and `tank` are the same node."""
    return name.replace("[0]", "")


def _quiet_jsbsim() -> None:
    # JSBSim prints a banner and load messages unless its debug level is 0 at construction.
    os.environ.setdefault("JSBSIM_DEBUG", "0")


class Aircraft:
    """One JSBSim instance of `model`, loaded from the project's own aircraft directory."""

    def __init__(self, model: str = "male", *, root: Path | None = None, dt_s: float = 1 / 120):
        import jsbsim  # imported here so that tools which never fly do not pay for it

        root = Path(root) if root is not None else PROJECT_ROOT
        model_file = root / "aircraft" / model / f"{model}.xml"
        if not model_file.is_file():
            known = sorted(
                p.name for p in (root / "aircraft").iterdir() if (p / f"{p.name}.xml").is_file()
            ) if (root / "aircraft").is_dir() else []
            raise ModelLoadError(
                f"unknown aircraft model '{model}': no file {model_file} "
                f"(models here: {', '.join(known) or 'none'})"
            )
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise InitialConditionError(f"time step dt_s must be positive, got {dt_s}")
        _quiet_jsbsim()
        self.model = model
        self.dt_s = dt_s
        self._root = root
        self._fdm = jsbsim.FGFDMExec(str(root), None)
        self._fdm.set_debug_level(0)
        self._fdm.disable_output()
        if not self._fdm.load_model(model):
            raise ModelLoadError(f"JSBSim could not load model '{model}' from {model_file}")
        self._fdm.set_dt(dt_s)
        self._pm = self._fdm.get_property_manager()
        self._catalogue = self._read_catalogue()
        self._nodes: dict[str, object] = {}
        self._state_nodes: tuple | None = None  # (state nodes, tank nodes), made at first read
        self._logged_nodes: tuple | None = None
        self._check_nodes: tuple | None = None  # the step's finiteness check (bound reads)
        self._tank_count = sum(
            1 for n in self._catalogue
            if n.startswith("propulsion/tank") and n.endswith("/contents-lbs")
        )
        # JSBSim exposes no capacity property: the model file declares its tanks full.
        self._tank_capacity_kg = tuple(
            self.get(f"propulsion/tank[{i}]/contents-lbs") * KG_PER_LB
            for i in range(self._tank_count)
        )
        # The payload point mass's place in the model, kept in JSBSim's own inches so that
        # `set_loading` puts it back exactly after a trim at a moved point mass.
        self._payload_location_in = (self.get("inertia/pointmass-location-X-inches"),
                                     self.get("inertia/pointmass-location-Z-inches"))

    # ----- properties ---------------------------------------------------------------
    def _read_catalogue(self) -> dict[str, bool]:
        """Property name -> writable, as the model declares them."""
        catalogue = {}
        for line in self._fdm.query_property_catalog("").splitlines():
            name, _, mode = line.strip().partition(" ")
            if name:
                catalogue[_canonical(name)] = "W" in mode
        return catalogue

    def _node(self, name: str):
        node = self._nodes.get(name)
        if node is None:
            # FCS component outputs exist as nodes without being listed in the catalogue.
            node = self._pm.get_node(name, False)
            if node is None:
                raise PropertyError(f"property '{name}' does not exist in model '{self.model}'")
            self._nodes[name] = node
        return node

    def get(self, name: str) -> float:
        """Raw JSBSim property value (JSBSim units) through a cached node."""
        return self._node(name).get_double_value()

    def set(self, name: str, value: float) -> None:
        """Raw JSBSim property write, refused for unknown or read-only properties."""
        if not self._catalogue.get(_canonical(name), False):
            reason = "read-only" if _canonical(name) in self._catalogue else "not in the catalogue"
            raise PropertyError(f"cannot write property '{name}' of '{self.model}': {reason}")
        value = float(value)
        if not math.isfinite(value):
            raise PropertyError(f"cannot write non-finite value {value} to '{name}'")
        self._node(name).set_double_value(value)

    def node(self, name: str):
        """Cached property node for hot loops (`get_double_value`/`set_double_value`)."""
        return self._node(name)

    def governor_rpm_range(self) -> tuple[float, float]:
        """Propeller rpm the governor holds at advance 0 and 1, read from the model's files
        (JSBSim does not expose them as properties)."""
        if not hasattr(self, "_governor_rpm"):
            import xml.etree.ElementTree as ET

            folder = self._root / "aircraft" / self.model
            thruster = ET.parse(folder / f"{self.model}.xml").find(".//thruster")
            prop = ET.parse(folder / "Engines" / f"{thruster.get('file')}.xml").getroot()
            self._governor_rpm = (float(prop.findtext("minrpm")), float(prop.findtext("maxrpm")))
        return self._governor_rpm

    @property
    def tank_count(self) -> int:
        """Number of fuel tanks of the model."""
        return self._tank_count

    # ----- loading and initial conditions -------------------------------------------
    @property
    def fuel_capacity_kg(self) -> float:
        """Usable fuel of all tanks together, kg."""
        return sum(self._tank_capacity_kg)

    @property
    def payload_location_m(self) -> tuple[float, float]:
        """(x, z) of the payload point mass in the model (structural frame, m)."""
        x_in, z_in = self._payload_location_in
        return x_in * M_PER_IN, z_in * M_PER_IN

    @property
    def fuel_location_m(self) -> tuple[float, float]:
        """(x, z) of the fuel's centre of mass (structural frame, m): `set_loading` spreads the
        fuel evenly over the tanks, so it is their mean location whatever the quantity."""
        n = self.tank_count
        x_in = sum(self.get(f"propulsion/tank[{i}]/x-position") for i in range(n)) / n
        z_in = sum(self.get(f"propulsion/tank[{i}]/z-position") for i in range(n)) / n
        return x_in * M_PER_IN, z_in * M_PER_IN

    def set_loading(self, *, fuel_kg: float, payload_kg: float,
                    payload_location_m: tuple[float, float] | None = None) -> None:
        """Fuel spread evenly over the tanks, payload on point mass 0, at (x, z)
        `payload_location_m` (structural frame, m) or, by default, where the model puts it."""
        capacity_kg = sum(self._tank_capacity_kg)
        if not 0.0 <= fuel_kg <= capacity_kg + 1e-9:
            raise InitialConditionError(
                f"fuel_kg = {fuel_kg:g} kg is outside the tank capacity 0..{capacity_kg:.1f} kg"
            )
        if not 0.0 <= payload_kg <= 400.0:
            raise InitialConditionError(f"payload_kg = {payload_kg:g} kg is outside 0..400 kg")
        for i in range(self.tank_count):
            self.set(f"propulsion/tank[{i}]/contents-lbs", fuel_kg / self.tank_count / KG_PER_LB)
        self.set("inertia/pointmass-weight-lbs[0]", payload_kg / KG_PER_LB)
        x_in, z_in = (self._payload_location_in if payload_location_m is None
                      else (payload_location_m[0] / M_PER_IN, payload_location_m[1] / M_PER_IN))
        self.set("inertia/pointmass-location-X-inches", x_in)
        self.set("inertia/pointmass-location-Z-inches", z_in)

    def set_initial_conditions(
        self,
        *,
        lat_rad: float,
        lon_rad: float,
        alt_m: float,
        tas_mps: float,
        heading_rad: float,
        alpha_rad: float = 0.0,
        gamma_rad: float = 0.0,
        terrain_elevation_m: float = 0.0,
    ) -> None:
        """Wings-level initial state; body velocities from TAS and alpha, pitch = alpha + gamma.

        `terrain_elevation_m` is the ground below (sea level by default); trim lowers it so that
        sea-level points are not on the ground."""
        checks = (
            (-math.pi / 2 <= lat_rad <= math.pi / 2, f"lat_rad = {lat_rad} outside ±pi/2"),
            (-math.pi <= lon_rad <= 2 * math.pi, f"lon_rad = {lon_rad} outside -pi..2pi"),
            (-400.0 <= alt_m <= 15000.0, f"alt_m = {alt_m} outside -400..15000 m"),
            (alt_m > terrain_elevation_m + 5.0,
             f"alt_m = {alt_m} is not above the terrain at {terrain_elevation_m} m"),
            (0.0 <= tas_mps <= 120.0, f"tas_mps = {tas_mps} outside 0..120 m/s"),
            (abs(alpha_rad) < 0.6, f"alpha_rad = {alpha_rad} outside ±0.6 rad"),
            (abs(gamma_rad) < 0.6, f"gamma_rad = {gamma_rad} outside ±0.6 rad"),
        )
        for ok, message in checks:
            if not (ok and math.isfinite(lat_rad + lon_rad + alt_m + tas_mps + heading_rad)):
                raise InitialConditionError(f"impossible initial condition: {message}")
        v_fps = tas_mps / M_PER_FT
        self.set("ic/lat-geod-rad", lat_rad)
        self.set("ic/long-gc-rad", lon_rad)
        self.set("ic/terrain-elevation-ft", terrain_elevation_m / M_PER_FT)
        self.set("ic/h-sl-ft", alt_m / M_PER_FT)
        self.set("ic/psi-true-rad", heading_rad)
        self.set("ic/phi-rad", 0.0)
        self.set("ic/theta-rad", alpha_rad + gamma_rad)
        self.set("ic/u-fps", v_fps * math.cos(alpha_rad))
        self.set("ic/v-fps", 0.0)
        self.set("ic/w-fps", v_fps * math.sin(alpha_rad))
        for rate in ("ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec"):
            self.set(rate, 0.0)
        if not self._fdm.run_ic():
            raise InitialConditionError("JSBSim refused the initial conditions")

    def start_engine(self) -> None:
        """Magnetos on, fuel on and engine running, as after a normal start."""
        self.set("propulsion/magneto_cmd", 3)
        if self.get("ap/equivalence-ratio") <= 0.0:
            self.set("ap/equivalence-ratio", 1.0)
        self._fdm.get_propulsion().init_running(-1)

    # ----- stepping -----------------------------------------------------------------
    def run_ic(self) -> None:
        """Re-evaluate every model at the current state without advancing time."""
        self._fdm.run_ic()

    def settle_propulsion(self) -> None:
        """March the engine and propeller alone to their steady state (JSBSim's own loop)."""
        self._fdm.get_propulsion().get_steady_state()

    def set_trim_mode(self, on: bool) -> None:
        """While on, FCS actuators pass their input straight through (no lag, no rate limit)."""
        self._fdm.set_trim_status(bool(on))

    def step(self, n: int = 1) -> None:
        """Advance n JSBSim steps; a failed step or a non-finite state is an error."""
        run = self._fdm.run
        for _ in range(n):
            if not run():
                raise SimulationDiverged(f"JSBSim stopped at t = {self.time_s:.2f} s")
        check = self._check_nodes
        if check is None:  # cached nodes: the check is two C calls, not two lookups by name
            check = self._check_nodes = (self._node("position/h-sl-ft").get_double_value,
                                         self._node("velocities/vtrue-fps").get_double_value)
        if not (isfinite(check[0]()) and isfinite(check[1]())):
            raise SimulationDiverged(f"non-finite state at t = {self.time_s:.2f} s")

    @property
    def time_s(self) -> float:
        """Simulated time."""
        return self.get("simulation/sim-time-sec")

    # ----- state --------------------------------------------------------------------
    def state(self) -> AircraftState:
        """Snapshot of the state in SI."""
        nodes = self._state_nodes
        if nodes is None:  # cached property nodes: a read is a C call, not a lookup by name
            nodes = self._state_nodes = (
                tuple(self._node(p) for p in _STATE_PROPERTIES.values()),
                tuple(self._node(f"propulsion/tank[{i}]/contents-lbs")
                      for i in range(self._tank_count)))
        (t, lat, lon, alt_ft, vt, vn, ve, vd, phi, theta, psi, alpha, beta, p, q, r, fuel_lb,
         weight_lb, flow_pps, throttle, rpm, thrust_lbf) = [n.get_double_value() for n in nodes[0]]
        return AircraftState(
            time_s=t, lat_rad=lat, lon_rad=lon, alt_m=alt_ft * M_PER_FT, tas_mps=vt * M_PER_FT,
            v_north_mps=vn * M_PER_FT, v_east_mps=ve * M_PER_FT, v_down_mps=vd * M_PER_FT,
            roll_rad=phi, pitch_rad=theta, heading_rad=psi, alpha_rad=alpha, beta_rad=beta,
            p_rad_s=p, q_rad_s=q, r_rad_s=r, fuel_kg=fuel_lb * KG_PER_LB,
            mass_kg=weight_lb * KG_PER_LB, fuel_flow_kg_s=flow_pps * KG_PER_LB,
            throttle=throttle, engine_rpm=rpm, thrust_n=thrust_lbf * N_PER_LBF,
            tank_fuel_kg=tuple(n.get_double_value() * KG_PER_LB for n in nodes[1]))

    def logged_state(self) -> tuple[float, float, float, float, float, float, float, float]:
        """What the state log adds to guidance's view, in SI: heading, roll and pitch (rad),
        vertical speed (m/s, up), fuel (kg), fuel flow (kg/s), throttle (0-1) and rpm. The
        logging rate's read: eight cached nodes, no snapshot built."""
        reads = self._logged_nodes
        if reads is None:  # bound reads of cached nodes: each one C call
            reads = self._logged_nodes = tuple(self._node(p).get_double_value for p in (
                "attitude/psi-rad", "attitude/phi-rad", "attitude/theta-rad",
                "velocities/v-down-fps", "propulsion/total-fuel-lbs",
                "propulsion/engine[0]/fuel-flow-rate-pps", "fcs/throttle-pos-norm[0]",
                "propulsion/engine[0]/engine-rpm"))
        psi, phi, theta, vd, fuel, flow, throttle, rpm = reads
        return (psi(), phi(), theta(), -vd() * M_PER_FT, fuel() * KG_PER_LB, flow() * KG_PER_LB,
                throttle(), rpm())

    @property
    def mass_kg(self) -> float:
        """Total mass including fuel and payload."""
        return self.get("inertia/weight-lbs") * KG_PER_LB

    @property
    def fuel_kg(self) -> float:
        """Fuel on board, all tanks."""
        return self.get("propulsion/total-fuel-lbs") * KG_PER_LB

    # ----- environment and failures -------------------------------------------------
    def set_wind_ned(self, north_mps: float, east_mps: float, down_mps: float = 0.0) -> None:
        """Steady wind vector (the air mass velocity) in the local NED frame."""
        self.set("atmosphere/wind-north-fps", north_mps / M_PER_FT)
        self.set("atmosphere/wind-east-fps", east_mps / M_PER_FT)
        self.set("atmosphere/wind-down-fps", down_mps / M_PER_FT)

    def set_turbulence(self, *, severity: int, wind_20ft_mps: float, seed: int) -> None:
        """MIL-F-8785C / MIL-HDBK-1797 turbulence, seeded: severity is JSBSim's milspec index 0..7,
        the spec's probability-of-exceedance curve (0 off, 3 light, 4 moderate, 6 severe)."""
        if not 0 <= severity <= 7:
            raise InitialConditionError(f"turbulence severity {severity} outside 0..7")
        if not 0 <= seed < 2**31 - 1:
            raise InitialConditionError(f"turbulence seed {seed} outside 0..2^31-2")
        # JSBSim seeds C's rand(), for which seeds 0 and 1 are the same sequence (glibc treats
        # srand(0) as srand(1)): shift by one so that every seed of ours is distinct.
        self.set("simulation/randomseed", int(seed) + 1)
        self.set("atmosphere/randomseed", int(seed) + 1)
        self.set("atmosphere/turb-type", 3 if severity > 0 else 0)
        self.set("atmosphere/turbulence/milspec/severity", severity)
        self.set("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps",
                 wind_20ft_mps / M_PER_FT)

    def set_fuel_leak(self, *, tank: int, rate_kg_s: float) -> None:
        """Fuel leaving `tank` overboard at `rate_kg_s` (0 stops the leak)."""
        if not 0 <= tank < self.tank_count:
            raise InitialConditionError(f"tank {tank} outside 0..{self.tank_count - 1}")
        if rate_kg_s < 0:
            raise InitialConditionError(f"leak rate must be >= 0 kg/s, got {rate_kg_s}")
        self.set(f"propulsion/tank[{tank}]/external-flow-rate-pps", -rate_kg_s / KG_PER_LB)

    def set_power_fraction(self, fraction: float) -> None:
        """Partial power loss: scale the engine's volumetric efficiency (1 = healthy)."""
        if not 0.0 <= fraction <= 1.0:
            raise InitialConditionError(f"power fraction {fraction} outside 0..1")
        if not hasattr(self, "_ve_nominal"):
            self._ve_nominal = self.get("propulsion/engine[0]/volumetric-efficiency")
        self.set("propulsion/engine[0]/volumetric-efficiency", self._ve_nominal * fraction)

    def stop_engine(self) -> None:
        """Engine stop: magnetos off and fuel cut off (mixture 0 through the FCS schedule);
        set-running=0 does not stop a JSBSim piston engine, and a windmilling engine with its
        mixture on would keep passing fuel."""
        self.set("propulsion/magneto_cmd", 0)
        self.set("ap/equivalence-ratio", 0.0)

    # ----- autopilot ----------------------------------------------------------------
    def set_autopilot(
        self,
        *,
        altitude_m: float | None = None,
        tas_mps: float | None = None,
        roll_rad: float | None = None,
        heading_rad: float | None = None,
        vs_mps: float | None = None,
        climb_rate_max_mps: float | None = None,
        descent_rate_max_mps: float | None = None,
        bank_limit_rad: float | None = None,
    ) -> None:
        """Set-points of the inner loops in SI; None leaves a set-point unchanged.

        An altitude engages altitude hold, a vertical speed engages vertical-speed hold, a
        heading engages heading hold, a roll angle engages roll hold."""
        if altitude_m is not None:
            self.set("ap/altitude-setpoint-m", altitude_m)
            self.set("ap/altitude-hold", 1)
        if vs_mps is not None:
            self.set("ap/vs-setpoint-mps", vs_mps)
            self.set("ap/altitude-hold", 0)
        if tas_mps is not None:
            self.set("ap/tas-setpoint-mps", tas_mps)
        if heading_rad is not None:
            self.set("ap/heading-setpoint-rad", heading_rad)
            self.set("ap/heading-hold", 1)
        if roll_rad is not None:
            self.set("ap/roll-setpoint-rad", roll_rad)
            self.set("ap/heading-hold", 0)
        if climb_rate_max_mps is not None:
            self.set("ap/climb-rate-max-mps", climb_rate_max_mps)
        if descent_rate_max_mps is not None:
            self.set("ap/descent-rate-max-mps", descent_rate_max_mps)
        if bank_limit_rad is not None:
            self.set("ap/bank-limit-rad", bank_limit_rad)

    def engage_autopilot(self, *, alpha_rad: float, elevator_norm: float, throttle: float) -> None:
        """Engage every loop with the trim biases so that engagement causes no transient."""
        self.set("ap/pitch-trim-rad", alpha_rad)
        self.set("ap/elevator-trim-norm", elevator_norm)
        self.set("ap/throttle-trim-norm", throttle)
        for mode in ("ap/roll-engaged", "ap/pitch-engaged", "ap/airspeed-hold", "ap/yaw-damper"):
            self.set(mode, 1)
