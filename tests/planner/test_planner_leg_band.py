"""A leg split at its altitude change (issue #12): after a power loss the maximum level speed at
the bottom of a descent falls below the minimum speed at its top; the descent then has its own
speed band and TAS, the level phase the end altitude's band. References: the bands and phase
kinematics in closed form, an independent ODE integration of the fuel, cvxpy on the split
legs' speed problem, and the JSBSim table for the power a descent needs."""

from __future__ import annotations

import math

import cvxpy as cp
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from speed_reference import polar_coefficients

from planner.analytic_performance import AnalyticPerformance
from planner.changes import DegradedPerformance
from planner.evaluate import evaluate
from planner.frank_wolfe import frank_wolfe
from planner.leg_band import leg_band
from planner.lmo import chain_polytope
from planner.mission import Costs, Mission, Node, NodeType, Subset
from planner.path_problem import freeze, path_data
from planner.plan import Leg, Plan, PlanState, Status
from planner.speed import optimise_speeds

PERF = AnalyticPerformance(idle_shaft_power_w=0.0, idle_blend_w=1e-9)
#: Maximum level speed scaled so that (analytic model, 700-900 kg) the band at 1,500 m ends
#: below the minimum speed at 3,000 m while level flight stays possible at both altitudes:
#: vmin(3000 m, 900 kg) / vmax(1500 m) = 0.624 > 0.61 > vmin / vmax at 3,000 m = 0.595.
FACTOR = 0.61
SLOW = DegradedPerformance(PERF, max_tas_factor=FACTOR)
MASSES = (900.0, 700.0)
STATE = PlanState("A", fuel_kg=250.0, mass_kg=900.0)


def _band_mps(perf, alts, masses=MASSES):
    lims = [perf.tas_limits_mps(a, m) for a in alts for m in masses]
    return max(x[0] for x in lims), min(x[1] for x in lims)


def chain(alts_m, lengths_m, *, wind=(0.0, 0.0), windows=None) -> Mission:
    """A chain A → B → … eastwards, at these altitudes, legs of these lengths."""
    x = np.concatenate([[0.0], np.cumsum(lengths_m)])
    names = [chr(ord("A") + k) for k in range(len(alts_m))]
    windows = windows or [(-math.inf, math.inf)] * len(alts_m)
    nodes = tuple(Node(nm, NodeType.LW if k == len(names) - 1 else
                       (NodeType.TOW if k == 0 else NodeType.TW),
                       (float(x[k]), 0.0, float(a)), windows[k])
                  for k, (nm, a) in enumerate(zip(names, alts_m, strict=True)))
    subsets = tuple(Subset(f"W{nm}", (nm,), True,
                           (f"W{names[k + 1]}",) if k + 1 < len(names) else ())
                    for k, nm in enumerate(names))
    return Mission(nodes, subsets, wind_mps=wind, reserve_fuel_kg=50.0,
                   costs=Costs(price=1e6, fuel_per_kg=10.0, time_per_s=1.0))


def test_descent_at_reduced_power_is_split_where_one_tas_has_no_band():
    lo, hi = _band_mps(SLOW, (3000.0, 1500.0))
    assert hi < lo  # the old intersection: no single TAS fits both ends
    ground = 100e3
    band = leg_band(3000.0, 1500.0, ground, 0.0, 0.0, SLOW, MASSES, band_margin=0.0)
    assert band is not None and band.split
    # the vertical phase: above both ends' minimum, below the top's maximum; nearest the level
    # band, that is its lowest speed (the level band lies below it)
    v_lo, _ = _band_mps(SLOW, (3000.0, 1500.0))
    top_hi = min(SLOW.tas_limits_mps(3000.0, m)[1] for m in MASSES)
    level_lo, level_hi = _band_mps(SLOW, (1500.0,))
    assert level_hi < band.vertical_tas_mps < top_hi
    assert band.vertical_tas_mps == pytest.approx(v_lo, rel=1e-12)
    # closed form: descent at 2 m/s for 1,500 m, the rest level at the level band's ends
    vert_s = 1500.0 / PERF.descent_rate_mps(v_lo, 2250.0, 900.0)
    rest_m = ground - band.vertical_tas_mps * vert_s
    assert band.lo_s == pytest.approx(vert_s + rest_m / level_hi, rel=1e-12)
    assert band.hi_s == pytest.approx(vert_s + rest_m / level_lo, rel=1e-12)


