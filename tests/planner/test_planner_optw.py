"""OPTW reader on a file written here, scores checked by brute force over all routes."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from planner.optw import read_optw


def write_instance(path, rng, n=6):
    lines = [f"1 {n} {n} 1", "0 0"]
    lines.append("0 50.0 50.0 0 0 0 0 0 200")
    for i in range(1, n + 1):
        x, y = rng.uniform(0, 100, 2)
        o = rng.uniform(0, 80)
        lines.append(f"{i} {x:.1f} {y:.1f} 5 {int(rng.integers(1, 30))} 1 1 1 {o:.0f} "
                     f"{o + rng.uniform(20, 120):.0f}")
    path.write_text("\n".join(lines) + "\n")


def test_reader_and_brute_force_score(tmp_path):
    rng = np.random.default_rng(1)
    f = tmp_path / "toy.txt"
    write_instance(f, rng)
    inst = read_optw(f)
    assert inst.xy.shape == (7, 2) and inst.time_budget == 200.0
    tt = inst.travel_times()
    assert np.all(tt * 10 == np.floor(tt * 10)) and np.all(np.diag(tt) == 0)
    best = 0.0
    for r in range(1, 7):
        for route in itertools.permutations(range(1, 7), r):
            score, ok = inst.route_score(list(route))
            if ok:
                best = max(best, score)
    assert best > 0  # some customer is reachable in this toy instance
    assert inst.route_score([1, 1])[1] is False


def test_reader_rejects_bad_lines(tmp_path):
    f = tmp_path / "bad.txt"
    f.write_text("1 1 1 1\n0 0\n0 0 0 0 0 0 0 100\n1 x 1 1 1 1 1 0 10\n")
    with pytest.raises(ValueError, match=r"bad.txt:4:2: x: not a number"):
        read_optw(f)


@pytest.mark.parametrize("seed", range(25))
def test_solver_reaches_the_dynamic_programme_optimum(tmp_path, seed):
    """F + ILS + tree search on random 5–9 customer instances against the exact subset DP,
    the returned route re-scored independently by OptwInstance.route_score."""
    from planner.optw_solver import exact_optw, solve_optw

    rng = np.random.default_rng(1000 + seed)
    f = tmp_path / "r.txt"
    write_instance(f, rng, n=int(rng.integers(5, 10)))
    inst = read_optw(f)
    res = solve_optw(inst, budget_s=None, budget_nodes=20_000, seed=seed)
    score, ok = inst.route_score(list(res.route))
    assert ok and score == res.profit
    assert res.optimal  # the tree search finished within the node budget
    assert res.profit == exact_optw(inst)
    assert res.first_profit <= res.profit


def test_dynamic_programme_matches_brute_force(tmp_path):
    from planner.optw_solver import exact_optw

    rng = np.random.default_rng(3)
    f = tmp_path / "b.txt"
    write_instance(f, rng, n=6)
    inst = read_optw(f)
    best = max((inst.route_score(list(r))[0] for k in range(0, 7)
                for r in itertools.permutations(range(1, 7), k) if inst.route_score(list(r))[1]),
               default=0.0)
    assert exact_optw(inst) == best
