"""The performance card lies inside the public envelope of the Predator class (USAF MQ-1B
fact sheet and Jane's): stall 50-60 kt, cruise 70-90 kt trims, maximum level speed
110-125 kt, ceiling >= 7,500 m, endurance 20-30 h with full fuel, sea-level climb 3-6 m/s."""

import json
import subprocess
import sys

import pytest

from aircraft.calibrate import trim_at_mass
from aircraft.card import compute_card
from aircraft.units import MPS_PER_KT


@pytest.fixture(scope="module")
def card():
    return compute_card()


def test_stall_speed(card):
    assert 50.0 <= card.stall_kt <= 60.0


@pytest.mark.parametrize("cruise_kt", [70.0, 80.0, 90.0])
def test_cruise_speeds_trim_at_3000_m(ac, cruise_kt):
    point = trim_at_mass(ac, tas_mps=cruise_kt * MPS_PER_KT, alt_m=3000.0, mass_kg=900.0)
    assert point.throttle < 0.98


def test_maximum_level_speed(card):
    assert 110.0 <= card.vmax_3000m_kt <= 125.0


def test_ceiling(card):
    assert card.ceiling_m >= 7500.0


def test_endurance(card):
    assert 20.0 <= card.endurance_h <= 30.0


def test_sea_level_climb(card):
    assert 3.0 <= card.climb_rate_sl_mps <= 6.0


def test_best_range_is_faster_than_best_endurance(card):
    assert card.v_range_kt >= card.v_endurance_kt
    assert card.range_km > 0


@pytest.mark.slow  # computes the card a second time, in its own process
def test_cli_json_is_the_card_with_the_documented_keys(card):
    # `bench aircraft --json` in its own process: the card computed here (trims are
    # deterministic), key for key, with every key the README documents
    out = subprocess.run([sys.executable, "-m", "bench", "aircraft", "--json"],
                         capture_output=True, text=True, check=True)
    printed = json.loads(out.stdout)
    assert set(printed) == {"mass_kg", "stall_kt", "vmin_kt", "vmax_sl_kt", "vmax_3000m_kt",
                            "v_endurance_kt", "fuel_flow_endurance_kg_h", "v_range_kt",
                            "fuel_flow_range_kg_h", "endurance_h", "range_km", "ceiling_m",
                            "climb_rate_sl_mps", "v_climb_sl_kt", "climb_rate_sl_mct_mps"}
    assert printed == card.as_dict()
