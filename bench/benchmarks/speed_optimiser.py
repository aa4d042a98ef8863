"""Benchmark (not a test) of one 10-leg speed optimisation on the JSBSim performance table:
`python -m bench.benchmarks.speed_optimiser` prints one JSON object.

The problem timed: the 10-leg path TOW ENU1 TW1 ENO10 EXO10 TW2 ENO20 EXO20 TW1 EXU1 LW1 of
tests/planner/data/paper_size.toml (its aircraft, payload 150 kg, fuel 250 kg with a 20 kg
reserve: the fuel limit, 230 kg, does not bind) on `PerformanceTable` (the JSBSim-derived
table), with its danger zones removed (the cvxpy reference cannot express the concave survival
terms) and an arrival window on ENO20 that binds: at most 97 % of the arrival time the
unconstrained optimum has there. It is frozen once (`planner.path_problem.freeze`, mid-band
reference: masses and climb times fixed), then solved from scratch by:

- `fw_10leg_us`: Frank-Wolfe with in-face Newton steps (`planner.face_fw`, the default of
  `optimise_speeds`) as it runs by default, compiled (`planner.face_kernel`: the whole solve
  in one numba call), cold (no warm start: its own separable start), to a Frank-Wolfe gap of
  1e-6 · |g|, its evaluator's set-up (`planner.speed_eval.FrozenObjective` and the packing of
  its arrays for the kernel) included, the freeze (masses, climbs, bands and the table's
  curves for the legs' phases) not. Warmed: the kernel's compilation (or its load from the
  cache) is paid before the timer, by the runs below, and timed apart;
- `fw_10leg_python_us`: the same solve on the Python reference path (compiled=False), its
  evaluator's Python set-up included;
- `fw_kernel_compile_s`: the kernel's one-off compilation, the first calls of its three entry
  points (the solve, the fuel multiplier's slope, the leg fuel) in a fresh process with an
  empty numba cache (a temporary NUMBA_CACHE_DIR); `fw_kernel_cached_load_s`: the same first
  calls in a second fresh process on that cache (what a `bench run` pays once);
  `numba_import_s`: numba's import in that process, not in the first call's figure (the
  three: wall s, one run each, in subprocesses);
- `fw_10leg_solve_us`: the compiled solve with the evaluator already built and packed (as
  `optimise_speeds` reuses it across its fuel-multiplier solves);
- `fw_10leg_warm_us`: the cold figure's solve, set-up included, warm-started from the 9-leg
  parent's durations plus the new leg at the parent's last TAS (the search's former start);
- `fw_10leg_warm_arc_us`: the same with the new leg at its arc's own best TAS, as the search
  now starts it (`planner.speed`, the arc cache; its one-off computation not timed);
- `fw_atoms_10leg_us`: the atom-keeping Frank-Wolfe (`planner.frank_wolfe`, pairwise), cold;
- `fw_10leg_fuel_bound_us`: the cold face solve with the fuel limit set to 99 % of the fuel
  of the optimum above, so that it binds (its multiplier by Newton's method on the fuel,
  `planner.speed`);
- `cvxpy_10leg_us`: cvxpy (Clarabel, tolerances 1e-9) on the same frozen problem, each leg's
  fuel the maximum of 64 tangents of the table's leg fuel across its duration box (tangents
  computed outside the timer), with the same window and fuel limit;
- `optimise_speeds_10leg_us`: the whole `optimise_speeds` call as the search makes it
  (freeze, solve, refreezes; parent warm start, arc cache warm).

Each figure is the median over `repeats` calls, all in the same run, and `*_min_us` the
fastest call (on a shared, loaded machine the minimum is the better estimate of the cost);
`*_g` and gaps show that the solvers agree (cvxpy's value is a lower bound: tangents
under-estimate a convex fuel); `cvxpy_over_fw` is cvxpy's median over the default (compiled)
solve's, `fw_python_over_compiled` the Python path's over the compiled one's.
"""

from __future__ import annotations

import dataclasses
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from aircraft.performance import PerformanceTable
from bench.commands.options import load_scenario_input
from bench.scenario.mission import build_mission, initial_state, planning_performance
from planner.face_fw import face_frank_wolfe
from planner.frank_wolfe import frank_wolfe
from planner.lmo import chain_polytope
from planner.path_problem import freeze, path_data
from planner.plan import Leg
from planner.speed import optimise_speeds
from planner.speed_eval import FrozenObjective

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "tests" / "planner" / "data" / "paper_size.toml"
PATH = ("ENU1", "TW1", "ENO10", "EXO10", "TW2", "ENO20", "EXO20", "TW1", "EXU1", "LW1")
WINDOW_NODE = 5  # leg index of ENO20's arrival
WINDOW_FRACTION = 0.97
GAP_REL_TOL = 1e-6
TANGENTS = 64


