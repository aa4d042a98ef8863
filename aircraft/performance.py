"""Performance model read from the calibrated table: what the planner uses to predict fuel.

Fuel flow is a monotone piecewise-cubic (PCHIP) interpolant in true airspeed, C1 so that
Frank-Wolfe gradients are continuous and local so that no trim far away makes it wiggle,
and linear in altitude, mass and climb rate. Points the model cannot trim (beyond maximum power
or below the stall) are filled along the airspeed axis by linear extrapolation only so that
the spline has support; `tas_limits_mps` and `max_climb_rate_mps` say where the table is
valid. One table is one payload (`payload_kg`, default the nominal 204 kg): the payload moves
the centre of gravity, hence the trim drag, at a given mass. Implements the planner's
`PerformanceModel` protocol: fuel flow and its slope take scalars or arrays that broadcast
together (`broadcasts_arguments`); `fuel_flow_and_slope` gives both in one gather of the spline's
cubic pieces, and `frozen_flows` blends those pieces once per phase of a path (altitude, mass and
climb rate fixed), so that the speed optimisation's evaluations are a lookup and a cubic.
"""

from __future__ import annotations

import bisect
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import PchipInterpolator

from aircraft.calibrate import FORMAT_VERSION, model_hash
from aircraft.errors import PerformanceTableError
from aircraft.loading import MAX_PAYLOAD_KG, NOMINAL_PAYLOAD_KG
from aircraft.sim import PROJECT_ROOT
from aircraft.table_file import Axes, Grids, load_grids

NOMINAL_CLIMB_RATE_MPS = 2.5
NOMINAL_DESCENT_RATE_MPS = 2.5
CLIMB_POWER_MARGIN = 0.7  # climb at no more than 70 % of the full-throttle climb rate