def test_one_tas_band_kept_where_it_exists():
    band = leg_band(3000.0, 1500.0, 100e3, 0.0, 0.0, PERF, MASSES, band_margin=0.0)
    lo, hi = _band_mps(PERF, (3000.0, 1500.0))
    assert not band.split
    assert (band.lo_s, band.hi_s) == pytest.approx((100e3 / hi, 100e3 / lo), rel=1e-12)


def test_no_band_where_level_flight_is_impossible_at_the_end():
    # a level band at 1,500 m empty too (maximum below the minimum there): nothing to fly
    very_slow = DegradedPerformance(PERF, max_tas_factor=0.55)
    assert _band_mps(very_slow, (1500.0,))[1] < _band_mps(very_slow, (1500.0,))[0]
    assert leg_band(3000.0, 1500.0, 100e3, 0.0, 0.0, very_slow, MASSES) is None


def test_climb_at_reduced_power_is_not_split_by_speed():
    # a climb needs more power than level flight at either end: its band stays both ends'
    assert leg_band(1500.0, 3000.0, 100e3, 0.0, 0.0, SLOW, MASSES) is None


@pytest.mark.parametrize("headwind_mps", [0.0, 8.0])
def test_evaluator_split_leg_is_the_sum_of_its_phases(headwind_mps):
    ground = 90e3
    m = chain((3000.0, 1500.0), (ground,), wind=(-headwind_mps, 0.0))
    sol = optimise_speeds(m, STATE, SLOW, (Leg(1),))
    assert sol.status is Status.OPTIMAL and np.isfinite(sol.problem.vertical_tas_mps).all()
    v_vert = float(sol.problem.vertical_tas_mps[0])
    dur = float(sol.durations_s[0])
    plan = Plan(("A", "B"), (False,), (dur,), sol.g, 0.0, (v_vert,))
    ev = evaluate(m, SLOW, STATE, plan)
    assert ev.feasible, ev.violations
    # closed form: descent at the table's 2 m/s, ground speed = TAS − headwind in each phase
    vert_s = 1500.0 / PERF.descent_rate_mps(v_vert, 2250.0, 900.0)
    level_tas = (ground - (v_vert - headwind_mps) * vert_s) / (dur - vert_s) + headwind_mps
    assert ev.leg_climb_s[0] == pytest.approx(vert_s, rel=1e-12)
    assert ev.leg_tas_mps[0] == pytest.approx(level_tas, rel=1e-9)
    assert ev.leg_vertical_tas_mps[0] == v_vert
    assert ev.duration_s == pytest.approx(dur, rel=1e-12)
    # fuel: dm/dt = −ff(phase TAS, alt, m), integrated phase after phase (scipy, tight)
    mass = STATE.mass_kg
    phases = ((vert_s, v_vert, 2250.0, -PERF.descent_rate_mps(v_vert, 2250.0, 900.0)),
              (dur - vert_s, level_tas, 1500.0, 0.0))
    burnt = []
    for span_s, tas, alt, vs in phases:
        r = solve_ivp(lambda _t, y, v=tas, a=alt, s=vs: [-float(np.asarray(
            SLOW.fuel_flow_kg_s(np.array([v]), a, y[0], s))[0])], (0.0, span_s), [mass],
            rtol=1e-11, atol=1e-9)
        burnt.append(mass - r.y[0, -1])
        mass = r.y[0, -1]
    assert ev.leg_vertical_fuel_kg[0] == pytest.approx(burnt[0], rel=1e-6)
    assert ev.leg_fuel_kg[0] == pytest.approx(sum(burnt), rel=1e-6)
    # and the optimiser's frozen model prices the same leg within its mass freeze
    assert sol.terms.fuel_kg == pytest.approx(ev.fuel_kg, rel=1e-4)


def test_evaluator_rejects_a_vertical_tas_outside_its_band():
    m = chain((3000.0, 1500.0), (90e3,))
    sol = optimise_speeds(m, STATE, SLOW, (Leg(1),))
    too_slow = float(sol.problem.vertical_tas_mps[0]) - 2.0  # below the 3,000 m minimum
    plan = Plan(("A", "B"), (False,), (float(sol.durations_s[0]),), sol.g, 0.0, (too_slow,))
    ev = evaluate(m, SLOW, STATE, plan)
    assert any("vertical-phase tas" in v for v in ev.violations), ev.violations


