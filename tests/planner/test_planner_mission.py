"""Mission and performance data: validation messages and physics against published values."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from planner.analytic_performance import AnalyticPerformance, isa_density_kg_m3
from planner.mission import Mission, Node, NodeType, Objective, Subset
from planner.performance import PerformanceModel


def test_partition_and_graph_validation():
    m = two_area_mission()
    with pytest.raises(ValueError, match="two subsets"):
        Mission(m.nodes, (*m.subsets, Subset("X", ("TOW",), False, ())), m.objectives)
    with pytest.raises(ValueError, match="in no subset"):
        Mission((*m.nodes, Node("LOST", NodeType.TW, (0.0, 0.0, 0.0))), m.subsets, m.objectives)
    with pytest.raises(ValueError, match="unknown successor"):
        Mission(m.nodes, tuple(dataclasses.replace(s, successors=("NOPE",)) if s.id == "W_TOW"
                               else s for s in m.subsets), m.objectives)
    with pytest.raises(ValueError, match="no landing waypoint"):
        nodes = tuple(dataclasses.replace(n, type=NodeType.EXU) if n.type is NodeType.LW else n
                      for n in m.nodes)
        Mission(nodes, m.subsets, m.objectives)
    with pytest.raises(ValueError, match="is not ENO"):
        Mission(m.nodes, m.subsets, (*m.objectives, Objective("BAD", 1.0, "W_TW", "W_EXO1")))
    with pytest.raises(ValueError, match="window_s"):
        Node("N", NodeType.TW, (0.0, 0.0, 0.0), window_s=(10.0, 0.0))


def test_arcs_follow_the_successor_relation_only():
    m = two_area_mission()
    i = m.index
    assert m.arcs.exists[i["TOW"], i["ENU1"]] and not m.arcs.exists[i["TOW"], i["ENO11"]]
    assert m.arcs.exists[i["ENO11"], i["EXO12"]] and not m.arcs.exists[i["ENO11"], i["LW1"]]
    assert not m.arcs.exists[:, i["TOW"]].any()
    assert m.objective_of_leg(i["ENO21"], i["EXO21"]) == 1
    assert m.transmits(i["EXO11"]) and not m.transmits(i["EXO21"]) and m.transmits(i["TW1"])


def test_objective_window_applies_to_its_area_nodes():
    m = two_area_mission(window2_s=(1000.0, 5000.0))
    assert tuple(m.windows_s[m.index["ENO21"]]) == (1000.0, 5000.0)
    assert np.isinf(m.windows_s[m.index["ENO11"]]).all()


# US Standard Atmosphere 1976 at geopotential altitudes (the model's altitude is geopotential)
@pytest.mark.parametrize("alt_m, rho", [(0.0, 1.2250), (2000.0, 1.0066), (5000.0, 0.7364),
                                        (11000.0, 0.3639), (15000.0, 0.1937)])
def test_isa_density_table(alt_m, rho):
    assert abs(isa_density_kg_m3(alt_m) - rho) <= 5e-4
    assert abs(float(isa_density_kg_m3(np.array([alt_m]))[0]) - rho) <= 5e-4


def test_analytic_model_physics():
    p = AnalyticPerformance()
    assert isinstance(p, PerformanceModel)
    vmin, vmax = p.tas_limits_mps(0.0, 1020.0)
    stall = np.sqrt(2 * 1020 * 9.80665 / (1.225 * 12.5 * 1.5))
    assert abs(vmin - 1.2 * stall) < 1e-9
    assert 55.0 < vmax < 65.0  # published maximum ≈ 117 kt = 60 m/s
    assert abs(p.drag_power_w(vmax, 0.0, 1020.0) - 0.75 * 73_500.0) < 1e-3
    # maximum power held to 5,000 m, then lower: maximum level speed in TAS peaks near there
    assert p.max_power_w(4000.0) == p.max_power_w(5000.0) > p.max_power_w(6000.0)
    v = np.linspace(38.0, 60.0, 9)
    h = 1e-5
    fd = (p.fuel_flow_kg_s(v + h, 3000.0, 800.0, 1.0) - p.fuel_flow_kg_s(v - h, 3000.0, 800.0,
                                                                          1.0)) / (2 * h)
    assert np.allclose(p.fuel_flow_slope(v, 3000.0, 800.0, 1.0), fd, rtol=1e-5)
    assert np.all(p.fuel_flow_kg_s(v, 3000.0, 1000.0) > p.fuel_flow_kg_s(v, 3000.0, 700.0))
    assert np.all(p.fuel_flow_kg_s(v, 3000.0, 800.0, 2.0) > p.fuel_flow_kg_s(v, 3000.0, 800.0))
    assert p.climb_rate_mps(45.0, 3000.0, 800.0) == 2.5
    assert p.climb_rate_mps(p.tas_limits_mps(3000.0, 800.0)[1], 3000.0, 800.0) < 0.01
