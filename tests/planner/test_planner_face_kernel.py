"""The compiled face Frank-Wolfe (`planner.face_kernel`) against its Python reference
(`planner.face_fw` with compiled=False) on random frozen problems of the JSBSim table (windows,
danger zones, wind, split legs, a binding fuel limit through optimise_speeds), its parts
against theirs (objective, LMO, feasible start), and against cvxpy. The first test that calls
the kernel pays its compilation (or its load from __pycache__) once per worker."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from planner_fixtures import random_chain_mission
from speed_reference import cvxpy_tangent_reference, leg_tangents

import planner.face_fw as face_fw
import planner.speed_eval as speed_eval
from aircraft.performance import PerformanceTable
from planner.changes import DegradedPerformance
from planner.face_fw import face_frank_wolfe
from planner.lmo import chain_polytope, feasible_near, linear_minimiser
from planner.mission import Costs, Mission, Node, NodeType, Subset
from planner.path_problem import freeze, path_data
from planner.plan import Leg, PlanState, Status
from planner.speed import optimise_speeds
from planner.speed_eval import FrozenObjective

STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
TOL = 1e-9


@pytest.fixture(scope="module")
def table() -> PerformanceTable:
    return PerformanceTable()


def _kernel():
    from planner import face_kernel
    return face_kernel


def _problem(rng, perf, *, zones: int, windows: bool, wind: bool, n_legs: int = 10):
    m = random_chain_mission(rng, n_legs=n_legs, zones=zones, windows=windows)
    w = (float(rng.uniform(-8, 8)), float(rng.uniform(-8, 8))) if wind else (0.0, 0.0)
    m = dataclasses.replace(m, wind_mps=w, costs=Costs(
        price=1e6, fuel_per_kg=float(rng.uniform(20, 400)), time_per_s=float(rng.uniform(0.02, 1))))
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    data = path_data(m, STATE, legs)
    prob, status = freeze(data, m, STATE, perf, None)
    assert status is Status.OPTIMAL
    return m, legs, prob, chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s,
                                         data.window_hi_s)


def _held(poly, x, tol_s: float = 1e-6) -> set:
    """Arrival windows (indices) the durations x hold at a bound."""
    cum = np.cumsum(x)
    return set(np.flatnonzero((np.abs(cum - poly.arr_lo_s) <= tol_s)
                              | (np.abs(cum - poly.arr_hi_s) <= tol_s)).tolist())


def _agree(prob, poly, **kw):
    """Both solvers from the same start: the compiled one ran (its objective packed), both
    certify their values alike, the values agree within the gaps, durations and held windows
    agree."""
    ev = FrozenObjective(prob)
    kw = dict(gap_rel_tol=TOL, max_iter=100, **kw)  # (one case zigzags to any limit in both)
    c = face_frank_wolfe(prob, poly, objective=ev, compiled=True, **kw)
    assert ev.kernel_data() is not None and ev.evaluations > 0
    p = face_frank_wolfe(prob, poly, objective=FrozenObjective(prob), compiled=False, **kw)
    scale = max(1.0, abs(p.value))
    # each certifies its value as well as the other (both stop at the tolerance, or both
    # stall at one point: the FW step found no decrease at machine precision)
    assert c.gap <= max(TOL * scale, 1.01 * p.gap) and p.gap <= max(TOL * scale, 1.01 * c.gap)
    assert abs(c.value - p.value) <= max(c.gap, p.gap) + 1e-12 * scale, (c.value, p.value)
    np.testing.assert_allclose(c.durations_s, p.durations_s, rtol=0, atol=1e-3)
    assert _held(poly, c.durations_s) == _held(poly, p.durations_s)
    assert c.fuel_kg == pytest.approx(p.fuel_kg, rel=1e-6)
    return c, p


def test_kernel_tolerances_are_the_reference_ones():
    k = _kernel()  # its constants are compiled in: they must be the Python solver's
    assert (k._ARMIJO, k._BACKTRACKS, k._ACTIVE_REL) == (
        face_fw._ARMIJO, face_fw._BACKTRACKS, face_fw._ACTIVE_REL)


@pytest.mark.parametrize("seed", range(12))
def test_compiled_and_python_solvers_agree(table, seed):
    rng = np.random.default_rng(1300 + seed)
    _, _, prob, poly = _problem(rng, table, zones=int(seed % 3), windows=seed % 4 != 3,
                                wind=seed % 2 == 1)
    if poly is None:
        return
    _agree(prob, poly)  # cold: the separable start
    _agree(prob, poly, start_s=rng.uniform(prob.lo_s, prob.hi_s))
    _agree(prob, poly, start_s=0.5 * (prob.lo_s + prob.hi_s), fuel_multiplier=50.0)


def test_kernel_objective_is_the_frozen_objective(table):
    """The kernel's evaluation (value, gradient, floored Hessian diagonal, fuel, each leg's
    fuel) against FrozenObjective's Python evaluation, with wind and danger."""
    k = _kernel()
    rng = np.random.default_rng(7)
    _, _, prob, _ = _problem(rng, table, zones=2, windows=False, wind=True)
    ev = FrozenObjective(prob)
    legs, scal, knots, kp, derivs = ev.kernel_data()
    pre, calm, danger, const = k._prepare(legs, scal, knots, kp, derivs)
    assert danger and not calm
    n = prob.n
    for _ in range(5):
        x = rng.uniform(prob.lo_s, prob.hi_s)
        mu = float(rng.uniform(0.0, 50.0))
        g, h = np.empty(n), np.empty(n)
        f, fuel = k._evaluate(x, mu, True, pre, calm, danger, const, scal, knots, kp, derivs,
                              g, h, np.empty((3, n)))
        f_ref, g_ref, fuel_ref, h_ref = ev.evaluate(x, mu)
        assert f == pytest.approx(f_ref, rel=1e-13)
        assert fuel == pytest.approx(fuel_ref, rel=1e-13)
        np.testing.assert_allclose(g, g_ref, rtol=1e-11, atol=1e-13 * np.abs(g_ref).max())
        np.testing.assert_allclose(h, h_ref, rtol=1e-10)
        np.testing.assert_allclose(ev.leg_fuel_kg(x), ev._fuel(x)[0], rtol=1e-13)  # compiled


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 12))
def test_kernel_lmo_and_start_are_the_reference_ones(seed, n):
    """The kernel's LMO and feasible point against planner.lmo's, on random chain polytopes
    (the same operations in the same order: the same vertices)."""
    k = _kernel()
    rng = np.random.default_rng(seed)
    lo = rng.uniform(50.0, 500.0, n)
    hi = lo + rng.uniform(0.0, 300.0, n) * (rng.random(n) < 0.9)
    mid = np.cumsum(0.5 * (lo + hi))
    wl = np.where(rng.random(n) < 0.4, mid - rng.uniform(0, 200, n), -np.inf)
    wh = np.where(rng.random(n) < 0.4, mid + rng.uniform(0, 200, n), np.inf)
    poly = chain_polytope(lo, hi, wl, wh)
    if poly is None:
        return
    c = rng.normal(size=n)
    out, scratch = np.empty(n), (np.empty(n + 2), np.empty(n + 2))
    k._lmo(c, lo, hi, poly.arr_lo_s, poly.arr_hi_s, poly.box_only, out, *scratch)
    np.testing.assert_array_equal(out, linear_minimiser(poly, c))
    target = rng.uniform(lo - 10.0, hi + 10.0)
    np.testing.assert_array_equal(
        k._feasible_near(lo, hi, poly.arr_lo_s, poly.arr_hi_s, poly.box_only, target, 1e-3),
        feasible_near(poly, target))


