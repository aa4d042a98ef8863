"""The turbulence cost model against its own rows and the calm table: the factor reproduces a
quadratic written into the file, the fuel flow and its slope follow the product rule (slope
checked by finite differences), the band's top drops by the measured loss, and bad files,
stale files and uncalibrated severities are refused with the file named. The shipped
calibration is checked against flights flown here."""

from __future__ import annotations

import numpy as np
import pytest

from aircraft.errors import PerformanceTableError
from aircraft.performance import PerformanceTable
from aircraft.turbulence import (
    _COLUMNS,
    FILE_NAME,
    FORMAT_VERSION,
    TOP_LOSS_FACTOR,
    TurbulenceCosts,
    TurbulentPerformance,
)

ALTS, MASSES, FRACS = (1000.0, 3000.0), (750.0, 1000.0), (0.0, 0.25, 0.5, 0.75, 1.0)


@pytest.fixture(scope="module")
def table():
    return PerformanceTable()


def _quadratic(alt, mass):
    """A known factor (of the flown TAS fraction) per point, different at every point."""
    c0 = 1.02 + 1e-5 * alt + 2e-5 * (mass - 750.0)
    return lambda f: c0 - 0.03 * f + 0.01 * f * f


def _write(folder, table, *, loss=1.2, hash_="x", columns=_COLUMNS, bad=None):
    lines = [f"# format_version={FORMAT_VERSION}", f"# model_sha256={hash_}", ",".join(columns)]
    for alt in ALTS:
        for mass in MASSES:
            lo, hi = table.tas_limits_mps(alt, mass)
            q = _quadratic(alt, mass)
            for f in FRACS:
                cmd = lo + f * (hi - lo)
                flown_f = f - 0.02 * f * f  # flown a little slower near the top
                flown = lo + flown_f * (hi - lo)
                row = dict(severity=4, alt_m=alt, mass_kg=mass, tas_fraction=f, tas_cmd_mps=cmd,
                           tas_flown_mps=flown, fuel_factor=q(flown_f), fuel_factor_sd=0.01,
                           fuel_factor_raw=q(flown_f) + 0.01, fuel_factor_raw_sd=0.05,
                           throttle_mean=0.7, throttle_sd=0.2,
                           tas_loss_mps=loss * f, throttle_capped_frac=0.1 * f,
                           climb_cmd_mps=1.5 if f < 1 else 0.0, climb_ratio=0.6 - 0.2 * f,
                           climb_ratio_sd=0.02, seeds=3)
                lines.append(",".join(str(row[c]) for c in columns))
    if bad is not None:  # the first data row's tas_flown_mps
        cells = lines[3].split(",")
        cells[columns.index("tas_flown_mps")] = bad
        lines[3] = ",".join(cells)
    (folder / FILE_NAME).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return folder


def test_the_factor_is_the_quadratic_of_the_rows(tmp_path, table):
    costs = TurbulenceCosts(4, _write(tmp_path, table), check_hash=False)
    for alt in ALTS:
        for mass in MASSES:
            q = _quadratic(alt, mass)
            for f in (0.0, 0.3, 0.8, 1.0):
                assert costs.factor(f, alt, mass) == pytest.approx(q(f), abs=1e-9)
    # between grid points: bilinear in altitude and mass; outside: held
    mid = costs.factor(0.5, 2000.0, 875.0)
    corners = [_quadratic(a, m)(0.5) for a in ALTS for m in MASSES]
    assert mid == pytest.approx(np.mean(corners), abs=1e-9)
    assert costs.factor(0.5, 8000.0, 1200.0) == pytest.approx(_quadratic(3000.0, 1000.0)(0.5))


