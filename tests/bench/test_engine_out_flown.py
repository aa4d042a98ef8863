"""The engine-out glide flown by the bench (slow, ~10 s): smoke with an engine stop on its last
leg within reach of LW1 and the landing flown. The on-board system decides the glide on the
alarm, the supervisor falls back and enters its "glide" sub-phase, the flight glides feathered
to the field, then flies the dead-stick pattern and lands; the JSON says so and the engine-out
checks judge it."""

from __future__ import annotations

import json
import re

import pytest
from shared_flights import ROOT, bench

from bench.evaluation.checks import GLIDE_HEIGHT_TOL_M

SMOKE_GLIDE = ROOT / "tests" / "bench" / "data" / "whole" / "smoke_glide.toml"


@pytest.mark.slow
def test_an_engine_stop_within_reach_glides_to_the_field(tmp_path):
    proc = bench("run", str(SMOKE_GLIDE), "--json", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    g = out["glide"]
    assert g["field"] == "LW1" and g["reachable"] and g["finished"]
    # the verdict's text carries the prediction's numbers
    m = re.fullmatch(r"LW1 within glide reach: over its field at (\d+) m, margin (-?\d+) m",
                     g["message"])
    assert m is not None, g["message"]
    assert int(m[1]) == round(g["predicted_arrival_height_m"])
    assert int(m[1]) - int(m[2]) in (299, 300, 301)  # margin above the 300 m circuit height
    assert g["approach_height_m"] == 300.0
    # flown abeam the field within the tolerance of the prediction, ending at the circuit height
    assert g["flown_arrival_height_m"] == pytest.approx(g["predicted_arrival_height_m"],
                                                        abs=GLIDE_HEIGHT_TOL_M)
    assert g["end_alt_m"] - 150.0 == pytest.approx(300.0, abs=15.0)  # the runway at 150 m
    assert g["end_phase"] == "done"
    # the dead-stick landing: on the runway, inside its touchdown zone, stopped
    assert g["landing"].startswith("dead-stick")
    ld = out["landing"]
    lo, hi = ld["touchdown_zone_m"]
    assert ld["stopped_on_runway"] and lo <= ld["touchdown_from_threshold_m"] <= hi
    checks = {c["name"]: c for c in out["checks"]}
    assert checks["glide_reached"]["passed"] and checks["glide_prediction"]["passed"]
    assert checks["detection_delay[STOP]"]["value"] < 10.0
    # the powered mission's fuel and time are not judged after the stop
    assert "mission_fuel_error" not in checks and "landing_reached" not in checks
    assert checks["touchdown_zone"]["passed"] and checks["touchdown_sink_rate"]["passed"]
    assert out["verdict"] == "pass"
    kinds = [e["type"] for e in out["events"]]
    assert kinds.index("alarm") < kinds.index("glide_reach") < kinds.index("glide_done")
    # the log: after the engine stop the supervisor falls back, then glides (GO2LW's sub-phase)
    from bench.mcaplog.reader import read_run

    run = read_run(out["mcap"])
    try:
        steps = [(m["phase"], "FALLBACK" if m["marking"].get("FALLBACK") else "other",
                  m.get("sub_phase")) for m in run.topic("/supervisor")]
    finally:
        run.close()
    assert ("GO2LW", "FALLBACK", "glide") in steps
    subs = [sub for phase, _, sub in steps if phase == "GO2LW" and sub is not None]
    assert subs == ["glide", "approach", "final", "flare", "touchdown", "rollout", "stopped"]
    assert steps[-1][0] == "END"