def _split_chain(rng) -> Mission:
    """A chain at 3,000 m then 1,500 m whose descent the degraded table splits (its maximum
    level speed at the bottom below the minimum at the top), windows on some nodes."""
    n_high, n_low = int(rng.integers(1, 3)), int(rng.integers(2, 4))
    alts = [3000.0] * (n_high + 1) + [1500.0] * n_low
    x = np.concatenate([[0.0], np.cumsum(rng.uniform(40e3, 90e3, size=len(alts) - 1))])
    names = [chr(ord("A") + k) for k in range(len(alts))]
    nodes = []
    for k, (nm, a) in enumerate(zip(names, alts, strict=True)):
        win = (-np.inf, np.inf)
        if k and rng.random() < 0.5:
            c = x[k] / 38.0
            win = (0.98 * c, 1.03 * c)
        kind = NodeType.TOW if k == 0 else (NodeType.LW if k == len(alts) - 1 else NodeType.TW)
        nodes.append(Node(nm, kind, (float(x[k]), 0.0, a), win))
    subsets = tuple(Subset(f"W{nm}", (nm,), True, (f"W{names[k + 1]}",) if k + 1 < len(names)
                           else ()) for k, nm in enumerate(names))
    return Mission(tuple(nodes), subsets, reserve_fuel_kg=50.0, costs=Costs(
        price=1e6, fuel_per_kg=float(rng.uniform(20, 400)), time_per_s=float(rng.uniform(0.02, 1))))


