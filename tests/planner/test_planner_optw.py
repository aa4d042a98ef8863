"""OPTW reader on a file written here, scores checked by brute force over all routes."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from planner.optw import read_optw


def write_instance(path, rng, n=6):
    lines = [f"1 {n} {n} 1", "0 0"]
    lines.append("0 50.0 50.0 0 0 0 0 0 200")
    for i in range(1, n + 1):
        x, y = rng.uniform(0, 100, 2)
        o = rng.uniform(0, 80)
        lines.append(f"{i} {x:.1f} {y:.1f} 5 {int(rng.integers(1, 30))} 1 1 1 {o:.0f} "
                     f"{o + rng.uniform(20, 120):.0f}")
    path.write_text("\n".join(lines) + "\n")


def test_reader_and_brute_force_score(tmp_path):
    rng = np.random.default_rng(1)
    f = tmp_path / "toy.txt"
    write_instance(f, rng)
    inst = read_optw(f)
    assert inst.xy.shape == (7, 2) and inst.time_budget == 200.0
    tt = inst.travel_times()
    assert np.all(tt * 10 == np.floor(tt * 10)) and np.all(np.diag(tt) == 0)
    best = 0.0
    for r in range(1, 7):
        for route in itertools.permutations(range(1, 7), r):
            score, ok = inst.route_score(list(route))
            if ok:
                best = max(best, score)
    assert best > 0  # some customer is reachable in this toy instance
    assert inst.route_score([1, 1])[1] is False


def test_reader_rejects_bad_lines(tmp_path):
    f = tmp_path / "bad.txt"
    f.write_text("1 1 1 1\n0 0\n0 0 0 0 0 0 0 100\n1 x 1 1 1 1 1 0 10\n")
    with pytest.raises(ValueError, match="bad vertex line"):
        read_optw(f)
