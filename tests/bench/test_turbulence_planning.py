"""The planner is given turbulence's costs when the scenario has turbulence: the calm table
otherwise, the calibrated model at the scenario's severity, and a clear exit 2 for a severity
that was never calibrated. A turbulent plan keeps throttle in hand and climbs slower."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from aircraft.performance import PerformanceTable
from aircraft.turbulence import TurbulentPerformance
from bench.cli import main
from bench.scenario import load_scenario
from bench.scenario.mission import build_mission, initial_state, planning_performance
from planner.evaluate import evaluate
from planner.search import search

ROOT = Path(__file__).resolve().parents[2]


def test_calm_plans_on_the_table_turbulent_ones_on_the_calibrated_costs():
    calm = load_scenario(ROOT / "scenarios" / "wind.toml")
    table = PerformanceTable(payload_kg=calm.payload_kg)
    assert planning_performance(calm, table) is table
    rough = load_scenario(ROOT / "scenarios" / "turbulence.toml")
    perf = planning_performance(rough, table)
    assert isinstance(perf, TurbulentPerformance) and perf.severity == 4
    plans, found = {}, {}
    for name, sc, p in (("calm", calm, table), ("rough", rough, perf)):
        mission, state = build_mission(sc, p), initial_state(sc)
        found[name] = search(mission, state, p, sc.algorithm, budget_nodes=sc.budget_nodes)
        plans[name] = evaluate(mission, p, state, found[name].plan)
    # same mission and wind: the turbulent plan flies below the calm band's top, and the same
    # plan costs more in turbulence than the calm table says
    assert max(plans["rough"].leg_tas_mps) < max(plans["calm"].leg_tas_mps) - 2.0
    mission, state = build_mission(rough, perf), initial_state(rough)
    assert evaluate(mission, table, state, found["rough"].plan).fuel_kg < plans["rough"].fuel_kg
    # it climbs slower, and commands the autopilot more than it expects to get
    k = next(i for i, vs in enumerate(plans["rough"].leg_climb_rate_mps) if vs > 0)
    assert plans["rough"].leg_climb_rate_mps[k] < plans["calm"].leg_climb_rate_mps[k]
    assert plans["rough"].leg_climb_command_mps[k] > plans["rough"].leg_climb_rate_mps[k]


def test_an_uncalibrated_severity_is_bad_input(tmp_path, capsys):
    sc = tmp_path / "sev5.toml"
    sc.write_text(f'extends = "{(ROOT / "scenarios" / "smoke.toml").as_posix()}"\n'
                  'name = "sev5"\n[environment]\nturbulence = 5\n', encoding="utf-8")
    assert main(["plan", str(sc)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]
    assert "turbulence.csv" in err[0] and "severity 5 is not calibrated" in err[0]
    assert dataclasses.is_dataclass(load_scenario(sc))  # the file itself is valid
