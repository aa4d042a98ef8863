"""The fast encoders of the high-rate topics give exactly the bytes of the general encoder, and
refuse what it refuses."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from bench.mcaplog import MessageValidationError, Topic, location_fix
from bench.mcaplog.encoding import encode_message
from bench.mcaplog.fast import AwarenessEncoder, SetpointsEncoder, encode_track

finite = st.floats(allow_nan=False, allow_infinity=False)
times = st.floats(min_value=0.0, max_value=1e6, allow_nan=False)


@given(times, finite, finite, finite, finite)
def test_track_bytes_are_those_of_the_general_encoder(t, lat, lon, alt, heading):
    assert encode_track(t, lat, lon, alt, heading) == encode_message(
        Topic.TRACK, location_fix(t, lat, lon, alt, heading_rad=heading))


@given(times, st.text(min_size=1, max_size=8), st.text(min_size=1, max_size=8),
       *[finite] * 5)
def test_setpoint_bytes_are_those_of_the_general_encoder(t, a, b, tas, alt, course, roll, xt):
    message = {"time_s": t, "leg_from": a, "leg_to": b, "tas_mps": tas, "alt_m": alt,
               "course_rad": course, "roll_rad": roll, "xtrack_m": xt}
    encoder = SetpointsEncoder()
    for _ in range(2):  # the second time from the names kept
        assert encoder.encode(t, a, b, tas, alt, course, roll, xt) == encode_message(
            Topic.SETPOINTS, message)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_value_is_refused_naming_the_field(bad):
    with pytest.raises(MessageValidationError, match="altitude"):
        encode_track(1.0, 43.0, 1.0, bad, 0.0)
    with pytest.raises(MessageValidationError, match="xtrack_m"):
        SetpointsEncoder().encode(1.0, "A", "B", 40.0, 3000.0, 0.0, 0.0, bad)


alarm_lists = st.lists(st.sampled_from(["fuel_leak", "power_loss", "engine_stop", "é"]),
                       max_size=3)


@given(times, *[finite] * 6, alarm_lists)
def test_awareness_bytes_are_those_of_the_general_encoder(t, fuel, fstd, leak, lstd, deficit,
                                                          tas, alarms):
    message = {"fuel_est_kg": fuel, "fuel_std_kg": fstd, "leak_est_kg_s": leak,
               "leak_std_kg_s": lstd, "thrust_deficit_frac": deficit, "max_tas_est_mps": tas,
               "alarms": alarms, "time_s": t}
    encoder = AwarenessEncoder()
    for _ in range(2):  # the second time from the alarm list kept
        assert encoder.encode(message) == encode_message(Topic.AWARENESS, message)


@pytest.mark.parametrize("odd", [{"extra": 1.0}, {"time_s": 3}, {"time_s": True},
                                 {"alarms": ("fuel_leak",)}, {"alarms": [1]}])
def test_an_unusual_awareness_message_is_the_general_encoders(odd):
    message = {"fuel_est_kg": 1.0, "fuel_std_kg": 0.5, "leak_est_kg_s": 0.0,
               "leak_std_kg_s": 1e-4, "thrust_deficit_frac": 0.01, "max_tas_est_mps": 50.0,
               "alarms": [], "time_s": 2.5, **odd}
    assert AwarenessEncoder().encode(message) == encode_message(Topic.AWARENESS, message)


def test_a_non_finite_awareness_value_is_refused_naming_the_field():
    message = {"fuel_est_kg": 1.0, "fuel_std_kg": math.nan, "leak_est_kg_s": 0.0,
               "leak_std_kg_s": 1e-4, "thrust_deficit_frac": 0.01, "max_tas_est_mps": 50.0,
               "alarms": [], "time_s": 2.5}
    with pytest.raises(MessageValidationError, match="fuel_std_kg"):
        AwarenessEncoder().encode(message)
