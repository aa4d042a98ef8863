"""Travel-time truncation per instance family: 2 decimals for the Cordeau-based `pr` sets, 1 for
the Solomon-based ones; routes checked by OptwInstance.route_score, optima by the subset DP."""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from planner.optw import family_decimals, read_optw
from planner.optw_solver import solve_optw

DATA = Path(__file__).parent / "data"
OPTIMA = tomllib.loads((DATA / "optw_optima.toml").read_text())
PR_FILES = sorted(DATA.glob("optw_pr*.txt"))


@pytest.mark.parametrize(("name", "want"), [
    ("pr01", 2), ("pr20", 2), ("PR07", 2), ("optw_pr12", 2), ("c101", 1), ("c201", 1),
    ("r101", 1), ("r208", 1), ("rc105", 1), ("rc208", 1), ("optw_r14", 1), ("optw_c100", 1),
    ("print", 1), ("pr", 1)])
def test_family_from_name(name, want):
    assert family_decimals(name) == want


def test_pr_instances_are_read_as_two_decimals():
    assert PR_FILES
    for f in PR_FILES:
        assert read_optw(f).decimals == 2


@pytest.mark.parametrize("f", PR_FILES, ids=lambda f: f.stem)
@pytest.mark.parametrize("budget", [{"budget_s": 0.3}, {"budget_s": None, "budget_nodes": 3000}])
def test_pr_routes_feasible_at_two_decimals_and_never_above_optimum(f, budget):
    inst = read_optw(f)
    res = solve_optw(inst, **budget)
    assert res.decimals == 2
    score, ok = inst.route_score(list(res.route), decimals=2)
    assert ok and score == res.profit
    if inst.name in OPTIMA:
        rec = OPTIMA[inst.name]
        assert rec["decimals"] == 2
        assert res.profit <= rec["optimum"]


def test_the_one_decimal_rule_would_beat_the_proven_optimum():
    """The defect the per-family default removes: on optw_pr12 the 1-decimal optimum is above the
    2-decimal one and its route is infeasible at 2 decimals (so the test above can fail)."""
    inst = read_optw(DATA / "optw_pr12.txt")
    opt = OPTIMA["optw_pr12"]["optimum"]
    res1 = solve_optw(inst, budget_s=None, budget_nodes=20_000, decimals=1)
    assert res1.profit > opt and not inst.route_score(list(res1.route), decimals=2)[1]
    res2 = solve_optw(inst, budget_s=None, budget_nodes=20_000)
    assert res2.optimal and res2.profit == opt


def exhaustive_best(inst, decimals: int) -> float:
    """Best score over every route (depth-first, a prefix dropped once it misses a window: later
    customers cannot make it meet it again), each route checked by route_score; DP-independent."""
    n = len(inst.profit) - 1
    tt = inst.travel_times(decimals=decimals)
    best = 0.0

    def rec(route: list[int], t: float) -> None:
        nonlocal best
        score, ok = inst.route_score(route, decimals=decimals)
        if ok:
            best = max(best, score)
        last = route[-1] if route else 0
        for j in range(1, n + 1):
            if j in route:
                continue
            s = max(t + inst.service[last] + tt[last, j], inst.open_t[j])
            if s <= inst.close_t[j] + 1e-9:
                rec([*route, j], s)

    rec([], 0.0)
    return best


@pytest.mark.parametrize("name", sorted(OPTIMA))
def test_recorded_optima_match_exhaustive_search(name):
    inst = read_optw(DATA / f"{name}.txt")
    assert OPTIMA[name]["decimals"] == inst.decimals
    assert exhaustive_best(inst, inst.decimals) == OPTIMA[name]["optimum"]


def test_decimals_parameter_and_cli_flag(tmp_path):
    f = DATA / "optw_r14.txt"
    inst = read_optw(f)
    for dec in (0, 1, 2, 3):
        res = solve_optw(inst, budget_s=None, budget_nodes=500, decimals=dec)
        assert res.decimals == dec and inst.route_score(list(res.route), decimals=dec)[1]
    with pytest.raises(ValueError, match="decimals"):
        solve_optw(inst, decimals=-1)
    for flag, want in (([], 2), (["--decimals", "1"], 1), (["--decimals", "3"], 3)):
        proc = subprocess.run([sys.executable, "-m", "bench", "plan", "--optw",
                               str(DATA / "optw_pr12.txt"), "--budget-nodes", "2000", "--json",
                               *flag], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        out = json.loads(proc.stdout)
        assert out["optw"]["decimals"] == want
        route = [int(v) for v in out["path"][1:-1]]
        assert read_optw(DATA / "optw_pr12.txt").route_score(route, decimals=want)[1]