def _fill_along_axis0(values: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Replace NaN runs at the ends of each column by linear extrapolation of the valid part."""
    out = values.copy()
    flat = out.reshape(values.shape[0], -1)
    for j in range(flat.shape[1]):
        col = flat[:, j]
        ok = np.flatnonzero(np.isfinite(col))
        if ok.size == 0:
            continue
        if ok.size == 1:
            col[~np.isfinite(col)] = col[ok[0]]
            continue
        lo, hi = ok[0], ok[-1]
        interior = np.isfinite(col[lo:hi + 1])
        if not interior.all():  # gaps inside: interpolate linearly
            idx = np.arange(lo, hi + 1)
            col[lo:hi + 1] = np.interp(x[idx], x[ok], col[ok])
        s_lo = (col[lo + 1] - col[lo]) / (x[lo + 1] - x[lo])
        s_hi = (col[hi] - col[hi - 1]) / (x[hi] - x[hi - 1])
        col[:lo] = col[lo] + s_lo * (x[:lo] - x[lo])
        col[hi + 1:] = col[hi] + s_hi * (x[hi + 1:] - x[hi])
    return out


def _brackets(axis: np.ndarray, value: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`_bracket` over arrays: lower indices and weights on an increasing axis, clamped."""
    v = np.minimum(np.maximum(value, axis[0]), axis[-1])
    i = np.minimum(axis.searchsorted(v, side="right") - 1, len(axis) - 2)
    return i, (v - axis[i]) / (axis[i + 1] - axis[i])


_POWERS = np.arange(4.0)
#: power coefficients (c3, c2, c1, c0) -> flow, slope and curvature along (1, dx, dx², dx³)
_DERIVATIVES = np.zeros((4, 3, 4))
_DERIVATIVES[3, 0, 0] = _DERIVATIVES[2, 0, 1] = _DERIVATIVES[1, 0, 2] = _DERIVATIVES[0, 0, 3] = 1.0
_DERIVATIVES[2, 1, 0], _DERIVATIVES[1, 1, 1], _DERIVATIVES[0, 1, 2] = 1.0, 2.0, 3.0
_DERIVATIVES[1, 2, 0], _DERIVATIVES[0, 2, 1] = 2.0, 6.0


class _Knots:
    """The spline's TAS knots: which cubic piece a TAS falls in, and its offset from the
    piece's knot (by arithmetic when the knots are equally spaced, as in the table)."""

    def __init__(self, knots_mps: np.ndarray):
        self.knots = knots_mps
        self.inner = knots_mps[1:-1]
        self.n_pieces = len(knots_mps) - 1
        step = np.diff(knots_mps)
        self.uniform = bool(np.all(np.abs(step - step[0]) <= 1e-12 * abs(step[0])))
        self.x0, self.inv_step, self.step = knots_mps[0], 1.0 / step[0], step[0]
        self.k_max = float(self.n_pieces - 1)
        self.inner_list, self.knots_list = self.inner.tolist(), knots_mps.tolist()
        # `TableCurves.kernel_arrays`' knots and piece parameters (own writable copies)
        self.kernel_knots = np.array(knots_mps, dtype=float)
        self.kernel_params = np.array((float(self.uniform), self.x0, self.inv_step, self.step,
                                       self.k_max, float(self.n_pieces)))

    def piece_of(self, v: float) -> tuple[int, float]:
        """`piece` of one TAS (m/s), on Python floats, as scipy's PPoly finds it (the offset
        by subtraction, for the same bits)."""
        k = bisect.bisect_right(self.inner_list, v)
        return k, v - self.knots_list[k]

    def piece(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Piece index of each TAS (m/s) and the TAS less the piece's knot (m/s)."""
        if self.uniform:
            u = (v - self.x0) * self.inv_step
            k = np.minimum(np.maximum(u, 0.0), self.k_max).astype(np.intp)
            return k, (u - k) * self.step
        k = np.searchsorted(self.inner, v, side="right")
        return k, v - self.knots[k]


class TableCurves:
    """Fuel flow (kg/s), its TAS slope (kg/s per m/s) and curvature along TAS for a fixed set
    of phases (altitude m, mass kg, climb rate m/s per row): the spline's cubic pieces, with
    their derivatives, blended trilinearly once per row, so that an evaluation is one piece
    lookup, one gather and one product with the offset's powers."""

    def __init__(self, knots: _Knots, derivs: np.ndarray):
        self._knots = knots
        n_pieces = knots.n_pieces
        self._derivs = derivs  # (row·piece, 3, 4): flow, slope, curvature along 1, dx, dx², dx³
        self._rows = np.arange(derivs.shape[0] // n_pieces) * n_pieces

    def values(self, tas_mps: np.ndarray) -> np.ndarray:
        """Flow (kg/s), slope (kg/s per m/s) and d² flow/d TAS² (kg/s per (m/s)²) per row,
        stacked along a last axis of 3; tas_mps shaped (..., rows)."""
        k, dx = self._knots.piece(np.asarray(tas_mps, dtype=float))
        return (self._derivs.take(self._rows + k, axis=0) @ (dx[..., None] ** _POWERS)[
            ..., None])[..., 0]

    def __call__(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(fuel flow kg/s, d flow/d TAS kg/s per m/s), one value per row; tas_mps shaped
        (..., rows) evaluates a batch of TAS vectors at once."""
        m = self.values(tas_mps)
        return m[..., 0], m[..., 1]

    def with_curvature(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(flow kg/s, slope kg/s per m/s, d² flow/d TAS² kg/s per (m/s)²) per row: the
        cubic's second derivative too, for Newton steps on the speeds."""
        m = self.values(tas_mps)
        return m[..., 0], m[..., 1], m[..., 2]

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What a compiled evaluation needs (`planner.face_kernel`), the same numbers as
        `values`: the knots (m/s); (uniform 1/0, first knot m/s, 1/step, step m/s, last
        piece index, pieces), the piece lookup of `_Knots.piece`; and the coefficients
        (rows·pieces, 3, 4), C-contiguous float64: row r's piece k at index r·pieces + k,
        its flow, slope and curvature along (1, dx, dx², dx³)."""
        d = self._derivs
        if not (d.flags.c_contiguous and d.flags.writeable and d.dtype == np.float64):
            d = self._derivs = np.array(d, dtype=float)
        return self._knots.kernel_knots, self._knots.kernel_params, d

    def select(self, rows: np.ndarray) -> TableCurves:
        """The curves of these rows only (indices into this object's rows), in that order."""
        n_pieces = self._knots.n_pieces
        return TableCurves(self._knots, self._derivs.reshape(-1, n_pieces, 3, 4)[
            np.asarray(rows, dtype=int)].reshape(-1, 3, 4))


def _bracket(axis: tuple[float, ...], value: float) -> tuple[int, float]:
    """Index i and weight w so that value = (1-w) axis[i] + w axis[i+1], clamped to the axis.
    Pure Python on a tuple: called per guidance step with scalars, where numpy is slow (the
    clamps by comparison, as min(max(.)) gives them, without the builtins' calls)."""
    v = float(value)
    if v < axis[0]:
        v = axis[0]
    elif v > axis[-1]:
        v = axis[-1]
    i = bisect.bisect_right(axis, v) - 1
    last = len(axis) - 2
    if i > last:
        i = last
    return i, (v - axis[i]) / (axis[i + 1] - axis[i])


class PerformanceTable:
    """Fuel flow and limits of the JSBSim model, from `performance.csv` and `envelope.csv`, for
    one payload (kg; the rest of the mass is fuel). The default, the nominal 204 kg, is the
    nominal loading rule's table (`aircraft.loading.loading_for_mass`: 204 kg while the mass
    holds it with 5 kg of fuel, less below 721 kg), the table of format 1 value for value; any
    other payload in 0..400 kg is interpolated between the calibrated ones at every mass."""

    def __init__(self, folder: Path | None = None, *, model: str = "male",
                 check_hash: bool = True, payload_kg: float = NOMINAL_PAYLOAD_KG):
        folder = Path(folder) if folder else PROJECT_ROOT / "aircraft" / model
        payload_kg = float(payload_kg)
        if not 0.0 <= payload_kg <= MAX_PAYLOAD_KG:
            raise PerformanceTableError(
                f"payload_kg = {payload_kg:g} kg outside 0..{MAX_PAYLOAD_KG:g} kg")
        perf_meta, env_meta, loadings = load_grids(folder, format_version=FORMAT_VERSION)
        if check_hash:
            for name, meta in (("performance.csv", perf_meta), ("envelope.csv", env_meta)):
                if meta.get("model_sha256") != model_hash(model):
                    raise PerformanceTableError(
                        f"{folder / name}: computed from other model files than the current "
                        f"'{model}' (model_sha256 differs); regenerate with `bench calibrate`")
        self.payload_kg = payload_kg
        self._build(loadings.axes, loadings.for_payload(payload_kg))

    def _build(self, ax: Axes, g: Grids) -> None:
        ff = np.ascontiguousarray(g.fuel_flow)
        thr_pw = np.ascontiguousarray(g.throttle_power)  # trimmed throttle and shaft power, W
        # Climbs beyond full power are filled first along the climb-rate axis (fuel flow is
        # nearly linear in climb power), then what is left along the airspeed axis.
        ff = np.moveaxis(_fill_along_axis0(np.moveaxis(ff, 3, 0), ax.vs), 0, 3)
        ff = _fill_along_axis0(ff, ax.tas)
        thr_pw = _fill_along_axis0(np.moveaxis(
            _fill_along_axis0(np.moveaxis(thr_pw, 3, 0), ax.vs), 0, 3), ax.tas)
        self._thr_pw_spline = PchipInterpolator(ax.tas, thr_pw, axis=0)
        self._axes = ax
        self._alt_axis, self._mass_axis, self._vs_axis = (tuple(float(v) for v in a)
                                                          for a in (ax.alt, ax.mass, ax.vs))
        self._spline = PchipInterpolator(ax.tas, ff, axis=0)
        self._dspline = self._spline.derivative()
        vs_max = np.ascontiguousarray(g.full_throttle_vs)
        self._vs_max_spline = PchipInterpolator(ax.tas, _fill_along_axis0(vs_max, ax.tas), axis=0)
        self._vs_max_pieces = np.ascontiguousarray(np.moveaxis(self._vs_max_spline.c, 0, -1))
        # per (alt, mass, vs) cell and TAS piece, the cubic's flow, slope and curvature
        # coefficients along (1, dx, dx², dx³): the gathers of the array paths
        c = np.moveaxis(self._spline.c, 0, -1)  # (piece, alt, mass, vs, c3..c0)
        n_pieces = c.shape[0]
        by_cell = np.moveaxis(c, 0, -2).reshape(-1, n_pieces, 4)  # (cell, piece, 4)
        self._cell_derivs = np.ascontiguousarray(
            (by_cell @ _DERIVATIVES.reshape(4, 12)).reshape(-1, n_pieces * 12))
        self._knots = _Knots(np.asarray(self._spline.x, dtype=float))
        self._axes_arrays = (np.asarray(ax.alt, dtype=float), np.asarray(ax.mass, dtype=float),
                             np.asarray(ax.vs, dtype=float))
        nm, nv = len(ax.mass), len(ax.vs)  # flat offsets of the 8 corners, in _blend's order
        self._corner_offsets = np.array([(da * nm + dm) * nv + dv for da in (0, 1)
                                         for dm in (0, 1) for dv in (0, 1)])
        self._v_min = np.ascontiguousarray(g.v_min)
        self._v_stall = np.ascontiguousarray(g.v_stall)
        self._v_max = np.ascontiguousarray(g.v_max)
        # the scalar paths' copies, nested Python lists (alt, mass): indexing numpy per call
        # costs more than the blend
        self._v_min_list, self._v_stall_list, self._v_max_list = (
            t.tolist() for t in (self._v_min, self._v_stall, self._v_max))
        # climb_curves' cubics: per TAS piece and power coefficient (scipy's order, cubic
        # first), per (alt, mass) cell, the throttle, shaft power and fuel flow along the
        # climb-rate axis side by side; the constant term plus 0.0 as scipy's sum starts
        tp_c = self._thr_pw_spline.c  # (4, piece, alt, mass, vs, 2)
        curves = np.concatenate((tp_c[..., 0], tp_c[..., 1], self._spline.c), axis=-1)
        curves[3] += 0.0
        self._climb_pieces = np.ascontiguousarray(np.moveaxis(curves, 1, 0))
        self._n_vs = len(ax.vs)
        self._vs_max_list = self._vs_max_pieces.tolist()  # (piece, alt, mass, c3..c0)
        # climb_fuel_slope's flows: the climb rates either side of level flight
        i = int(np.argmin(np.abs(ax.vs)))
        self._level_vs_span = float(ax.vs[i + 1] - ax.vs[i - 1])
        ff_c = self._spline.c[..., [i - 1, i + 1]].copy()  # (4, piece, alt, mass, 2)
        ff_c[3] += 0.0
        self._level_flow_pieces = np.moveaxis(ff_c, 0, -1).tolist()  # (piece, alt, mass, 2, 4)

    # ----- interpolation ------------------------------------------------------------
    def _blend(self, grid_values: np.ndarray, alt_m: float, mass_kg: float,
               vs_mps: float) -> np.ndarray:
        """Trilinear blend over (alt, mass, vs) of arrays shaped (..., alt, mass, vs)."""
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        iv, wv = _bracket(self._vs_axis, vs_mps)
        out = 0.0
        for da, fa in ((0, 1 - wa), (1, wa)):
            for dm, fm in ((0, 1 - wm), (1, wm)):
                for dv, fv in ((0, 1 - wv), (1, wv)):
                    out = out + fa * fm * fv * grid_values[..., ia + da, im + dm, iv + dv]
        return np.asarray(out)

    def _blend_alt_mass(self, grid_values: np.ndarray, alt_m: float,
                        mass_kg: float) -> np.ndarray:
        """Bilinear blend over (alt, mass) of arrays shaped (alt, mass, ...)."""
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        g = grid_values
        return ((1 - wa) * ((1 - wm) * g[ia, im] + wm * g[ia, im + 1])
                + wa * ((1 - wm) * g[ia + 1, im] + wm * g[ia + 1, im + 1]))

    def _bilinear(self, table: list[list[float]], alt_m: float, mass_kg: float) -> float:
        """Bilinear blend over (alt, mass) of a nested list (alt, mass), on Python floats."""
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        t0, t1 = table[ia], table[ia + 1]
        return ((1 - wa) * ((1 - wm) * t0[im] + wm * t0[im + 1])
                + wa * ((1 - wm) * t1[im] + wm * t1[im + 1]))

    def _corner_pieces(self, alt_m: ArrayLike, mass_kg: ArrayLike,
                       vs_mps: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Flat indices (rows, 8) of the trilinear corners in the (alt, mass, vs) grid, in the
        order of `_blend`, and their weights (rows, 8), for flattened phase arrays."""
        (a_ax, m_ax, v_ax) = self._axes_arrays
        ia, wa = _brackets(a_ax, np.ravel(alt_m))
        im, wm = _brackets(m_ax, np.ravel(mass_kg))
        iv, wv = _brackets(v_ax, np.ravel(vs_mps))
        nm, nv = len(m_ax), len(v_ax)
        base = (ia * nm + im) * nv + iv
        fa, fm, fv = (np.array((1 - w, w)) for w in (wa, wm, wv))  # (2, rows) each
        weights = (fa[:, None, None] * fm[None, :, None] * fv[None, None, :]).reshape(8, -1)
        return base[:, None] + self._corner_offsets, weights.T

    def frozen_flows(self, alt_m: ArrayLike, mass_kg: ArrayLike, vs_mps: ArrayLike
                     ) -> TableCurves:
        """Flow-and-slope curves along TAS for phases of fixed altitude (m), mass (kg) and
        climb rate (m/s), one per element of the broadcast arrays: the cubic pieces blended
        once, for the speed optimisation's many evaluations of the same legs."""
        alt, mass, vs = np.broadcast_arrays(np.asarray(alt_m, dtype=float),
                                            np.asarray(mass_kg, dtype=float),
                                            np.asarray(vs_mps, dtype=float))
        idx, w = self._corner_pieces(alt, mass, vs)
        blended = (w[:, None, :] @ self._cell_derivs.take(idx, axis=0))[:, 0]  # (row, P·12)
        return TableCurves(self._knots, blended.reshape(-1, 3, 4))

    def fuel_flow_and_slope(self, tas_mps: ArrayLike, alt_m: ArrayLike, mass_kg: ArrayLike,
                            vs_mps: ArrayLike = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Fuel flow (kg/s) and its TAS slope (kg/s per m/s) at points whose TAS, altitude,
        mass and climb rate broadcast together: one gather of the eight corners' cubics."""
        tas, alt, mass, vs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (
            tas_mps, alt_m, mass_kg, vs_mps)))
        k, dx = self._knots.piece(tas.ravel())
        idx, w = self._corner_pieces(alt, mass, vs)
        n_pieces = self._knots.n_pieces
        flat = self._cell_derivs.reshape(-1, 12)  # (cell·piece, 12)
        c = (w[:, None, :] @ flat.take(idx * n_pieces + k[:, None], axis=0))[:, 0]
        m = (c.reshape(-1, 3, 4)[:, :2] @ (dx[:, None] ** _POWERS)[..., None])[..., 0]
        return m[:, 0].reshape(tas.shape), m[:, 1].reshape(tas.shape)

    # ----- the planner's PerformanceModel protocol ----------------------------------
    broadcasts_arguments = True  # alt, mass and vs may be arrays broadcasting with tas

    def fuel_flow_kg_s(self, tas_mps: ArrayLike, alt_m: ArrayLike, mass_kg: ArrayLike,
                       vs_mps: ArrayLike = 0.0) -> np.ndarray:
        """Fuel flow in steady flight at climb rate vs_mps (negative = descent), vectorised
        in TAS; altitude, mass and climb rate scalars or arrays broadcasting with it."""
        if np.ndim(alt_m) or np.ndim(mass_kg) or np.ndim(vs_mps):
            return self.fuel_flow_and_slope(tas_mps, alt_m, mass_kg, vs_mps)[0]
        return self._blend(self._spline(np.asarray(tas_mps, dtype=float)), alt_m, mass_kg,
                           vs_mps)

    def fuel_flow_slope(self, tas_mps: ArrayLike, alt_m: ArrayLike, mass_kg: ArrayLike,
                        vs_mps: ArrayLike = 0.0) -> np.ndarray:
        """d(fuel flow)/d(tas), kg/s per m/s; arguments as `fuel_flow_kg_s`."""
        if np.ndim(alt_m) or np.ndim(mass_kg) or np.ndim(vs_mps):
            return self.fuel_flow_and_slope(tas_mps, alt_m, mass_kg, vs_mps)[1]
        return self._blend(self._dspline(np.asarray(tas_mps, dtype=float)), alt_m, mass_kg,
                           vs_mps)

    def climb_curves(self, tas_mps: float, alt_m: float,
                     mass_kg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Along the table's climb-rate axis at one TAS: (vs_mps, throttle, shaft_power_w,
        fuel_flow_kg_s) of the healthy engine, each of the axis' length. Same interpolation as
        `fuel_flow_kg_s`; beyond full power the values are extrapolated (throttle > 0.98 then
        means "more than the engine can give"). Used to predict what a healthy engine needs.
        The cubic pieces of the four (alt, mass) corners only, each summed in scipy's order
        (the same bits as the splines'), then blended bilinearly."""
        k, z1 = self._knots.piece_of(float(tas_mps))
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        c0, c1, c2, c3 = self._climb_pieces[k, :, ia:ia + 2, im:im + 2]  # (2, 2, 3·vs) each
        z2 = z1 * z1
        v = ((c3 + c2 * z1) + c1 * z2) + c0 * (z2 * z1)
        r = (1 - wm) * v[:, 0] + wm * v[:, 1]
        out = (1 - wa) * r[0] + wa * r[1]
        n = self._n_vs
        return self._axes.vs.copy(), out[:n], out[n:2 * n], out[2 * n:]

    def climb_fuel_slope(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Fuel flow per m/s of climb at level flight (kg/s per m/s, central difference on the
        climb-rate axis): what a sink the altitude hold climbs out of costs. `climb_curves`'
        two flows beside level flight only, on Python floats (the same bits)."""
        k, z1 = self._knots.piece_of(float(tas_mps))
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        z2 = z1 * z1
        z3 = z2 * z1
        p0, p1 = self._level_flow_pieces[k][ia], self._level_flow_pieces[k][ia + 1]
        # per corner and side (below, above level): the cubic in scipy's order
        f = [[[((c[3] + c[2] * z1) + c[1] * z2) + c[0] * z3 for c in corner]
              for corner in (row[im], row[im + 1])] for row in (p0, p1)]
        below, above = ((1 - wa) * ((1 - wm) * f[0][0][j] + wm * f[0][1][j])
                        + wa * ((1 - wm) * f[1][0][j] + wm * f[1][1][j]) for j in (0, 1))
        return (above - below) / self._level_vs_span

    def throttle(self, tas_mps: ArrayLike, alt_m: float, mass_kg: float,
                 vs_mps: float = 0.0) -> np.ndarray:
        """Trimmed throttle (0..1) a healthy engine needs in steady flight, vectorised in TAS."""
        return self._blend(self._thr_pw_spline(np.asarray(tas_mps, dtype=float))[..., 0],
                           alt_m, mass_kg, vs_mps)

    def shaft_power_w(self, tas_mps: ArrayLike, alt_m: float, mass_kg: float,
                      vs_mps: float = 0.0) -> np.ndarray:
        """Shaft power, W, a healthy engine gives in steady flight, vectorised in TAS."""
        return self._blend(self._thr_pw_spline(np.asarray(tas_mps, dtype=float))[..., 1],
                           alt_m, mass_kg, vs_mps)

    def tas_limits_arrays(self, alt_m: ArrayLike, mass_kg: ArrayLike
                          ) -> tuple[np.ndarray, np.ndarray]:
        """`tas_limits_mps` at arrays of altitude (m) and mass (kg) broadcasting together."""
        alt, mass = np.broadcast_arrays(np.asarray(alt_m, dtype=float),
                                        np.asarray(mass_kg, dtype=float))
        ia, wa = _brackets(self._axes_arrays[0], alt)
        im, wm = _brackets(self._axes_arrays[1], mass)

        def blend(t: np.ndarray) -> np.ndarray:
            return ((1 - wa) * ((1 - wm) * t[ia, im] + wm * t[ia, im + 1])
                    + wa * ((1 - wm) * t[ia + 1, im] + wm * t[ia + 1, im + 1]))
        return blend(self._v_min), blend(self._v_max)

    def tas_limits_mps(self, alt_m: float, mass_kg: float) -> tuple[float, float]:
        """Level-flight TAS band: (1.2 x stall speed, maximum level speed at max continuous).
        Python floats on nested lists, the corners found once for both (guidance's 5 Hz)."""
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        ua, um, jm = 1 - wa, 1 - wm, im + 1
        lo0, lo1 = self._v_min_list[ia], self._v_min_list[ia + 1]
        hi0, hi1 = self._v_max_list[ia], self._v_max_list[ia + 1]
        return (ua * (um * lo0[im] + wm * lo0[jm]) + wa * (um * lo1[im] + wm * lo1[jm]),
                ua * (um * hi0[im] + wm * hi0[jm]) + wa * (um * hi1[im] + wm * hi1[jm]))

    def stall_speed_mps(self, alt_m: float, mass_kg: float) -> float:
        """1-g stall TAS."""
        return self._bilinear(self._v_stall_list, alt_m, mass_kg)

    def max_climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Climb rate at max continuous power (negative where level flight is impossible):
        the spline's cubic piece at the four (alt, mass) corners, blended bilinearly, on
        Python floats with the power series in scipy's order (the same bits)."""
        k, dx = self._knots.piece_of(float(tas_mps))
        ia, wa = _bracket(self._alt_axis, alt_m)
        im, wm = _bracket(self._mass_axis, mass_kg)
        dx2 = dx * dx
        dx3 = dx2 * dx
        p0, p1 = self._vs_max_list[k][ia], self._vs_max_list[k][ia + 1]
        v = [[((c[3] + c[2] * dx) + c[1] * dx2) + c[0] * dx3 for c in (row[im], row[im + 1])]
             for row in (p0, p1)]
        return ((1 - wa) * ((1 - wm) * v[0][0] + wm * v[0][1])
                + wa * ((1 - wm) * v[1][0] + wm * v[1][1]))

    def max_climb_rates_arrays(self, tas_mps: ArrayLike, alt_m: ArrayLike,
                               mass_kg: ArrayLike) -> np.ndarray:
        """`max_climb_rate_mps` (m/s) at arrays of TAS (m/s), altitude (m) and mass (kg)
        broadcasting together: the same piece, brackets and operations in the same order per
        point, so the same bits as the scalar path."""
        tas, alt, mass = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (
            tas_mps, alt_m, mass_kg)))
        k = np.searchsorted(self._knots.inner, tas, side="right")
        dx = tas - self._knots.knots[k]
        ia, wa = _brackets(self._axes_arrays[0], alt)
        im, wm = _brackets(self._axes_arrays[1], mass)
        dx2 = dx * dx
        dx3 = dx2 * dx
        p = self._vs_max_pieces  # (piece, alt, mass, c3..c0)

        def corner(da: int, dm: int) -> np.ndarray:
            c = p[k, ia + da, im + dm]
            return ((c[..., 3] + c[..., 2] * dx) + c[..., 1] * dx2) + c[..., 0] * dx3
        return ((1 - wa) * ((1 - wm) * corner(0, 0) + wm * corner(0, 1))
                + wa * ((1 - wm) * corner(1, 0) + wm * corner(1, 1)))

    def climb_rates_arrays(self, tas_mps: ArrayLike, alt_m: ArrayLike,
                           mass_kg: ArrayLike) -> np.ndarray:
        """`climb_rate_mps` (m/s) at arrays broadcasting together, the scalar path's bits."""
        available = CLIMB_POWER_MARGIN * self.max_climb_rates_arrays(tas_mps, alt_m, mass_kg)
        return np.maximum(0.0, np.minimum(NOMINAL_CLIMB_RATE_MPS, available))

    def climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Climb rate of the vertical profile: nominal 2.5 m/s, at most 70 % of full power's."""
        available = CLIMB_POWER_MARGIN * self.max_climb_rate_mps(tas_mps, alt_m, mass_kg)
        return float(max(0.0, min(NOMINAL_CLIMB_RATE_MPS, available)))

    def descent_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Descent rate of the vertical profile (positive, m/s down)."""
        return NOMINAL_DESCENT_RATE_MPS
