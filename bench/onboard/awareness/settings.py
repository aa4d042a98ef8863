"""Sensor specifications, filter tunings and alarm thresholds, with why they are what they
are. Sensor figures are stated assumptions in the range of public data sheets; thresholds
were chosen from the Monte Carlo of `bench.benchmarks.awareness_mc` (see README)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, kw_only=True)
class SensorSpecs:
    """Noise (white, per 1 Hz sample) and per-flight bias (drawn once, Gaussian sigma).

    Fuel gauge: capacitive probes are specified at about 1-2 % of full scale; full scale here
    is 300 kg, so a 1 % (3 kg) offset sigma and a 1 % scale-factor sigma, plus fuel slosh as a
    first-order Gauss-Markov noise (1 kg, 20 s correlation: an assumption) and 0.3 kg white
    read-out noise. Flowmeter: turbine flowmeters are specified at about +-1 % of reading:
    0.5 % scale-factor sigma (2 sigma = 1 %) and 1 % white noise. Air data: 0.5 m/s TAS offset,
    0.3 m/s noise; GNSS ground speed 0.1 m/s; vertical speed 0.2 m/s; baro altitude 10 m offset,
    1 m noise; rpm 0.5 %. Climb through the air mass (TAS x sin of the air-path angle, from the
    angle-of-attack vane and the AHRS): 0.3 m/s noise (a vane to about 0.3 deg at 55 m/s).
    The throttle is the autopilot's own command: exact.

    The `gauge_*` figures are those of the total. When the truth gives the tanks' contents, each
    tank has its own probe (a MALE fuel system gauges every tank) and the total is their sum, as
    a fuel-quantity system computes it: per probe (150 kg full scale) an offset sigma of 2.12 kg
    (1.4 % of its full scale), a 1 % scale sigma, slosh 0.71 kg (20 s) and 0.21 kg white, all
    independent between tanks: with the model's two tanks the sum has the total's 3 kg offset,
    1 kg slosh and 0.3 kg white noise that every leak threshold was tuned on (its scale error,
    independent per tank, is 0.71 % at equal contents: less than the 1 % the filter assumes).
    A dry tank's probe keeps its slosh and read-out noise (conservative: a real empty tank does
    not slosh)."""

    gauge_full_scale_kg: float = 300.0
    gauge_offset_sigma_kg: float = 3.0
    gauge_scale_sigma: float = 0.01
    gauge_slosh_sigma_kg: float = 1.0
    gauge_slosh_tau_s: float = 20.0
    gauge_white_sigma_kg: float = 0.3
    flow_scale_sigma: float = 0.005
    flow_white_frac: float = 0.01
    tas_offset_sigma_mps: float = 0.5
    tas_white_sigma_mps: float = 0.3
    gs_white_sigma_mps: float = 0.1
    vs_white_sigma_mps: float = 0.2
    alt_offset_sigma_m: float = 10.0
    alt_white_sigma_m: float = 1.0
    rpm_white_frac: float = 0.005
    air_vs_white_sigma_mps: float = 0.3
    tank_full_scale_kg: float = 150.0
    tank_gauge_offset_sigma_kg: float = 2.12
    tank_gauge_scale_sigma: float = 0.01
    tank_gauge_slosh_sigma_kg: float = 0.71
    tank_gauge_white_sigma_kg: float = 0.21


@dataclass(frozen=True, kw_only=True)
class FuelFilterSettings:
    """Kalman filter on [fuel_kg, leak_kg_s]. The gauge variance given to the filter is the
    white part plus the slosh part inflated by (1 + rho) / (1 - rho), the variance factor of a
    long average of first-order correlated noise, so that the filter's sigma is honest on the
    time scales of a leak. `leak_rw_kg_s2` (random-walk density of the leak, kg^2/s^3) sets the
    filter's memory: smaller means a smaller sigma but a slower response to a new leak. The fuel
