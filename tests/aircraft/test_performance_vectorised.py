"""The array paths of the performance models (fused flow-and-slope, frozen per-phase curves)
give the scalar path's numbers at random points, in and beyond the table's grid."""

import numpy as np
import pytest

from aircraft.turbulence import TurbulenceCosts, TurbulentPerformance
from planner.analytic_performance import AnalyticPerformance
from planner.performance import frozen_flows


def _points(rng: np.random.Generator, n: int = 400):
    """TAS, altitude, mass and climb rate, a little beyond every axis of the table."""
    return (rng.uniform(20.0, 70.0, n), rng.uniform(-300.0, 8500.0, n),
            rng.uniform(560.0, 1060.0, n), rng.uniform(-3.6, 3.6, n))


def _scalar(perf, tas, alt, mass, vs):
    ff = np.array([float(perf.fuel_flow_kg_s(float(t), float(a), float(m), float(v)))
                   for t, a, m, v in zip(tas, alt, mass, vs, strict=True)])
    sl = np.array([float(perf.fuel_flow_slope(float(t), float(a), float(m), float(v)))
                   for t, a, m, v in zip(tas, alt, mass, vs, strict=True)])
    return ff, sl


def _models(table):
    return {"table": table, "moderate": TurbulentPerformance(table, TurbulenceCosts(4)),
            "light": TurbulentPerformance(table, TurbulenceCosts(3)),
            "analytic": AnalyticPerformance()}


