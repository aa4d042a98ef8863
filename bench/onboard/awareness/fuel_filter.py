"""Kalman filter on x = [fuel_kg, leak_kg_s]: the flowmeter drives the fuel down, the gauge
corrects it, and what the gauge loses beyond the flowmeter becomes the leak estimate.

    fuel[k+1] = fuel[k] - (flow_meas[k] + leak[k]) dt      leak[k+1] = leak[k] + w_leak
    gauge[k]  = fuel[k] + v

Process noise: the flowmeter's white noise integrated over dt, and a random walk of the leak
of density q (kg^2/s^3), discretised exactly for a constant-rate model (Q = q [dt^3/3, -dt^2/2;
-dt^2/2, dt]). Measurement variance: the gauge's white noise plus its correlated slosh
inflated by (1 + rho) / (1 - rho).

The gauge's offset is not observable by this state, and would pull the fuel estimate with it:
the gauge is tared instead against the loaded fuel (known at take-off) over its first
`tare_s` seconds, during which the filter runs on the flowmeter alone."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from filterpy.common import inv_diagonal
from filterpy.kalman import KalmanFilter
from filterpy.kalman import predict as kalman_predict

from bench.onboard.awareness.settings import FuelFilterSettings, SensorSpecs


@dataclass(frozen=True)
class FuelEstimate:
    """Filter output: fuel and leak with their standard deviations, and the last gauge
    innovation (kg, and normalised by the filter's predicted sigma)."""

    fuel_kg: float
    fuel_std_kg: float
    leak_kg_s: float
    leak_std_kg_s: float
    innovation_z: float
    innovation_kg: float


def gauge_variance_kg2(specs: SensorSpecs, dt_s: float = 1.0) -> float:
    """Variance the filter assigns to one gauge reading, kg^2 (see module docstring)."""
    rho = math.exp(-dt_s / specs.gauge_slosh_tau_s)
    return specs.gauge_white_sigma_kg ** 2 + specs.gauge_slosh_sigma_kg ** 2 * (1 + rho) / (1 - rho)


class FuelFilter:
    """filterpy `KalmanFilter` with state [fuel_kg, leak_kg_s], started at `fuel_kg0` with no
    leak. The step's matrices (F, B, Q, u) are kept and filled in place, and the 1x1
    innovation covariance is inverted by filterpy's `inv_diagonal` (exact for 1x1, the same
    1/S as `np.linalg.inv`): the filter's arithmetic is filterpy's, unchanged, without
    building arrays per step. The prediction is filterpy's `predict` function (the method's
    arithmetic without its copies of the prior, which nothing reads); the update is the
    method's, given H and a scalar z (so that z is neither reshaped nor deep-copied)."""

    def __init__(self, fuel_kg0: float, *, specs: SensorSpecs, settings: FuelFilterSettings):
        self.specs, self.settings = specs, settings
        kf = KalmanFilter(dim_x=2, dim_z=1, dim_u=1)
        kf.x = np.array([[float(fuel_kg0)], [0.0]])
        kf.P = np.diag([settings.fuel0_sigma_kg ** 2, settings.leak0_sigma_kg_s ** 2])
        kf.H = np.array([[1.0, 0.0]])
        self._h = kf.H
        kf.R = np.array([[gauge_variance_kg2(specs)]])
        kf.inv = inv_diagonal
        self._kf = kf
        self._f = np.array([[1.0, 0.0], [0.0, 1.0]])
        self._b = np.zeros((2, 1))
        self._q = np.zeros((2, 2))
        self._u = np.zeros((1, 1))
        self.fuel_kg0 = float(fuel_kg0)
        self._last_t: float | None = None
        self._t0: float | None = None
        self._z = 0.0
        self._y = 0.0
        self._tare_sum, self._tare_n = 0.0, 0
        self.tare_kg: float | None = None  # gauge reading minus fuel, once tared

    def step(self, time_s: float, flow_meas_kg_s: float, gauge_kg: float) -> FuelEstimate:
        """Predict from the last step to `time_s` with the flowmeter, then correct with the
        gauge. The first call only corrects."""
        kf, q = self._kf, self.settings.leak_rw_kg2_s3
        if self._last_t is not None:
            dt = max(time_s - self._last_t, 0.0)
            flow_var = (self.specs.flow_white_frac * flow_meas_kg_s * dt) ** 2
            qm, cross = self._q, -q * dt ** 2 / 2
            qm[0, 0], qm[1, 1] = q * dt ** 3 / 3 + flow_var, q * dt
            qm[0, 1] = qm[1, 0] = cross
            self._u[0, 0] = flow_meas_kg_s
            self._b[0, 0] = -dt
            self._f[0, 1] = -dt
            # filterpy's function of KalmanFilter.predict's arithmetic (alpha 1), without the
            # prior copies nothing reads
            kf.x, kf.P = kalman_predict(kf.x, kf.P, F=self._f, Q=qm, u=self._u, B=self._b)
        self._last_t = time_s
        if self._t0 is None:
            self._t0 = time_s
        if self.tare_kg is None:
            self._tare_sum += gauge_kg - float(kf.x[0, 0])
            self._tare_n += 1
            if time_s - self._t0 >= self.settings.tare_s:
                self.tare_kg = self._tare_sum / self._tare_n
            return self.estimate()
        # z a scalar (filterpy's dim_z = 1 case) and H given, so that z is neither reshaped
        # nor deep-copied as an array: y = z - Hx is the same subtraction, of shape (1, 1)
        kf.update(gauge_kg - self.tare_kg, H=self._h)
        self._y = float(kf.y[0, 0])
        self._z = self._y / math.sqrt(kf.S[0, 0])
        return self.estimate()

    def reset_leak(self, leak_kg_s: float, leak_std_kg_s: float) -> None:
        """Replace the leak state (and its variance, uncorrelated with the fuel) by an outside
        estimate: after the leak alarm, the tracker's (`leak_tracker`)."""
        kf = self._kf
        kf.x[1, 0] = float(leak_kg_s)
        kf.P[1, 1] = float(leak_std_kg_s) ** 2
        kf.P[0, 1] = kf.P[1, 0] = 0.0

    def reset_fuel(self, fuel_kg: float, fuel_std_kg: float) -> None:
        """Replace the fuel state (tared gauge units, the filter's own) and its variance: at the
        leak alarm, from the tracker's fit (the lagging leak state has let it drift)."""
        kf = self._kf
        kf.x[0, 0] = float(fuel_kg)
        kf.P[0, 0] = float(fuel_std_kg) ** 2
        kf.P[0, 1] = kf.P[1, 0] = 0.0

    def shift_tare(self, error_kg: float) -> None:
        """A part of the gauge reading found to be no fuel (kg: an empty tank's probe): the
        tare takes it, and the fuel state, in tared units, loses it."""
        if self.tare_kg is not None:
            self.tare_kg += float(error_kg)
            self._kf.x[0, 0] -= float(error_kg)

    @property
    def gauge_variance_kg2(self) -> float:
        """Variance the filter assigns to one gauge reading (kg^2)."""
        return float(self._kf.R[0, 0])

    def estimate(self) -> FuelEstimate:
        """Current state and sigmas; the fuel sigma adds what the filter cannot see: the
        gauge's scale-factor error on the fuel burned since the tare, and the tare's error."""
        x, p = self._kf.x, self._kf.P
        unseen = 0.0
        if self.tare_kg is not None:
            unseen = ((self.specs.gauge_scale_sigma * (self.fuel_kg0 - x[0, 0])) ** 2
                      + self._kf.R[0, 0] / self._tare_n)
        return FuelEstimate(fuel_kg=float(x[0, 0]),
                            fuel_std_kg=math.sqrt(max(p[0, 0] + unseen, 0.0)),
                            leak_kg_s=float(x[1, 0]),
                            leak_std_kg_s=math.sqrt(max(p[1, 1], 0.0)), innovation_z=self._z,
                            innovation_kg=self._y)