def _times_us(fn, repeats: int) -> tuple[float, float]:
    """(median, minimum) wall time of fn() over `repeats` calls, µs."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e6 * statistics.median(times), 1e6 * min(times)


def _problem():
    """(mission, state, perf, legs, frozen problem, polytope) of the timed problem."""
    sc = load_scenario_input(SCENARIO)
    perf = planning_performance(sc, PerformanceTable(payload_kg=sc.payload_kg))
    mission = dataclasses.replace(build_mission(sc, perf), zones=())
    state = initial_state(sc)
    legs = tuple(Leg(mission.index[i]) for i in PATH)
    free = optimise_speeds(mission, state, perf, legs, gap_rel_tol=1e-10)
    arrival = float(np.cumsum(free.durations_s)[WINDOW_NODE])
    node = mission.nodes[legs[WINDOW_NODE].node]
    nodes = list(mission.nodes)
    nodes[legs[WINDOW_NODE].node] = dataclasses.replace(
        node, window_s=(-np.inf, state.time_s + WINDOW_FRACTION * arrival))
    mission = dataclasses.replace(mission, nodes=tuple(nodes))
    data = path_data(mission, state, legs)
    prob, _ = freeze(data, mission, state, perf, None)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    return mission, state, perf, legs, prob, poly


_FIRST_CALL = """
import json, time
import planner.face_fw as face_fw
import planner.speed_eval as speed_eval
from bench.benchmarks.speed_optimiser import GAP_REL_TOL, _problem
speed_eval.COMPILED = False  # the problem set up on the Python path: nothing compiled yet
prob, poly = _problem()[4:]
t0 = time.perf_counter()
import numba  # noqa: F401
t1 = time.perf_counter()
ev = speed_eval.FrozenObjective(prob)
r = face_fw.face_frank_wolfe(prob, poly, gap_rel_tol=GAP_REL_TOL, objective=ev, compiled=True)
face_fw.fuel_slope(ev, poly, r.durations_s, r.curvature, 0.0, compiled=True)
speed_eval.COMPILED = True
ev.leg_fuel_kg(r.durations_s)
print(json.dumps({"import_s": t1 - t0, "first_call_s": time.perf_counter() - t1}))
"""


def kernel_first_calls() -> dict:
    """The kernel's compilation and its cached load (module docstring), each the first
    compiled call of a fresh Python process, on a numba cache of their own."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        runs = [json.loads(subprocess.run(
            [sys.executable, "-c", _FIRST_CALL], env=env, cwd=ROOT, check=True,
            capture_output=True, text=True).stdout) for _ in range(2)]
    return {"fw_kernel_compile_s": runs[0]["first_call_s"],
            "fw_kernel_cached_load_s": runs[1]["first_call_s"],
            "numba_import_s": runs[1]["import_s"]}