@pytest.mark.parametrize("seed", range(4))
def test_compiled_and_python_solvers_agree_on_split_legs(table, seed):
    """A degraded table (after a failure: maximum speed, flow factor, a leak), whose curves
    give the kernel their scaled pieces, splits the descent of the chain."""
    slow = DegradedPerformance(table, max_tas_factor=0.66, fuel_flow_factor=1.1,
                               extra_flow_kg_s=2e-4)  # and a leak
    rng = np.random.default_rng(1400 + seed)
    m = _split_chain(rng)
    state = PlanState("A", fuel_kg=250.0, mass_kg=900.0)
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    data = path_data(m, state, legs)
    prob, status = freeze(data, m, state, slow, None)
    assert status is Status.OPTIMAL
    assert np.isfinite(prob.vertical_tas_mps).sum() == 1  # the descent is split
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    if poly is None:
        return
    _agree(prob, poly)
    _agree(prob, poly, start_s=rng.uniform(prob.lo_s, prob.hi_s))


@pytest.mark.parametrize("seed", range(4))
def test_fuel_slope_is_the_reference_one(table, seed):
    """d fuel/d μ of the in-face optimum (the fuel multiplier's Newton step), compiled and in
    Python, at solved points holding windows and bounds."""
    rng = np.random.default_rng(1450 + seed)
    _, _, prob, poly = _problem(rng, table, zones=int(seed % 2), windows=True, wind=True)
    if poly is None:
        return
    ev = FrozenObjective(prob)
    for mu in (0.0, 80.0):
        r = face_frank_wolfe(prob, poly, objective=ev, fuel_multiplier=mu, gap_rel_tol=TOL)
        c = face_fw.fuel_slope(ev, poly, r.durations_s, r.curvature, mu, compiled=True)
        p = face_fw.fuel_slope(ev, poly, r.durations_s, r.curvature, mu, compiled=False)
        assert c < 0.0 and c == pytest.approx(p, rel=1e-10)


@pytest.mark.parametrize("seed", range(3))
def test_binding_fuel_limit_through_optimise_speeds(table, seed, monkeypatch):
    """optimise_speeds with a fuel limit below the free optimum's fuel (its multiplier by
    Newton's method on the fuel): the compiled and the Python inner solver give the same
    durations, multiplier and g."""
    rng = np.random.default_rng(1500 + seed)
    m, legs, _, _ = _problem(rng, table, zones=int(seed % 2), windows=True, wind=True)
    free = optimise_speeds(m, STATE, table, legs, gap_rel_tol=TOL)
    if free.status is not Status.OPTIMAL:
        return
    state = dataclasses.replace(STATE, fuel_kg=0.995 * free.terms.fuel_kg + m.reserve_fuel_kg)
    kw = dict(gap_rel_tol=TOL, fuel_tol_kg=1e-6)
    c = optimise_speeds(m, state, table, legs, **kw)
    monkeypatch.setattr(speed_eval, "COMPILED", False)
    p = optimise_speeds(m, state, table, legs, **kw)
    assert c.status is p.status is Status.OPTIMAL
    assert c.fuel_multiplier > 0 and c.fuel_multiplier == pytest.approx(p.fuel_multiplier,
                                                                        rel=1e-4)
    assert c.g == pytest.approx(p.g, rel=1e-9)
    np.testing.assert_allclose(c.durations_s, p.durations_s, rtol=0, atol=1e-2)


