"""The `bench plan --json` view of a search result carries the documented keys."""

from __future__ import annotations

import json

from planner_fixtures import two_area_mission

from planner.analytic_performance import AnalyticPerformance
from planner.plan import PlanState
from planner.report import compare_variants, result_to_dict, table1_text
from planner.search import search

KEYS = {"status", "path", "durations_s", "g", "profit", "first_admissible", "best", "end_time_s",
        "nodes_developed", "fw_calls"}


def test_json_keys_and_table():
    m = two_area_mission()
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
    d = result_to_dict(search(m, state, AnalyticPerformance(), "FH2E1R4", budget_nodes=3))
    assert set(d) >= KEYS
    assert d["path"][0] == "TOW" and len(d["durations_s"]) == len(d["path"]) - 1
    assert set(d["first_admissible"]) == {"time_s", "g"}
    json.dumps(d, allow_nan=False)
    rows = compare_variants(m, state, AnalyticPerformance(), ("FH2E1R4", "FH3E2R4"),
                            budget_nodes=2)
    text = table1_text(rows)
    assert "FH3E2R4" in text and len(text.splitlines()) == 4