def measure(repeats: int = 200) -> dict:
    """The figures described in the module docstring (µs, medians), and the optima found."""
    sys.path.insert(0, str(ROOT / "tests" / "planner"))
    from speed_reference import cvxpy_tangent_reference, leg_tangents

    mission, state, perf, legs, prob, poly = _problem()

    first_calls = kernel_first_calls()

    def face():
        return face_frank_wolfe(prob, poly, gap_rel_tol=GAP_REL_TOL,
                                objective=FrozenObjective(prob))

    def face_python():
        return face_frank_wolfe(prob, poly, gap_rel_tol=GAP_REL_TOL,
                                objective=FrozenObjective(prob), compiled=False)

    built = FrozenObjective(prob)

    def face_solve():
        return face_frank_wolfe(prob, poly, gap_rel_tol=GAP_REL_TOL, objective=built)

    res = face()
    res_python = face_python()
    parent = optimise_speeds(mission, state, perf, legs[:-1], gap_rel_tol=1e-5)
    v = float(parent.terms.tas_mps[-1])
    d = prob.data
    gs = d.along_mps[-1] + np.sqrt(max(v * v - d.cross_mps[-1] ** 2, 1.0))
    warm = np.append(parent.durations_s, d.ground_m[-1] / gs)
    # as the search now starts it: the new leg at its arc's own best TAS (the arc cache's)
    from planner.speed import _own_optimum_s
    warm_arc = warm.copy()
    warm_arc[-1] = _own_optimum_s(prob, len(warm) - 1)

    def face_warm_arc():
        return face_frank_wolfe(prob, poly, start_s=warm_arc, gap_rel_tol=GAP_REL_TOL,
                                objective=FrozenObjective(prob))

    res_warm_arc = face_warm_arc()

    def face_warm():
        return face_frank_wolfe(prob, poly, start_s=warm, gap_rel_tol=GAP_REL_TOL,
                                objective=FrozenObjective(prob))

    res_warm = face_warm()

    def atoms():
        return frank_wolfe(prob, poly, variant="pairwise", gap_rel_tol=GAP_REL_TOL)

    res_atoms = atoms()
    tight = dataclasses.replace(prob, fuel_budget_kg=0.99 * res.fuel_kg)

    def fuel_bound():
        from planner.speed import _fuel_newton
        ev = FrozenObjective(tight)
        r0 = face_frank_wolfe(tight, poly, gap_rel_tol=GAP_REL_TOL, objective=ev)
        best, mu, _ = _fuel_newton(tight, poly, ev, r0, GAP_REL_TOL, 500, 1e-4)
        return best, mu

    res_fuel, mu_fuel = fuel_bound()
    tangents = leg_tangents(prob, TANGENTS)
    tangents_tight = leg_tangents(tight, TANGENTS)
    cvx_value = cvxpy_tangent_reference(prob, tangents, fuel_budget_kg=prob.fuel_budget_kg)[0]
    cvx_fuel_value = cvxpy_tangent_reference(tight, tangents_tight,
                                             fuel_budget_kg=tight.fuel_budget_kg)[0]
    cache: dict = {}
    optimise_speeds(mission, state, perf, legs, parent=parent, cache=cache, gap_rel_tol=1e-5)
    cvx_repeats = max(5, repeats // 20)
    timed = {
        "fw_10leg": (face, repeats),
        "fw_10leg_python": (face_python, repeats),
        "fw_10leg_solve": (face_solve, repeats),
        "fw_10leg_warm": (face_warm, repeats),
        "fw_10leg_warm_arc": (face_warm_arc, repeats),
        "fw_atoms_10leg": (atoms, max(5, repeats // 4)),
        "fw_10leg_fuel_bound": (fuel_bound, max(5, repeats // 4)),
        "cvxpy_10leg": (lambda: cvxpy_tangent_reference(
            prob, tangents, fuel_budget_kg=prob.fuel_budget_kg), cvx_repeats),
        "optimise_speeds_10leg": (lambda: optimise_speeds(
            mission, state, perf, legs, parent=parent, cache=cache, gap_rel_tol=1e-5),
            max(5, repeats // 4)),
    }
    out = {}
    for name, (fn, reps) in timed.items():
        out[f"{name}_us"], out[f"{name}_min_us"] = _times_us(fn, reps)
    out.update({
        "fw_iterations": res.iterations,
        "fw_warm_iterations": res_warm.iterations,
        "fw_warm_arc_iterations": res_warm_arc.iterations,
        "fw_warm_arc_g": res_warm_arc.value,
        "fw_atoms_iterations": res_atoms.iterations,
        "fw_g": res.value,
        "fw_gap": res.gap,
        "fw_python_iterations": res_python.iterations,
        "fw_python_g": res_python.value,
        "fw_python_gap": res_python.gap,
        "fw_warm_g": res_warm.value,
        "fw_atoms_g": res_atoms.value,
        "cvxpy_g_lower_bound": cvx_value,
        "fw_fuel_bound_g": res_fuel.value - mu_fuel * res_fuel.fuel_kg,  # g, not g + mu fuel
        "cvxpy_fuel_bound_g_lower_bound": cvx_fuel_value,
        "repeats": repeats,
    })
    out["cvxpy_over_fw"] = out["cvxpy_10leg_us"] / out["fw_10leg_us"]
    out["cvxpy_over_fw_min"] = out["cvxpy_10leg_min_us"] / out["fw_10leg_min_us"]
    out["fw_python_over_compiled"] = out["fw_10leg_python_us"] / out["fw_10leg_us"]
    out.update(first_calls)
    return out


def main() -> None:
    """Print the measurement as one JSON object."""
    print(json.dumps(measure(), indent=1))


if __name__ == "__main__":
    main()
