"""The leak's size once a leak alarm is raised: a change-point fit of the gauge residual.

The Kalman filter's leak state is tuned slow (a random walk of small density), which keeps
false alarms away but makes it lag a sudden leak badly: when its alarm fires on a 40 kg/h leak
it may still read a few kg/h. What the planner needs after the alarm is the leak's size, so
the residual r(t) = gauge(t) + ∫ flowmeter dt (constant while no fuel leaves but through the
engine) is fitted over the recent past by a hinge r = a − b·max(0, t − τ): for each candidate
onset τ a two-parameter least-squares fit, the onset with the least squared error wins, and b
is the leak rate. Its sigma is the least-squares formula with the gauge noise inflated by its
correlation (the filter's own factor), doubled for the onset being estimated too: on synthetic
step leaks of 10-100 kg/h with the sensors' slosh the formula alone was over-confident by a
factor 1.4-2.1 (rms of the normalised error; tests/bench/test_awareness_leak_fit.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ONSET_SIGMA_FACTOR = 2.0  # measured, see the module docstring


@dataclass(frozen=True)
class LeakFit:
    """Leak rate (kg/s) and its sigma, and the onset (s, same clock as the samples)."""

    leak_kg_s: float
    leak_std_kg_s: float
    onset_s: float


def fit_leak(time_s: np.ndarray, residual_kg: np.ndarray, *, noise_var_kg2: float,
             min_after_s: float = 60.0, step_s: float = 10.0) -> LeakFit | None:
    """Best hinge fit of `residual_kg` over `time_s` (at least `min_after_s` of data after the
    onset and before it); None with too few samples. `noise_var_kg2` is the effective variance
    of one residual sample (white plus correlation-inflated slosh)."""
    t = np.asarray(time_s, dtype=float)
    r = np.asarray(residual_kg, dtype=float)
    if t.size < 10 or t[-1] - t[0] < 2 * min_after_s:
        return None
    best = None
    for tau in np.arange(t[0] + min_after_s, t[-1] - min_after_s + 1e-9, step_s):
        x = np.maximum(0.0, t - tau)
        xm, rm = x.mean(), r.mean()
        sxx = float(((x - xm) ** 2).sum())
        if sxx <= 0:
            continue
        slope = float(((x - xm) * (r - rm)).sum()) / sxx
        sse = float(((r - rm - slope * (x - xm)) ** 2).sum())
        if best is None or sse < best[0]:
            best = (sse, -slope, ONSET_SIGMA_FACTOR * math.sqrt(noise_var_kg2 / sxx), float(tau))
    if best is None:
        return None
    return LeakFit(best[1], best[2], best[3])