def _cvxpy_split(prob):
    """min c_f·fuel + c_t·ΣT over the chain box and windows, level fuel of every leg's level
    phase in closed form (A·D³/τ² + B·τ²/D, τ = T − vertical time, D = ground left), plus
    the vertical phases' constant fuel (no wind, no danger)."""
    d = prob.data
    a, b = polar_coefficients(PERF, d.alt_end_m, prob.mass_kg)
    split = np.isfinite(prob.vertical_tas_mps)
    v_vert = np.where(split, prob.vertical_tas_mps, 0.0)
    vert_s = np.where(split, prob.climb_s, 0.0)
    level_m = d.ground_m - v_vert * vert_s
    const = sum(float(PERF.fuel_flow_kg_s(np.array([v_vert[k]]), float(prob.alt_climb_m[k]),
                                          float(prob.mass_kg[k]), float(prob.vs_mps[k]))[0])
                * vert_s[k] for k in np.nonzero(split)[0])
    scale = prob.hi_s - vert_s  # level times as fractions of their upper bound (conditioning)
    tau = cp.Variable(prob.n)
    t = cp.multiply(scale, tau) + vert_s
    fuel = cp.sum(cp.multiply(a * level_m**3 / scale**2, cp.power(tau, -2))
                  + cp.multiply(b * scale**2 / level_m, cp.power(tau, 2))) + const
    cum = cp.cumsum(t)
    cons = [tau >= (prob.lo_s - vert_s) / scale, tau <= 1.0]
    for j in range(prob.n):
        if np.isfinite(d.window_lo_s[j]):
            cons.append(cum[j] >= d.window_lo_s[j])
        if np.isfinite(d.window_hi_s[j]):
            cons.append(cum[j] <= d.window_hi_s[j])
    pr = cp.Problem(cp.Minimize(prob.fuel_cost_per_kg * fuel + prob.time_cost_per_s * cp.sum(t)),
                    cons)
    pr.solve(solver=cp.CLARABEL, tol_gap_abs=1e-9, tol_gap_rel=1e-9, tol_feas=1e-9)
    return pr.value, pr.status


@pytest.mark.parametrize("seed", range(6))
def test_fw_matches_cvxpy_on_split_legs(seed):
    rng = np.random.default_rng(seed)
    n_high, n_low = int(rng.integers(1, 3)), int(rng.integers(1, 3))
    alts = [3000.0] * (n_high + 1) + [1500.0] * n_low
    lengths = rng.uniform(40e3, 90e3, size=len(alts) - 1)
    t_mean = np.cumsum(lengths) / 38.0
    windows = [(-math.inf, math.inf)] + [
        (c * 0.98, c * 1.03) if rng.random() < 0.5 else (-math.inf, math.inf) for c in t_mean]
    m = chain(tuple(alts), tuple(lengths), windows=windows)
    m = m.__class__(m.nodes, m.subsets, reserve_fuel_kg=50.0,
                    costs=Costs(price=1e6, fuel_per_kg=float(rng.uniform(20, 400)),
                                time_per_s=float(rng.uniform(0.02, 1.0))))
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    data = path_data(m, STATE, legs)
    prob, status = freeze(data, m, STATE, SLOW, None)
    assert status is Status.OPTIMAL
    assert np.isfinite(prob.vertical_tas_mps).sum() == 1  # the one descent is split
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    ref_value, ref_status = _cvxpy_split(prob)
    if poly is None:
        assert ref_status == "infeasible"
        return
    res = frank_wolfe(prob, poly, gap_rel_tol=1e-9)
    assert ref_status == "optimal"
    assert abs(res.value - ref_value) <= 1e-4 * abs(ref_value), (res.value, ref_value)
    assert res.value - ref_value <= res.gap + 1e-6 * abs(ref_value)


def test_descent_needs_less_power_than_level_flight_at_its_top():
    """The descent band's maximum is the top's maximum level speed: on the JSBSim table, a
    2.5 m/s descent at any altitude down to 1,500 m from a 3,000 m top needs less shaft power
    than level flight at the top at the same TAS, over the band and the masses flown."""
    from aircraft.performance import NOMINAL_DESCENT_RATE_MPS, PerformanceTable

    table = PerformanceTable()
    for mass in (746.0, 900.0, 1016.0):
        lo, hi = table.tas_limits_mps(3000.0, mass)
        tas = np.linspace(lo, hi, 12)
        at_top = np.asarray(table.shaft_power_w(tas, 3000.0, mass, 0.0))
        for alt in (1500.0, 2000.0, 2500.0, 3000.0):
            descending = np.asarray(table.shaft_power_w(tas, alt, mass,
                                                        -NOMINAL_DESCENT_RATE_MPS))
            assert np.all(descending < at_top), (mass, alt, descending - at_top)
