"""The flight loop's cheaper paths give what the paths they replace gave: the log writer's
batched hand-over (and its encoding at the hand-over) the bytes of one message at a time, the
world's scalar position `to_enu`'s numbers, and `power_sample` without its sort the sample
with it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from bench.mcaplog import MessageValidationError, RunLogWriter, Topic
from bench.mcaplog.examples import state_message
from bench.mcaplog.fast import SetpointsEncoder
from bench.mcaplog.protobuf import encode_state
from bench.onboard.awareness import power
from bench.recorder import Recorder
from guidance.frames import LocalFrame
from guidance.guide import GuidanceInput


def _write_run(path, batch: int) -> bytes:
    """A run's worth of topics: /state at 10 Hz, /setpoints at 5 Hz, events and a metadata
    record in between, chunks closed on size and on simulated time."""
    enc = SetpointsEncoder()
    with RunLogWriter(path, scenario="batch", seed=3, batch_messages=batch,
                      chunk_size_bytes=8 * 1024, flush_interval_s=20.0) as log:
        for i in range(1500):
            t = i / 10
            log.write(Topic.STATE, t, state_message(t, i))
            if i % 2 == 0:
                log.write_encoded(Topic.SETPOINTS.value, t, enc.encode(
                    t, "A", "B", 40.0 + i * 1e-3, 3000.0, 0.5, 0.01 * (i % 7), 1.5))
            if i % 97 == 0:
                log.write(Topic.EVENTS, t, {"timestamp": {"sec": int(t), "nsec": 0},
                                            "level": 2, "message": f"e{i}", "name": "n",
                                            "file": "", "line": 0})
            if i == 700:
                log.add_metadata("mid", {"k": "v"})
            if i == 1100:
                log.flush()
    return path.read_bytes()


def test_batched_messages_give_the_bytes_of_messages_handed_one_at_a_time(tmp_path):
    one = _write_run(tmp_path / "one.mcap", 1)
    for batch in (7, 32):
        assert _write_run(tmp_path / f"b{batch}.mcap", batch) == one


@pytest.mark.parametrize("bad", [0, -1, 1.5, True])
def test_a_batch_size_below_one_is_refused(tmp_path, bad):
    with pytest.raises(ValueError, match="batch_messages"):
        RunLogWriter(tmp_path / "x.mcap", scenario="x", seed=0, batch_messages=bad)


def test_the_world_position_is_that_of_to_enu():
    frame = LocalFrame(43.6, 1.4)
    rng = np.random.default_rng(4)
    for lat, lon in zip(rng.uniform(42.5, 44.5, 2000), rng.uniform(0.0, 3.0, 2000),
                        strict=True):
        e, n, _ = frame.to_enu(float(lat), float(lon), 0.0)
        got = frame.to_en_m(float(lat), float(lon), 0.0)
        assert got == (float(e), float(n)) and type(got[0]) is float


def _sorted_sample(table, **kw):
    """power_sample as it was: the healthy power read off the throttle curve sorted by
    argsort (the reference)."""
    vs_a, thr_a, pw_a, ff_a = table.climb_curves(kw["tas_mps"], kw["alt_m"], kw["mass_kg"])
    vs, pw = vs_a.tolist(), pw_a.tolist()
    e, throttle = kw["energy_rate_mps"], kw["throttle"]
    needed = power._interp_linear(e, vs, pw)
    flow = max(power._interp_linear(e, vs, ff_a.tolist()), power.MIN_HEALTHY_FLOW_KG_S)
    order = np.argsort(thr_a)
    thr = thr_a[order].tolist()
    healthy = power._interp_linear(throttle, thr, pw_a[order].tolist())
    valid = bool(vs[0] <= e <= vs[-1] and throttle >= thr[0]
                 and healthy >= kw["min_power_w"] and needed > 0.0)
    return power.PowerSample(power_fraction=needed / healthy if valid else 1.0,
                             power_needed_w=needed, healthy_flow_kg_s=flow, valid=valid)


def test_power_sample_is_the_sorted_curves_sample():
    table = PerformanceTable(payload_kg=204.0)
    rng = np.random.default_rng(9)
    for _ in range(400):
        kw = {"tas_mps": float(rng.uniform(28.0, 60.0)), "alt_m": float(rng.uniform(0, 6000)),
              "mass_kg": float(rng.uniform(650.0, 900.0)),
              "energy_rate_mps": float(rng.uniform(-4.0, 4.0)),
              "throttle": float(rng.uniform(0.2, 1.0)), "min_power_w": 2000.0}
        got, ref = power.power_sample(table, **kw), _sorted_sample(table, **kw)
        assert got == ref or (math.isnan(got.power_fraction) and math.isnan(ref.power_fraction))


def test_power_sample_sorts_a_throttle_curve_that_does_not_increase(monkeypatch):
    """A curve out of order (as a table could give beyond full power) takes the sort."""
    table = PerformanceTable(payload_kg=204.0)
    kw = {"tas_mps": 40.0, "alt_m": 3000.0, "mass_kg": 800.0, "energy_rate_mps": 0.3,
          "throttle": 0.6, "min_power_w": 2000.0}
    real = table.climb_curves

    def swapped(*args):
        vs, thr, pw, ff = real(*args)
        thr = thr.copy()
        thr[[3, 4]] = thr[[4, 3]]
        return vs, thr, pw, ff

    monkeypatch.setattr(table, "climb_curves", swapped)
    assert power.power_sample(table, **kw) == _sorted_sample(table, **kw)


def _write_later_run(path, later: bool) -> bytes:
    """/state and /setpoints encoded at the write, or as they are handed to the SDK."""
    enc = SetpointsEncoder()
    with RunLogWriter(path, scenario="later", seed=1, chunk_size_bytes=4 * 1024,
                      flush_interval_s=15.0) as log:
        for i in range(900):
            t = i / 10
            values = tuple(float(k) + t for k in range(14))
            args = (t, "A", "B", 40.0, 3000.0 + i, 0.5, 0.01, 1.5)
            if later:
                log.write_later(Topic.STATE.value, t, encode_state, (values,))
                log.write_later(Topic.SETPOINTS.value, t, enc.encode, args)
            else:
                log.write_encoded(Topic.STATE.value, t, encode_state(values))
                log.write_encoded(Topic.SETPOINTS.value, t, enc.encode(*args))
    return path.read_bytes()


def test_messages_encoded_later_are_the_bytes_of_messages_encoded_at_once(tmp_path):
    assert _write_later_run(tmp_path / "a.mcap", True) == _write_later_run(tmp_path / "b.mcap",
                                                                           False)


def test_a_non_finite_state_is_refused_when_it_is_recorded(tmp_path):
    with RunLogWriter(tmp_path / "x.mcap", scenario="x", seed=0) as log:
        rec = Recorder(log, algorithm="A", frame=LocalFrame(43.6, 1.4), aircraft={})
        s = GuidanceInput(1.0, 43.6, 1.4, 3000.0, 30.0, 20.0, 40.0, 800.0)
        rec.aircraft_state(0.5, s, (0.0, 0.0, 0.0, 0.0, 100.0, 0.004, 0.6, 4000.0))
        with pytest.raises(MessageValidationError, match="fuel_flow_kg_s"):
            rec.aircraft_state(0.6, s, (0.0, 0.0, 0.0, 0.0, 100.0, math.nan, 0.6, 4000.0))
    assert log.message_counts[Topic.STATE] == 1
