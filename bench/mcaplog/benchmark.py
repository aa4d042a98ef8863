"""Throughput and size of run logs: `python -m bench.mcaplog.benchmark [--out DIR]`.

Wall-clock timing here is a benchmark, not an acceptance criterion (STYLE.md, 'Time').
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from bench.mcaplog.examples import state_message
from bench.mcaplog.foxglove_msgs import location_fix
from bench.mcaplog.schemas import Topic
from bench.mcaplog.writer import RunLogWriter


def noisy_states(n: int, rate_hz: float, rng: np.random.Generator) -> list[dict[str, float]]:
    """State messages whose every field carries full-precision noise, as JSBSim output does."""
    messages = []
    for i in range(n):
        msg = state_message(i / rate_hz, i)
        noise = rng.normal(0.0, 1e-3, size=len(msg))
        messages.append({k: (v if k == "time_s" else abs(v + e) if k in POSITIVE else v + e)
                         for (k, v), e in zip(msg.items(), noise, strict=True)})
    return messages


POSITIVE = {"tas_mps", "gs_mps", "fuel_kg", "fuel_flow_kg_s", "throttle", "rpm"}


def measure(path: Path, *, n: int, rate_hz: float, track: bool = False, noisy: bool = False,
            validate: bool = False, **options: object) -> dict[str, float]:
    """Write `n` state messages (and as many track fixes if `track`) at `rate_hz`.

    `noisy` adds full-precision noise to every field (worst case for compression).
    """
    messages = (noisy_states(n, rate_hz, np.random.default_rng(0)) if noisy
                else [state_message(i / rate_hz, i) for i in range(n)])
    start = time.perf_counter()
    with RunLogWriter(path, scenario="benchmark", seed=0, validate=validate,
                      **options) as log:  # type: ignore[arg-type]
        for i, msg in enumerate(messages):
            t = i / rate_hz
            log.write(Topic.STATE, t, msg)
            if track:
                log.write(Topic.TRACK, t, location_fix(t, msg["lat_deg"], msg["lon_deg"],
                                                        msg["alt_m"]))
    elapsed = time.perf_counter() - start
    count = n * (2 if track else 1)
    size = path.stat().st_size
    hours = n / rate_hz / 3600.0
    return {"messages": count, "seconds": elapsed, "msgs_per_s": count / elapsed,
            "bytes": size, "bytes_per_msg": size / count, "mb_per_hour": size / 1e6 / hours}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None, help="folder for the files")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        cases = [
            ("100k /state, 10 Hz, zstd", {"n": 100_000, "rate_hz": 10.0}),
            ("100k /state, 10 Hz, lz4", {"n": 100_000, "rate_hz": 10.0, "compression": "lz4"}),
            ("100k /state, 10 Hz, none", {"n": 100_000, "rate_hz": 10.0,
                                          "compression": "none"}),
            ("100k /state, 10 Hz, validate", {"n": 100_000, "rate_hz": 10.0, "validate": True}),
            ("100k noisy /state, 10 Hz, zstd", {"n": 100_000, "rate_hz": 10.0, "noisy": True}),
            ("1 h /state, 1 Hz, zstd", {"n": 3600, "rate_hz": 1.0}),
            ("1 h noisy /state, 1 Hz, zstd", {"n": 3600, "rate_hz": 1.0, "noisy": True}),
            ("1 h /state + /track, 1 Hz", {"n": 3600, "rate_hz": 1.0, "track": True}),
            ("1 h /state, 10 Hz, zstd", {"n": 36_000, "rate_hz": 10.0}),
            ("1 h noisy /state, 10 Hz, zstd", {"n": 36_000, "rate_hz": 10.0, "noisy": True}),
        ]
        print(f"{'case':32} {'msgs':>8} {'s':>6} {'msg/s':>9} {'B/msg':>7} {'MB/h':>7}")
        for i, (name, kwargs) in enumerate(cases):
            r = measure(out / f"bench{i}.mcap", **kwargs)  # type: ignore[arg-type]
            print(f"{name:32} {r['messages']:8.0f} {r['seconds']:6.2f} {r['msgs_per_s']:9,.0f} "
                  f"{r['bytes_per_msg']:7.1f} {r['mb_per_hour']:7.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
