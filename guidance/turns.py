"""Fly-by turns in a steady wind, and the wind a timed flight plan implies.

A coordinated turn at constant bank is a circle in the air mass; over the ground it is that
circle drifting with the wind (a trochoid). With the heading swept at the rate
omega = g tan(phi) / V from the crab angle of the inbound leg to that of the outbound leg, the
ground displacement over the turn is the air-mass arc plus the drift w T, T = dpsi / omega.
The turn must start the distance `lead` before the waypoint that puts the end of this path on
the outbound leg: lead = (u_out x d) / (u_out x u_in), d the ground displacement (planar ENU,
courses from true north, clockwise). In calm air this is the fillet's R tan(dchi / 2); in a
tailwind turn the ground radius is larger and the lead longer.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from guidance.lateral import G0_MPS2, turn_lead_m
from guidance.settings import MAX_FILLET_RAD, MAX_IMPLIED_WIND_TAS_FRAC, STRAIGHT_THROUGH_RAD


@dataclass(frozen=True)
class FlyByTurn:
    """Ground geometry of one fly-by turn (m, s)."""

    lead_m: float  # along the inbound leg, before the waypoint, where the turn starts
    half_arc_m: float  # ground path from the turn start to the closest approach to the waypoint
    arc_m: float  # ground path of the whole turn
    duration_s: float


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _unit(course_rad: float) -> np.ndarray:
    return np.array([math.sin(course_rad), math.cos(course_rad)])


def crab_heading_rad(course_rad: float, tas_mps: float, wind_en_mps: Sequence[float]) -> float:
    """Air heading (rad from north) whose ground track is `course_rad` in the wind (east, north
    air-mass velocity, m/s); the wind must be slower than the TAS."""
    u = _unit(course_rad)
    n = np.array([u[1], -u[0]])  # right of the course
    w = np.asarray(wind_en_mps, float)
    w_cross = float(w @ n)
    if abs(w_cross) >= tas_mps:
        raise ValueError(f"cross wind {w_cross:.1f} m/s not below TAS {tas_mps:.1f} m/s")
    air = math.sqrt(tas_mps**2 - w_cross**2) * u - w_cross * n
    return math.atan2(air[0], air[1])


def fly_by_turn(tas_mps: float, course_in_rad: float, course_out_rad: float,
                wind_en_mps: Sequence[float], bank_rad: float, *, samples: int = 180) -> FlyByTurn:
    """Turn from `course_in_rad` to `course_out_rad` at `bank_rad` and `tas_mps` in a steady
    wind; the path length to the closest approach comes from `samples` points of the trochoid."""
    dchi = math.atan2(math.sin(course_out_rad - course_in_rad),
                      math.cos(course_out_rad - course_in_rad))
    w = np.asarray(wind_en_mps, float)
    if abs(dchi) < STRAIGHT_THROUGH_RAD:
        return FlyByTurn(0.0, 0.0, 0.0, 0.0)
    if abs(dchi) > MAX_FILLET_RAD:  # near reversal the tangent construction degenerates
        gs_max = tas_mps + float(np.hypot(*w))
        lead = turn_lead_m(gs_max, dchi, bank_rad)
        arc = gs_max**2 / (G0_MPS2 * math.tan(bank_rad)) * abs(dchi)
        return FlyByTurn(lead, arc / 2, arc, arc / gs_max)
    sign = math.copysign(1.0, dchi)
    psi1 = crab_heading_rad(course_in_rad, tas_mps, w)
    psi2 = crab_heading_rad(course_out_rad, tas_mps, w)
    dpsi = sign * math.atan2(math.sin(psi2 - psi1), math.cos(psi2 - psi1))
    dpsi = max(dpsi, 0.0) if dpsi > -math.pi / 2 else dpsi + 2 * math.pi
    omega = G0_MPS2 * math.tan(bank_rad) / tas_mps
    duration = dpsi / omega
    t = np.linspace(0.0, duration, samples + 1)
    psi = psi1 + sign * omega * t
    radius = tas_mps / omega
    # ground path relative to the turn start: the air-mass arc plus the drift
    east = sign * radius * (math.cos(psi1) - np.cos(psi)) + w[0] * t
    north = sign * radius * (np.sin(psi) - math.sin(psi1)) + w[1] * t
    u_in, u_out = _unit(course_in_rad), _unit(course_out_rad)
    disp = np.array([east[-1], north[-1]])
    lead = max(_cross(u_out, disp) / _cross(u_out, u_in), 0.0)
    # distance to the waypoint (at +lead along u_in from the start) along the path
    dist = np.hypot(east - lead * u_in[0], north - lead * u_in[1])
    seg = np.hypot(np.diff(east), np.diff(north))
    path = np.concatenate([[0.0], np.cumsum(seg)])
    closest = int(np.argmin(dist))
    return FlyByTurn(lead, float(path[closest]), float(path[-1]), duration)


def plan_wind_en_mps(courses_rad: Sequence[float], ground_speeds_mps: Sequence[float],
                     tas_mps: Sequence[float], *, tol_mps: float = 0.5) -> tuple[float, float]:
    """The steady wind (east, north, m/s) that makes every leg's ground speed on its course
    the wind triangle of its TAS: |gs u - w| = tas, linear in (w, |w|^2) by least squares.
    Calm (0, 0) when fewer than three legs, courses too alike to tell, or a residual above
    `tol_mps` (the times were not made from one wind)."""
    if len(courses_rad) < 3:
        return (0.0, 0.0)
    g = np.array([gs * _unit(c) for c, gs in zip(courses_rad, ground_speeds_mps, strict=True)])
    v = np.asarray(tas_mps, float)
    # |g|^2 - 2 g.w + |w|^2 = tas^2  ->  [-2 g_e, -2 g_n, 1] (w_e, w_n, c) = tas^2 - |g|^2
    a = np.column_stack([-2.0 * g[:, 0], -2.0 * g[:, 1], np.ones(len(g))])
    b = v**2 - np.sum(g * g, axis=1)
    if np.linalg.matrix_rank(a, tol=1e-6 * float(np.abs(a).max())) < 3:
        return (0.0, 0.0)
    sol = np.linalg.lstsq(a, b, rcond=None)[0]
    w = sol[:2]
    residual = np.abs(np.hypot(*(g - w).T) - v)
    too_strong = float(np.hypot(*w)) >= MAX_IMPLIED_WIND_TAS_FRAC * float(v.min())
    if float(residual.max()) > tol_mps or too_strong:
        return (0.0, 0.0)
    return (float(w[0]), float(w[1]))