@pytest.mark.parametrize("name", ["table", "moderate", "light", "analytic"])
def test_array_paths_equal_the_scalar_path(table, name):
    perf = _models(table)[name]
    tas, alt, mass, vs = _points(np.random.default_rng(13))
    ff, sl = _scalar(perf, tas, alt, mass, vs)
    scale_sl = np.max(np.abs(sl))
    for got_ff, got_sl in (perf.fuel_flow_and_slope(tas, alt, mass, vs),
                           (perf.fuel_flow_kg_s(tas, alt, mass, vs),
                            perf.fuel_flow_slope(tas, alt, mass, vs)),
                           perf.frozen_flows(alt, mass, vs)(tas),
                           frozen_flows(perf, alt, mass, vs)(tas)):
        np.testing.assert_allclose(got_ff, ff, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(got_sl, sl, rtol=0.0, atol=1e-12 * scale_sl)


def test_frozen_curves_take_a_batch_of_tas_vectors(table):
    tas, alt, mass, vs = _points(np.random.default_rng(14), 12)
    curves = table.frozen_flows(alt, mass, vs)
    batch = np.stack([tas, tas + 3.0, tas - 2.0])
    ff, sl = curves(batch)
    for k in range(3):
        row_ff, row_sl = curves(batch[k])
        np.testing.assert_array_equal(ff[k], row_ff)
        np.testing.assert_array_equal(sl[k], row_sl)


def test_scalar_calls_keep_the_scalar_shape(table):
    assert np.ndim(table.fuel_flow_kg_s(45.0, 3000.0, 900.0)) == 0
    assert table.fuel_flow_kg_s(np.array([40.0, 45.0]), 3000.0, 900.0).shape == (2,)


def test_fallback_without_a_model_method_is_the_same(table):
    class ScalarOnly:  # a model with only the protocol's scalar-in-altitude methods
        def fuel_flow_kg_s(self, tas, alt, mass, vs=0.0):
            return table.fuel_flow_kg_s(tas, float(alt), float(mass), float(vs))

        def fuel_flow_slope(self, tas, alt, mass, vs=0.0):
            return table.fuel_flow_slope(tas, float(alt), float(mass), float(vs))

    tas, alt, mass, vs = _points(np.random.default_rng(15), 30)
    ff, sl = frozen_flows(ScalarOnly(), alt, mass, vs)(tas)
    ref_ff, ref_sl = table.frozen_flows(alt, mass, vs)(tas)
    np.testing.assert_allclose(ff, ref_ff, rtol=1e-12)
    np.testing.assert_allclose(sl, ref_sl, rtol=0.0, atol=1e-12 * np.max(np.abs(ref_sl)))


@pytest.mark.parametrize("name", ["table", "moderate", "analytic"])
def test_curvature_is_the_slope_derivative(table, name):
    """with_curvature's third output against a central difference of the slope (away from
    the table's knots and the turbulence band's ends, where the second derivative jumps)."""
    perf = _models(table)[name]
    rng = np.random.default_rng(21)
    tas, alt, mass, vs = _points(rng, 200)
    tas = np.floor(tas / 3.0) * 3.0 + rng.uniform(0.2, 2.8, len(tas))  # inside a TAS piece
    curves = perf.frozen_flows(alt, mass, vs)
    ff, sl, cv = curves.with_curvature(tas)
    ref_ff, ref_sl = curves(tas)
    np.testing.assert_allclose(ff, ref_ff, rtol=1e-13)
    np.testing.assert_allclose(sl, ref_sl, rtol=0.0, atol=1e-13 * np.abs(ref_sl).max())
    h = 1e-4
    numeric = (curves(tas + h)[1] - curves(tas - h)[1]) / (2 * h)
    if name == "moderate":  # the factor's clip at the band's ends: compare inside it only
        lo, hi = perf.table.tas_limits_arrays(alt, mass)
        inside = (tas - lo > 1e-3) & (hi - tas > 1e-3)
        cv, numeric = cv[inside], numeric[inside]
    np.testing.assert_allclose(cv, numeric, rtol=0.0, atol=1e-6 * np.abs(numeric).max())


def test_table_values_and_selected_rows(table):
    tas, alt, mass, vs = _points(np.random.default_rng(22), 30)
    curves = table.frozen_flows(alt, mass, vs)
    m = curves.values(tas)
    ff, sl = _scalar(table, tas, alt, mass, vs)
    np.testing.assert_allclose(m[:, 0], ff, rtol=1e-12)
    np.testing.assert_allclose(m[:, 1], sl, rtol=0.0, atol=1e-12 * np.abs(sl).max())
    rows = np.array([7, 2, 2, 29])
    np.testing.assert_array_equal(curves.select(rows).values(tas[rows]), m[rows])


def test_vectorised_climb_rate_equals_the_spline(table):
    """The table's full-power climb rate from its cubic pieces is scipy's PCHIP value."""
    tas, alt, mass, _ = _points(np.random.default_rng(23), 300)
    for t, a, m in zip(tas, alt, mass, strict=True):
        ref = table._bilinear(table._vs_max_spline(float(t)), float(a), float(m))
        assert table.max_climb_rate_mps(float(t), float(a), float(m)) == pytest.approx(
            ref, rel=0.0, abs=1e-12)


def test_degraded_frozen_curves_are_its_scalar_path(table):
    from planner.changes import DegradedPerformance
    perf = DegradedPerformance(table, max_tas_factor=0.9, fuel_flow_factor=1.2,
                               extra_flow_kg_s=0.002, extra_flow_min_mass_kg=800.0)
    tas, alt, mass, vs = _points(np.random.default_rng(24), 60)
    ff, sl = _scalar(perf, tas, alt, mass, vs)
    got_ff, got_sl = frozen_flows(perf, alt, mass, vs)(tas)
    np.testing.assert_allclose(got_ff, ff, rtol=1e-12)
    np.testing.assert_allclose(got_sl, sl, rtol=0.0, atol=1e-12 * np.abs(sl).max())
    _, _, cv = frozen_flows(perf, alt, mass, vs).with_curvature(tas)
    _, _, cv_base = table.frozen_flows(alt, mass, vs).with_curvature(tas)
    np.testing.assert_allclose(cv, 1.2 * cv_base, rtol=1e-12)


@pytest.mark.parametrize("name", ["table", "moderate", "analytic"])
def test_each_point_of_a_batch_has_the_bits_of_the_point_alone(table, name):
    """Fused flow and slope are computed point by point: a batch of points gives each point's
    own bits (what the planner's batched leg fuel, `planner.fixed_speed.extend_many`, relies
    on)."""
    perf = _models(table)[name]
    tas, alt, mass, vs = _points(np.random.default_rng(16), 40)
    ff, sl = perf.fuel_flow_and_slope(tas, alt, mass, vs)
    for k in range(len(tas)):
        one_ff, one_sl = perf.fuel_flow_and_slope(tas[k:k + 1], alt[k:k + 1], mass[k:k + 1],
                                                  vs[k:k + 1])
        assert one_ff[0] == ff[k] and one_sl[0] == sl[k]


def test_array_climb_rates_have_the_scalar_paths_bits(table):
    """`max_climb_rates_arrays` and `climb_rates_arrays` at points in and beyond the grid,
    at the TAS knots themselves and at the altitude and mass grid points: the scalar bits."""
    tas, alt, mass, _ = _points(np.random.default_rng(25), 400)
    knots = table._knots.knots
    tas = np.concatenate([tas, knots, knots])
    alt = np.concatenate([alt, np.resize(table._axes_arrays[0], 2 * len(knots))])
    mass = np.concatenate([mass, np.resize(table._axes_arrays[1], 2 * len(knots))])
    got_max = table.max_climb_rates_arrays(tas, alt, mass)
    got = table.climb_rates_arrays(tas, alt, mass)
    ref_max = [table.max_climb_rate_mps(float(t), float(a), float(m))
               for t, a, m in zip(tas, alt, mass, strict=True)]
    ref = [table.climb_rate_mps(float(t), float(a), float(m))
           for t, a, m in zip(tas, alt, mass, strict=True)]
    np.testing.assert_array_equal(got_max, ref_max)
    np.testing.assert_array_equal(got, ref)
    assert 0 < np.count_nonzero(got == 2.5) < len(got)  # both the cap and the margin bind
    assert table.climb_rates_arrays(np.full((2, 3), 45.0), 3000.0, 900.0).shape == (2, 3)
