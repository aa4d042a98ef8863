"""The leak after its alarm: a continuous piecewise-linear fit of the gauge residual that goes on
learning until landing, and sees the leak change.

The filter's slow leak state keeps false alarms away but lags a sudden leak; after the alarm the
leak's size is what the planner needs, so from the alarm on it comes from here. The residual
r = gauge + ∫ flowmeter dt is modelled over the samples since an hour before the alarm as

    r(t) = a + Σ_j c_j · max(0, t − τ_j)       (no slope before the onset τ_1)

(`hinge`). The last knot is not one best place: every place of it on a `step_s` grid (at the
alarm, all of the hour; at each refresh after, those within `knot_move_s` of the likeliest) is
fitted, and the estimate is their average weighted by the likelihood exp(−SSE / 2σ²) (σ² the
gauge's noise per sample, its slosh inflated for its correlation, the filter's own): an onset
that the data cannot place yet is in the sigma instead of hidden in a best fit. At each refresh
a new knot is looked for after the last: the best candidate's coefficient over its sigma, in a
fit with a step (a free level) at every existing knot since their places are estimated too
(the Gauss-Newton Jacobian of c·max(0, t − τ) in τ is −c·H(t − τ)), must exceed `change_z` at
`change_refreshes` refreshes in a row (a leak that stops when its tank runs dry, or grows).
The leak is −Σ c_j.

Its variance: the mixture's over the places of the last knot (each the least-squares one with
the knots held, plus the spread of the places' estimates), and what no fit can see, the
sensors' scale errors: the residual falls at leak·(1 + s_g) + flow·(s_g − s_f) (gauge scale
s_g, flowmeter scale s_f), so the leak reads off by leak·s_g + flow·(s_g − s_f), variance
σ_g²(leak + flow)² + σ_f² flow² over the sensors' spread (flow: the flowmeter's mean since the
last knot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bench.onboard.awareness.hinge import HINGE, LEVEL, STEP, Columns, ResidualSums, fit
from bench.onboard.awareness.settings import LeakFitSettings, SensorSpecs


@dataclass(frozen=True)
class LeakTrack:
    """The tracker's estimate: leak (kg/s) and its sigma, the knots (s; the first is the
    onset), and the fitted residual at the last sample (kg, as `ResidualSums` holds it: from its
    first sample) with its sigma."""

    leak_kg_s: float
    leak_std_kg_s: float
    knots_s: tuple[float, ...]
    residual_now_kg: float
    residual_now_std_kg: float

    @property
    def onset_s(self) -> float:
        """The leak's onset (s)."""
        return self.knots_s[0]


def _grid(lo_s: float, hi_s: float, step_s: float) -> np.ndarray:
    """Candidate knots: multiples of `step_s` in [lo, hi] (stable from one refresh to the
    next)."""
    if hi_s < lo_s:
        return np.empty(0)
    return np.arange(math.ceil(lo_s / step_s), math.floor(hi_s / step_s) + 1) * step_s