def test_fuel_flow_is_table_times_factor_and_the_slope_its_derivative(tmp_path, table):
    perf = TurbulentPerformance(table, TurbulenceCosts(4, _write(tmp_path, table),
                                                       check_hash=False))
    alt, mass = 2400.0, 900.0
    lo, hi = table.tas_limits_mps(alt, mass)
    tas = np.linspace(lo + 0.5, hi - 0.5, 7)
    frac = (tas - lo) / (hi - lo)
    expected = table.fuel_flow_kg_s(tas, alt, mass) * perf.costs.factor(frac, alt, mass)
    np.testing.assert_allclose(perf.fuel_flow_kg_s(tas, alt, mass), expected, rtol=1e-12)
    h = 1e-4
    flow = perf.fuel_flow_kg_s
    fd = (flow(tas + h, alt, mass) - flow(tas - h, alt, mass)) / (2 * h)
    np.testing.assert_allclose(perf.fuel_flow_slope(tas, alt, mass), fd, rtol=1e-5)


def test_the_band_top_keeps_the_loss_in_hand_and_the_climb_pays_the_cost(tmp_path, table):
    perf = TurbulentPerformance(table, TurbulenceCosts(4, _write(tmp_path, table, loss=1.2),
                                                       check_hash=False))
    lo, hi = table.tas_limits_mps(3000.0, 1000.0)
    assert perf.tas_limits_mps(3000.0, 1000.0) == pytest.approx((lo, hi - TOP_LOSS_FACTOR * 1.2))
    v = 0.5 * (lo + hi)
    # the climb flown is the commanded (calm) rate times the ratio at the TAS fraction (0.5)
    rate = perf.climb_rate_mps(v, 3000.0, 1000.0)
    assert rate == pytest.approx(0.5 * table.climb_rate_mps(v, 3000.0, 1000.0))
    assert perf.climb_command_mps(rate, v, 3000.0, 1000.0) == pytest.approx(
        table.climb_rate_mps(v, 3000.0, 1000.0))
    # held beyond the last climb flown (fraction 0.75: the top of the band flew none)
    assert perf.costs.climb_ratio(1.0, 3000.0, 1000.0) == pytest.approx(0.45)


def test_bad_files_are_refused_naming_the_file(tmp_path, table):
    with pytest.raises(PerformanceTableError, match=FILE_NAME):
        TurbulenceCosts(4, tmp_path)  # missing
    _write(tmp_path, table, bad="nan")
    with pytest.raises(PerformanceTableError, match=r"data row 1, tas_flown_mps"):
        TurbulenceCosts(4, tmp_path, check_hash=False)
    _write(tmp_path, table, columns=_COLUMNS[:-1])
    with pytest.raises(PerformanceTableError, match="expected the columns"):
        TurbulenceCosts(4, tmp_path, check_hash=False)
    _write(tmp_path, table)
    with pytest.raises(PerformanceTableError, match="severity 5 is not calibrated"):
        TurbulenceCosts(5, tmp_path, check_hash=False)
    with pytest.raises(PerformanceTableError, match="model_sha256 differs"):
        TurbulenceCosts(4, tmp_path)


@pytest.mark.parametrize("severity", [3, 4, 6])
def test_the_shipped_costs_load_and_cost_fuel(table, severity):
    """The shipped file is current (model hash) and says what physics says: turbulence costs
    fuel on average and costs most at the bottom of the band (induced drag, quadratic in the
    gust-swung lift); the held top of the band is lower."""
    costs = TurbulenceCosts(severity)
    assert float(costs.factor(0.0, 3000.0, 1000.0)) > 1.0
    assert float(costs.factor(0.0, 3000.0, 1000.0)) > float(costs.factor(0.9, 3000.0, 1000.0))
    perf = TurbulentPerformance(table, costs)
    assert perf.tas_limits_mps(3000.0, 1000.0)[1] < table.tas_limits_mps(3000.0, 1000.0)[1]


@pytest.mark.slow
def test_calm_calibration_flights_fly_the_table(table):
    """The calibration's own reference: in calm air the closed loop holds the TAS, burns what
    the trim table says (within 0.5 %) and climbs at the rate it is given (within 2 %)."""
    from bench.calibration.turbulence import fly_point

    alt, mass = 3000.0, 900.0
    lo, hi = table.tas_limits_mps(alt, mass)
    tas = lo + 0.5 * (hi - lo)
    level = fly_point(severity=0, seed=0, alt_m=alt, mass_kg=mass, tas_mps=tas, settle_s=120.0,
                      measure_s=600.0)
    assert level.tas_mean_mps == pytest.approx(tas, abs=0.05)
    flow = level.fuel_kg / level.measure_s
    assert flow == pytest.approx(float(table.fuel_flow_kg_s(tas, alt, mass)), rel=0.005)
    rate = table.climb_rate_mps(tas, alt, mass)
    climb = fly_point(severity=0, seed=0, alt_m=alt, mass_kg=mass, tas_mps=tas, settle_s=60.0,
                      measure_s=300.0, climb_cmd_mps=rate)
    assert climb.climb_mps == pytest.approx(rate, rel=0.02)


