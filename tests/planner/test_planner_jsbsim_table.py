"""The planner runs on the JSBSim-derived performance table (the product's configuration),
not only on its analytic stand-in: it satisfies the protocol, the search finds a plan, and the
independent evaluator finds no violation."""

from planner_fixtures import two_area_mission

from aircraft.performance import PerformanceTable
from planner.evaluate import evaluate
from planner.performance import PerformanceModel
from planner.plan import PlanState, Status
from planner.search import search


def test_table_satisfies_the_planner_protocol():
    assert isinstance(PerformanceTable(), PerformanceModel)


def test_search_on_the_table_gives_a_verified_plan():
    table = PerformanceTable()
    mission = two_area_mission()
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=966.0)
    result = search(mission, state, table, "FH2E1R4", budget_nodes=400)
    assert result.status in (Status.OPTIMAL, Status.FEASIBLE)
    check = evaluate(mission, table, state, result.plan)
    assert check.violations == ()
    assert check.g < 0.0  # worth flying
