"""Simulated sensors: JSBSim truth plus per-flight biases and per-sample noise, drawn from one
seeded `numpy.random.Generator`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bench.onboard.awareness.settings import SensorSpecs
from bench.onboard.awareness.types import Truth


@dataclass(frozen=True)
class Measurement:
    """One 1 Hz sample of the sensors, SI (`fuel_flow_kg_s` is the engine's burn as the
    flowmeter reads it)."""

    time_s: float
    gauge_kg: float
    fuel_flow_kg_s: float
    tas_mps: float
    gs_mps: float
    vs_mps: float
    alt_m: float
    throttle: float
    rpm: float
    tank_gauge_kg: tuple[float, ...] = ()  # per-tank probes (their sum is `gauge_kg`)
    air_vs_mps: float = 0.0  # climb through the air mass: air data (TAS, angle of attack) + AHRS


class _TankProbes:
    """Per-tank capacitive probes (`SensorSpecs.tank_*`): each its own offset, scale and slosh,
    drawn from their own generator (spawned from the flight's, so that the other sensors'
    draws do not depend on the number of tanks)."""

    def __init__(self, specs: SensorSpecs, rng: np.random.Generator, n: int):
        s = specs
        self._rng = rng
        self.offset_kg = rng.normal(0.0, s.tank_gauge_offset_sigma_kg, size=n)
        self.scale = rng.normal(0.0, s.tank_gauge_scale_sigma, size=n)
        self._slosh_kg = rng.normal(0.0, s.tank_gauge_slosh_sigma_kg, size=n)

    def read(self, specs: SensorSpecs, contents_kg: tuple[float, ...], rho: float
             ) -> tuple[float, ...]:
        """One reading of every probe, kg, clipped to 0..full scale."""
        s, rng, n = specs, self._rng, len(contents_kg)
        self._slosh_kg = rho * self._slosh_kg + math.sqrt(1 - rho * rho) * rng.normal(
            0.0, s.tank_gauge_slosh_sigma_kg, size=n)
        g = (np.asarray(contents_kg) * (1.0 + self.scale) + self.offset_kg + self._slosh_kg
             + s.tank_gauge_white_sigma_kg * rng.normal(0.0, 1.0, size=n))
        return tuple(float(x) for x in np.clip(g, 0.0, s.tank_full_scale_kg))


class Sensors:
    """Biases drawn at construction; `measure` adds noise (the slosh state makes it a
    sequence: call it once per sample, in time order). A Truth with tank contents is gauged
    tank by tank (the first such Truth fixes the number of tanks)."""

    def __init__(self, specs: SensorSpecs, rng: np.random.Generator):
        self.specs = specs
        self._rng = rng
        s = specs
        self.gauge_offset_kg = float(rng.normal(0.0, s.gauge_offset_sigma_kg))
        self.gauge_scale = float(rng.normal(0.0, s.gauge_scale_sigma))
        self.flow_scale = float(rng.normal(0.0, s.flow_scale_sigma))
        self.tas_offset_mps = float(rng.normal(0.0, s.tas_offset_sigma_mps))
        self.alt_offset_m = float(rng.normal(0.0, s.alt_offset_sigma_m))
        self._slosh_kg = float(rng.normal(0.0, s.gauge_slosh_sigma_kg))
        self._last_t: float | None = None
        self._tank_rng = rng.spawn(1)[0]
        self._tanks: _TankProbes | None = None
        self._air_rng = rng.spawn(1)[0]  # its own stream: the other sensors' noise unchanged

    def measure(self, truth: Truth) -> Measurement:
        """Sensor readings for `truth`."""
        s, rng = self.specs, self._rng
        dt = 1.0 if self._last_t is None else max(truth.time_s - self._last_t, 0.0)
        self._last_t = truth.time_s
        rho = math.exp(-dt / s.gauge_slosh_tau_s)
        self._slosh_kg = rho * self._slosh_kg + math.sqrt(1 - rho * rho) * float(
            rng.normal(0.0, s.gauge_slosh_sigma_kg))
        w = rng.normal(0.0, 1.0, size=7)
        tanks: tuple[float, ...] = ()
        if truth.tank_fuel_kg:
            if self._tanks is None:
                self._tanks = _TankProbes(s, self._tank_rng, len(truth.tank_fuel_kg))
            tanks = self._tanks.read(s, truth.tank_fuel_kg,
                                     math.exp(-dt / s.gauge_slosh_tau_s))
            gauge = sum(tanks)
        else:
            gauge = (truth.fuel_kg * (1.0 + self.gauge_scale) + self.gauge_offset_kg
                     + self._slosh_kg + s.gauge_white_sigma_kg * w[0])
        flow = truth.fuel_flow_kg_s * (1.0 + self.flow_scale + s.flow_white_frac * w[1])
        return Measurement(
            time_s=truth.time_s,
            gauge_kg=min(max(gauge, 0.0), s.gauge_full_scale_kg),
            fuel_flow_kg_s=max(flow, 0.0),
            tas_mps=truth.tas_mps + self.tas_offset_mps + s.tas_white_sigma_mps * w[2],
            gs_mps=truth.gs_mps + s.gs_white_sigma_mps * w[3],
            vs_mps=truth.vs_mps + s.vs_white_sigma_mps * w[4],
            alt_m=truth.alt_m + self.alt_offset_m + s.alt_white_sigma_m * w[5],
            throttle=truth.throttle,
            rpm=truth.rpm * (1.0 + s.rpm_white_frac * w[6]), tank_gauge_kg=tanks,
            air_vs_mps=(truth.vs_mps if truth.air_vs_mps is None else truth.air_vs_mps)
            + s.air_vs_white_sigma_mps * float(self._air_rng.normal()))