@pytest.mark.slow
def test_a_calibration_point_flown_again_agrees_with_the_shipped_costs(table):
    """Fly moderate turbulence at mid-band on two seeds the calibration did not use: each
    flight's energy-corrected factor lies within 4 sigma of the shipped row's (sigma: the
    rows' seed-to-seed spread), and the climb ratio within 4 of its sigma."""
    import csv

    from bench.calibration.turbulence import corrected_flow_kg_s, fly_point

    alt, mass, frac = 3000.0, 1000.0, 0.5
    with open(_shipped_path(), encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    row = next(r for r in rows if int(r["severity"]) == 4 and float(r["alt_m"]) == alt
               and float(r["mass_kg"]) == mass and float(r["tas_fraction"]) == frac)
    tas = float(row["tas_cmd_mps"])
    calm = fly_point(severity=0, seed=0, alt_m=alt, mass_kg=mass, tas_mps=tas, settle_s=120.0,
                     measure_s=900.0)
    calm_flow = corrected_flow_kg_s(calm, table)
    for seed in (11, 12):
        f = fly_point(severity=4, seed=seed, alt_m=alt, mass_kg=mass, tas_mps=tas,
                      settle_s=120.0, measure_s=900.0)
        at_tas = calm_flow * float(table.fuel_flow_kg_s(f.tas_mean_mps, alt, mass)
                                   / table.fuel_flow_kg_s(calm.tas_mean_mps, alt, mass))
        factor = corrected_flow_kg_s(f, table) / at_tas
        assert factor > 1.0
        assert abs(factor - float(row["fuel_factor"])) < 4 * float(row["fuel_factor_sd"]) + 0.005
        c = fly_point(severity=4, seed=seed, alt_m=alt, mass_kg=mass, tas_mps=tas,
                      settle_s=60.0, measure_s=600.0, climb_cmd_mps=float(row["climb_cmd_mps"]))
        ratio = c.climb_mps / c.climb_cmd_mps
        assert abs(ratio - float(row["climb_ratio"])) < 4 * float(row["climb_ratio_sd"]) + 0.02


def _shipped_path():
    from aircraft.sim import PROJECT_ROOT

    return PROJECT_ROOT / "aircraft" / "male" / FILE_NAME


def test_the_shipped_rows_are_recomputed_from_the_shipped_flights(table, tmp_path):
    """turbulence.csv is what its evidence, turbulence_flights.csv, gives: rows rebuilt from
    the flights read the same, value for value to the flights' 6 written digits."""
    from bench.calibration.turbulence import (
        FLIGHTS_FILE_NAME,
        TurbulenceGrid,
        cost_rows,
        read_flights,
        write_costs,
    )

    shipped = _shipped_path()
    flights = read_flights(shipped.with_name(FLIGHTS_FILE_NAME))
    write_costs(tmp_path / FILE_NAME, cost_rows(flights, TurbulenceGrid(), table),
                TurbulenceGrid(), "male")

    def rows(path):
        lines = [line for line in path.read_text(encoding="utf-8").splitlines()
                 if not line.startswith("#")]
        return [[float(v) for v in line.split(",")] for line in lines[1:]], lines[0]

    (again, head_again), (mine, head) = rows(tmp_path / FILE_NAME), rows(shipped)
    assert head_again == head and len(again) == len(mine) == 90
    # differences of two mean speeds (~50 m/s to 6 digits) carry 1e-4 m/s
    np.testing.assert_allclose(np.array(again), np.array(mine), rtol=2e-4, atol=2e-4)