loaded is known to `fuel0_sigma_kg`; the gauge is tared against it over `tare_s`."""

    leak_rw_kg2_s3: float = 3e-11
    fuel0_sigma_kg: float = 0.5
    leak0_sigma_kg_s: float = 0.5 / 3600.0
    tare_s: float = 300.0


@dataclass(frozen=True, kw_only=True)
class PowerSettings:
    """Thrust-deficit estimate: the measured throttle against what a healthy engine needs for
    the measured airspeed and climb (energy rate: vs + V dV/dt / g), smoothed over `tau_s`.
    Judged only while the healthy power at the measured throttle is at least `min_power_frac`
    of maximum continuous power: in idle descents the ratio of two small powers is noise
    (deficits of 0.3 were seen in healthy 2.5 m/s descents)."""

    tau_s: float = 10.0
    tas_rate_tau_s: float = 5.0
    min_power_frac: float = 0.3


@dataclass(frozen=True, kw_only=True)
class Thresholds:
    """Alarm logic. Fuel leak: estimated leak above both `leak_floor_kg_s` and `leak_k_sigma`
    sigmas for `leak_steps` consecutive 1 Hz steps. Power loss: smoothed deficit above
    `deficit_frac` for `deficit_steps` steps (steps that cannot be judged reset the run).
    Engine stop: flowmeter below `stop_flow_kg_s` for `stop_steps` steps: a stopped engine
    reads 0 (mixture cut), a healthy one at idle 1.35 kg/h (measured, 3,000 m, throttle 0.02
    while decelerating 56 -> 42 m/s; a relative test against the table raised a false stop
    there)."""

    leak_floor_kg_s: float = 1.0 / 3600.0
    leak_k_sigma: float = 2.0
    leak_steps: int = 60
    deficit_frac: float = 0.15
    deficit_steps: int = 60
    stop_flow_kg_s: float = 0.5 / 3600.0
    stop_steps: int = 3


@dataclass(frozen=True, kw_only=True)
class LeakFitSettings:
    """The leak after its alarm (`leak_tracker`, README "The leak after its alarm"). At the
    alarm the onset is looked for over the last `window_s` of the gauge residual (one hour, as
    the README's figures were measured), on a `step_s` grid with at least `min_after_s` of data
    on each side; that hour and everything after it is fitted until landing. Every `refresh_s`
    after the alarm the places of the last knot within `knot_move_s` (1,800 s) of its
    likeliest are weighted, and a new knot is looked for at least `min_segment_s` after it
    (within the last `window_s`): accepted when its coefficient is over `change_z` (4.5)
    sigmas at `change_refreshes` (3) refreshes in a row: no constant leak, synthetic or flown,
    grew one, and a 40 kg/h leak that stops is seen 240-500 s after (README). `dt_s` is the
    update period assumed at the first step (the monitor runs at 1 Hz), `min_dt_s` the floor
    of a step (two updates at one sim time must not divide by zero)."""

    window_s: float = 3600.0
    min_after_s: float = 60.0
    step_s: float = 10.0
    refresh_s: float = 10.0
    knot_move_s: float = 1800.0
    min_segment_s: float = 300.0
    change_z: float = 4.5
    change_refreshes: int = 3
    dt_s: float = 1.0
    min_dt_s: float = 1e-3


@dataclass(frozen=True, kw_only=True)
class TankSettings:
    """The leaking tank (`tanks`, README "The leaking tank"). Located once its residual falls
    faster than every other tank's by `locate_z` (3) sigmas of the difference, over at least
    `min_samples` (120) samples since the onset; the engine's flow for the time to empty is the
    flowmeter smoothed over `flow_tau_s` (300 s: several racetrack legs' worth of noise, short
    against the 1-h drain of a 40 kg/h leak). Once the fuel estimate reaches the predicted
    fuel at which the tank is empty, the leak is taken as stopped; if the tracker has seen no
    change within `stop_confirm_s` (900 s: it saw 40 kg/h leaks stop 240-500 s after), the
    stop is withdrawn and the leak is the tracker's again."""

    locate_z: float = 3.0
    min_samples: int = 120
    flow_tau_s: float = 300.0
    stop_confirm_s: float = 900.0


@dataclass(frozen=True, kw_only=True)
class EstimateBandSettings:
    """When a refined estimate asks for a replan (`estimate_band`, README "Estimates after the
    alarm"). Leak: the plan's figure outside the estimate's `leak_k_sigma` interval (2: the
    interval the Monte Carlo found to hold the true leak in >= 90 % of flights), more than
    `leak_rel` (5 %: in `replan_failure` the leak is half the fuel burnt, so 5 % of it is 2.5 %
    of the mission's fuel) away from it, and `fuel_abs_kg` of fuel over the plan's remaining time
    (0.5 kg: a third of the 1.5 % mission-fuel tolerance on a 100 kg mission). Maximum-TAS
    factor: `max_tas_abs` (0.05, 2.5 m/s at 50 m/s: twice the max-TAS estimate's rms error,
    ~1-1.3 m/s (README); the factor also reads 0.015 lower at 1,500 m than at 3,000 m for the
    same loss, and up to 0.05 higher for < 60 s as a descent begins). Fuel-flow factor:
    `flow_factor_abs` (0.02), applied only beyond `flow_factor_dead_band` (0.02: the
    flowmeter's scale, 2 sigma 1 %, and the table's error, ~1 %). Held `confirm_steps` 1 Hz
    steps in a row (60 s, as every alarm: longer than the 10-s smoothing of the deficit, its
    transients and the tracker's 10-s refresh), at least `min_interval_s` (600 s) after the
    alarm or the last replan's take-over: the leak's sigma falls as T^-1.5, so requests
    further apart revise the figure by a similar factor each time."""

    leak_k_sigma: float = 2.0
    leak_rel: float = 0.05
    fuel_abs_kg: float = 0.5
    max_tas_abs: float = 0.05
    flow_factor_abs: float = 0.02
    flow_factor_dead_band: float = 0.02
    confirm_steps: int = 60
    min_interval_s: float = 600.0


@dataclass(frozen=True, kw_only=True)
class AwarenessSettings:
    """Everything `Awareness` is tuned by."""

    sensors: SensorSpecs = field(default_factory=SensorSpecs)
    fuel_filter: FuelFilterSettings = field(default_factory=FuelFilterSettings)
    power: PowerSettings = field(default_factory=PowerSettings)
    thresholds: Thresholds = field(default_factory=Thresholds)
    leak_fit: LeakFitSettings = field(default_factory=LeakFitSettings)
    band: EstimateBandSettings = field(default_factory=EstimateBandSettings)
    tanks: TankSettings = field(default_factory=TankSettings)
