"""Shared fixtures: one fresh JSBSim instance per test (JSBSim's own tests do the same)."""

import pytest

from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft


@pytest.fixture
def ac() -> Aircraft:
    """A freshly loaded MALE model."""
    return Aircraft("male")


@pytest.fixture(scope="session")
def table() -> PerformanceTable:
    """The committed performance table (refused if stale against the model files)."""
    return PerformanceTable()