@pytest.mark.parametrize("seed", range(3))
def test_compiled_solver_matches_cvxpy(table, seed):
    """cvxpy on 256 tangents per leg (its value a lower bound up to PCHIP's wiggles, as in
    test_planner_speed_fast): a free problem and one with a binding arrival window."""
    rng = np.random.default_rng(1600 + seed)
    _, _, prob, poly = _problem(rng, table, zones=0, windows=True, wind=seed == 1)
    if poly is None:
        return
    ev = FrozenObjective(prob)
    res = face_frank_wolfe(prob, poly, objective=ev, compiled=True, gap_rel_tol=TOL)
    assert ev.kernel_data() is not None
    lb, _, status = cvxpy_tangent_reference(prob, leg_tangents(prob, 256))
    assert status == "optimal"
    assert res.value - lb <= 2e-6 * abs(lb), (res.value, lb)
    assert lb - res.value <= 3e-5 * abs(lb), (res.value, lb)


def _random_split(table, seed):
    """The review's random problems on split chains (`_split_chain`, a degraded table, wind
    half the time) and their starts: the separable one, a random one, one on mixed bounds,
    all low, all high."""
    rng = np.random.default_rng(seed)
    perf = DegradedPerformance(table, max_tas_factor=float(rng.uniform(0.6, 0.9)),
                               fuel_flow_factor=float(rng.uniform(0.9, 1.5)),
                               extra_flow_kg_s=float(rng.uniform(0, 5e-4)))
    m = _split_chain(rng)
    if rng.random() < 0.5:
        m = dataclasses.replace(m, wind_mps=(float(rng.uniform(-8, 8)),
                                             float(rng.uniform(-8, 8))))
    state = PlanState("A", fuel_kg=250.0, mass_kg=900.0)
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    data = path_data(m, state, legs)
    prob, _ = freeze(data, m, state, perf, None)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    lo, hi = prob.lo_s, prob.hi_s
    sel = rng.integers(0, 3, prob.n)
    starts = [(None, 0.0), (rng.uniform(lo, hi), 0.0),
              (np.where(sel == 0, lo, np.where(sel == 1, hi, rng.uniform(lo, hi))),
               float(rng.uniform(0, 100))),
              (lo.copy(), 0.0), (hi.copy(), float(rng.uniform(0, 100)))]
    return prob, poly, starts


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize(("seed", "start"), [(5, 2), (80, 4), (2465, 1)])
def test_rounding_in_a_held_face_does_not_block_the_newton_step(table, seed, start, compiled):
    """A held window whose segment's free durations have a zero Newton step up to rounding (a
    1e-13 s component pointing out of the window, or out of a bound), or a leg whose priced
    gradient is zero up to rounding, used to block every Newton step (ratio test α = 0): the
    FW steps then crawled and 100 iterations ended at gaps up to 1e5 times the tolerance, on
    one side or the other depending on the rounding. Both solvers now converge."""
    prob, poly, starts = _random_split(table, seed)
    start_s, mu = starts[start]
    r = face_frank_wolfe(prob, poly, objective=FrozenObjective(prob), compiled=compiled,
                         start_s=start_s, fuel_multiplier=mu, gap_rel_tol=TOL, max_iter=100)
    assert r.gap <= TOL * max(1.0, abs(r.value)), (r.gap, r.iterations)