class LeakTracker:
    """Fits the residual kept in `sums` (shared with the monitor, which appends to it);
    `start` at the alarm, `refresh` every `settings.refresh_s` after."""

    def __init__(self, sums: ResidualSums, *, noise_var_kg2: float, settings: LeakFitSettings,
                 specs: SensorSpecs):
        self.sums, self.noise_var_kg2 = sums, noise_var_kg2
        self.settings, self.specs = settings, specs
        self.knots_s: list[float] = []
        self.first = 0  # index of the first sample fitted
        self._change_run = 0
        self.track: LeakTrack | None = None

    def start(self) -> LeakTrack | None:
        """The onset from the last `window_s` of samples; None with too little data."""
        s, lf = self.sums, self.settings
        now = s.last_time_s
        self.first = int(s.index_after(now - lf.window_s))
        if self.first >= s.n:
            return None
        onsets = _grid(s.time_s(self.first) + lf.min_after_s, now - lf.min_after_s, lf.step_s)
        if onsets.size == 0:
            return None
        self.knots_s = [math.nan]
        self.track = self._estimate(onsets)
        return self.track

    def refresh(self) -> LeakTrack:
        """Look for a new knot after the last one, then estimate with the last knot anywhere
        within `knot_move_s` of where it was."""
        s, lf = self.sums, self.settings
        now = s.last_time_s
        self._look_for_change(now)
        prev = self.knots_s[-2] + lf.min_segment_s if len(self.knots_s) > 1 else (
            s.time_s(self.first) + lf.min_after_s)
        last = self.knots_s[-1]
        places = _grid(max(prev, last - lf.knot_move_s),
                       min(now - lf.min_after_s, last + lf.knot_move_s), lf.step_s)
        if places.size:
            self.track = self._estimate(places)
        return self.track

    # ----- the fits -------------------------------------------------------------------------
    def _look_for_change(self, now_s: float) -> None:
        """A new knot after the last one: the best candidate's |c| / sigma over `change_z` for
        `change_refreshes` refreshes in a row (a step at every knot: their places are
        estimated)."""
        lf = self.settings
        cands = _grid(max(self.knots_s[-1] + lf.min_segment_s, now_s - lf.window_s),
                      now_s - lf.min_after_s, lf.step_s)
        if cands.size == 0:
            self._change_run = 0
            return
        k = len(self.knots_s)
        knots = np.broadcast_to(np.asarray(self.knots_s), (cands.size, k))
        taus = np.column_stack([np.zeros(cands.size), knots, knots, cands])
        kinds = [LEVEL] + [HINGE] * k + [STEP] * k + [HINGE]
        f = fit(self.sums, self.first, Columns.of(kinds, taus), self.noise_var_kg2)
        z = np.abs(f.coef[:, -1]) / np.sqrt(f.cov[:, -1, -1])
        best = int(np.argmax(z))
        self._change_run = self._change_run + 1 if z[best] > lf.change_z else 0
        if self._change_run >= lf.change_refreshes:
            self.knots_s.append(float(cands[best]))
            self._change_run = 0

    def _estimate(self, places: np.ndarray) -> LeakTrack:
        """Leak and residual now, averaged over the places of the last knot (earlier knots
        held) with the weights of their likelihood, exp(−SSE / 2σ²) (σ² the inflated noise
        variance), so that an onset the data cannot yet place is in the sigma; the last knot
        moves to the likeliest place. Plus the sensors' scale errors."""
        s, k = self.sums, len(self.knots_s)
        m = places.size
        earlier = np.broadcast_to(np.asarray(self.knots_s[:-1]), (m, k - 1))
        knots = np.column_stack([earlier, places])
        f = fit(s, self.first, Columns.of([LEVEL] + [HINGE] * k,
                                          np.column_stack([np.zeros(m), knots])),
                self.noise_var_kg2)
        w = np.exp((f.explained - f.explained.max()) / (2.0 * self.noise_var_kg2))
        w /= w.sum()
        now = s.last_time_s
        slope = f.coef[:, 1:].sum(axis=1)
        slope_var = f.cov[:, 1:, 1:].sum(axis=(1, 2))
        phi = np.column_stack([np.ones(m), np.maximum(0.0, now - knots)])
        level = np.einsum("mi,mi->m", phi, f.coef)
        level_var = np.einsum("mi,mij,mj->m", phi, f.cov, phi)
        self.knots_s[-1] = float(places[int(np.argmax(w))])
        leak, leak_var = _mixture(-slope, slope_var, w)
        level_mean, level_mix_var = _mixture(level, level_var, w)
        since = now - self.knots_s[-1]
        flow = (s.burnt_at(now) - s.burnt_at(self.knots_s[-1])) / since if since > 0 else 0.0
        sp = self.specs
        scale_var = ((sp.gauge_scale_sigma * (max(leak, 0.0) + flow)) ** 2
                     + (sp.flow_scale_sigma * flow) ** 2)
        return LeakTrack(leak_kg_s=leak, leak_std_kg_s=math.sqrt(leak_var + scale_var),
                         knots_s=tuple(self.knots_s), residual_now_kg=level_mean,
                         residual_now_std_kg=math.sqrt(level_mix_var))


def _mixture(mean: np.ndarray, var: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """Mean and variance of a mixture of normals with weights w (summing to 1)."""
    mu = float(w @ mean)
    return mu, float(max(w @ (var + (mean - mu) ** 2), 0.0))
