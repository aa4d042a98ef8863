"""Interpolation of trimmed values in payload, at one mass, across the elevator-drag kink.

At fixed airspeed, altitude, mass and climb rate a trimmed quantity (fuel flow, throttle, shaft
power, full-throttle climb rate) changes smoothly with the centre of gravity, hence with the
payload, except for the elevator's drag (0.03 |elevator| in the model): where the trimmed
elevator crosses zero the quantity has a kink, a V in payload. Linear interpolation between
payloads 100 kg apart misses that V by up to 2 % of the fuel flow. So a quantity y is written

    y = s + c |e|

with e the trimmed elevator, which is linear in the centre of gravity and interpolated linearly;
c is fitted per grid cell by least squares over the calibrated payloads (y ~ a + b P + c |e|),
and the rest s = y - c |e| is interpolated linearly. At a calibrated payload this gives the
calibrated value; between two payloads whose elevators have the same sign it is plain linear
interpolation (|e| is linear there), so c only acts across a sign change. Measured before
choosing the calibrated payloads: with trims every 25 kg of payload at 0, 3,000 and 6,000 m (all
table airspeeds and masses, climb rates -2.5, 0, +2.5 m/s, loadings a flight can have) and
payloads 0/100/200/300/400 kg as nodes, the fuel-flow error of this interpolation at the other
payloads is 0.04 % RMS and 0.09 % at the 99th percentile (linear interpolation: 0.27 % RMS, 2.2 %
at worst).
"""

from __future__ import annotations

import numpy as np

PAYLOAD_SCALE_KG = 100.0  # scales the payload column of the fit


def bracket(payloads_kg: np.ndarray, payload_kg: float) -> tuple[int, float]:
    """Index i and weight w with payload = (1 - w) payloads[i] + w payloads[i + 1]; payloads
    sorted ascending; ValueError outside their range."""
    lo, hi = float(payloads_kg[0]), float(payloads_kg[-1])
    if not lo <= payload_kg <= hi:
        raise ValueError(f"payload {payload_kg:g} kg outside the calibrated {lo:g}..{hi:g} kg")
    i = min(int(np.searchsorted(payloads_kg, payload_kg, side="right")) - 1,
            len(payloads_kg) - 2)
    return i, (payload_kg - payloads_kg[i]) / (payloads_kg[i + 1] - payloads_kg[i])


def interpolate(payload_kg: float, payloads_kg: np.ndarray, values: np.ndarray,
                elevator: np.ndarray | None = None) -> np.ndarray:
    """`values` (shape (K, ...), one row per calibrated payload `payloads_kg`, ascending) at
    `payload_kg`, NaN where either neighbour is NaN. With `elevator` (same shape: the trimmed
    elevator of each value) across its sign changes as the module says; without it, linear."""
    i, w = bracket(payloads_kg, payload_kg)
    if w == 0.0:
        return values[i].copy()
    if w == 1.0:
        return values[i + 1].copy()
    y0, y1 = values[i], values[i + 1]
    linear = (1 - w) * y0 + w * y1
    if elevator is None:
        return linear
    e0, e1 = elevator[i], elevator[i + 1]
    kink = (e0 * e1 < 0) & np.isfinite(linear)
    if not kink.any():
        return linear
    c = _fit_kink(payload_kg, payloads_kg, values[:, kink], elevator[:, kink])
    e = (1 - w) * e0[kink] + w * e1[kink]
    out = linear.copy()
    out[kink] = ((1 - w) * (y0[kink] - c * np.abs(e0[kink]))
                 + w * (y1[kink] - c * np.abs(e1[kink])) + c * np.abs(e))
    return out


def _fit_kink(payload_kg: float, payloads_kg: np.ndarray, y: np.ndarray,
              e: np.ndarray) -> np.ndarray:
    """Least-squares c of y ~ a + b P + c |e| per column of y (K, N) over its finite rows; 0
    where fewer than three rows are finite."""
    valid = np.isfinite(y) & np.isfinite(e)
    p = np.broadcast_to(((payloads_kg - payload_kg) / PAYLOAD_SCALE_KG)[:, None], y.shape)
    a = np.stack([np.ones_like(y), p, np.abs(e)], axis=-1)  # (K, N, 3)
    a = np.where(valid[..., None], a, 0.0)
    yv = np.where(valid, y, 0.0)
    normal = np.einsum("kni,knj->nij", a, a)
    rhs = np.einsum("kni,kn->ni", a, yv)
    solution = np.einsum("nij,nj->ni", np.linalg.pinv(normal, rcond=1e-10), rhs)
    return np.where(valid.sum(axis=0) >= 3, solution[:, 2], 0.0)
