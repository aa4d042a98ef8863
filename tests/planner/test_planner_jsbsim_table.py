"""The planner runs on the JSBSim-derived performance table (the product's configuration),
not only on its analytic stand-in: it satisfies the protocol, the search finds a plan, and the
independent evaluator finds no violation."""

import csv
import inspect

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from aircraft.loading import loading_for_mass
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT
from planner.evaluate import evaluate
from planner.performance import PerformanceModel
from planner.plan import PlanState, Status
from planner.search import search

TABLE_DIR = PROJECT_ROOT / "aircraft" / "male"


def _rows(name):
    with (TABLE_DIR / name).open() as f:
        return list(csv.DictReader(ln for ln in f if not ln.startswith("#")))


def test_table_implements_every_protocol_method_with_its_signature():
    members = [n for n, v in vars(PerformanceModel).items()
               if inspect.isfunction(v) and not n.startswith("_")]
    assert members, "the protocol declares no method"
    for name in members:
        want = inspect.signature(getattr(PerformanceModel, name))
        got = inspect.signature(getattr(PerformanceTable, name))
        assert list(got.parameters) == list(want.parameters), name
        assert [p.default for p in got.parameters.values()] == [
            p.default for p in want.parameters.values()], name


def _table_of(row, tables):
    """The table a row belongs to: the default one for the nominal loading's rows, else the
    table of the row's payload."""
    payload = float(row["payload_kg"])
    key = None if payload == loading_for_mass(float(row["mass_kg"]))[1] else payload
    if key not in tables:
        tables[key] = PerformanceTable() if key is None else PerformanceTable(payload_kg=key)
    return tables[key]


def test_protocol_answers_are_the_committed_trims():
    # at the grid's nodes the planner reads exactly what `bench calibrate` wrote (the CSV
    # rows read here with the csv module): fuel flow of every trimmed steady point, and the
    # TAS band of every (altitude, mass) of the envelope, for every calibrated payload
    tables = {}
    steady = [r for r in _rows("performance.csv") if r["kind"] == "steady" and r["status"] == "ok"]
    assert len(steady) > 1000
    rng = np.random.default_rng(7)
    for i in rng.choice(len(steady), 300, replace=False):
        r = steady[i]
        tas, alt, mass, vs = (float(r[k]) for k in ("tas_mps", "alt_m", "mass_kg", "vs_mps"))
        assert float(_table_of(r, tables).fuel_flow_kg_s(tas, alt, mass, vs)) == pytest.approx(
            float(r["fuel_flow_kg_h"]) / 3600.0, rel=1e-9), r
    assert None in tables and len(tables) > 3
    for r in _rows("envelope.csv"):
        alt, mass = float(r["alt_m"]), float(r["mass_kg"])
        limits = (float(r["min_tas_mps"]), float(r["max_level_tas_mps"]))
        if np.isfinite(limits).all():
            assert _table_of(r, tables).tas_limits_mps(alt, mass) == pytest.approx(
                limits, rel=1e-12), r


def test_search_on_the_table_gives_a_verified_plan():
    table = PerformanceTable()
    mission = two_area_mission()
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=966.0)
    result = search(mission, state, table, "FH2E1R4", budget_nodes=400)
    assert result.status in (Status.OPTIMAL, Status.FEASIBLE)
    check = evaluate(mission, table, state, result.plan)
    assert check.violations == ()
    assert check.g < 0.0  # worth flying
