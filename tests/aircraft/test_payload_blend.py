"""Interpolation in payload (aircraft.payload_blend) against closed-form functions."""

import numpy as np
import pytest

from aircraft import payload_blend

PAYLOADS = np.array([0.0, 83.0, 100.0, 204.0, 300.0, 400.0])


def _v_shaped(p: np.ndarray, kink_kg: float) -> tuple[np.ndarray, np.ndarray]:
    """A quantity smooth in payload plus a V where the elevator, linear in payload, is 0."""
    elevator = 0.004 * (kink_kg - p)
    return 12.0 + 0.003 * p + 0.9 * np.abs(elevator), elevator


@pytest.mark.parametrize("kink_kg", [40.0, 150.0, 250.0, 333.0])
def test_a_v_in_payload_is_reproduced_where_linear_interpolation_misses_it(kink_kg):
    y, e = _v_shaped(PAYLOADS, kink_kg)
    queries = np.linspace(0.0, 400.0, 81)
    got = [float(payload_blend.interpolate(q, PAYLOADS, y[:, None], e[:, None])[0])
           for q in queries]
    exact, _ = _v_shaped(queries, kink_kg)
    np.testing.assert_allclose(got, exact, rtol=1e-12)
    linear = np.interp(kink_kg, PAYLOADS, y)
    assert abs(linear - _v_shaped(np.array(kink_kg), kink_kg)[0]) > 0.02  # what it fixes


def test_same_sign_elevators_give_linear_interpolation_and_nodes_are_exact():
    y = np.array([[1.0, 5.0], [2.0, 4.0], [4.0, 1.0], [3.0, 0.0], [7.0, 2.0], [6.0, 9.0]])
    e = np.full_like(y, -0.3)
    for q in (0.0, 50.0, 91.5, 204.0, 399.0, 400.0):
        got = payload_blend.interpolate(q, PAYLOADS, y, e)
        expected = [np.interp(q, PAYLOADS, y[:, j]) for j in range(2)]
        np.testing.assert_allclose(got, expected, rtol=1e-15)
    assert payload_blend.interpolate(204.0, PAYLOADS, y, e).tolist() == y[3].tolist()


def test_a_missing_neighbour_gives_nan_and_a_missing_far_node_does_not():
    y, e = _v_shaped(PAYLOADS, 150.0)
    y = np.stack([y, y], axis=1)
    e = np.stack([e, e], axis=1)
    y[3, 0] = np.nan  # 204 kg: a neighbour of 150 kg
    y[5, 1] = np.nan  # 400 kg: far from 150 kg
    got = payload_blend.interpolate(150.0, PAYLOADS, y, e)
    assert np.isnan(got[0])
    assert got[1] == pytest.approx(_v_shaped(np.array(150.0), 150.0)[0], rel=1e-12)


def test_a_payload_outside_the_calibrated_ones_is_refused():
    with pytest.raises(ValueError, match=r"payload 401 kg outside the calibrated 0\.\.400 kg"):
        payload_blend.interpolate(401.0, PAYLOADS, np.zeros((6, 1)))
