"""Monte Carlo of situation awareness: one-hour JSBSim racetracks in light turbulence over
seeds, nominal and with a fault injected at a seeded random time; false alarms per flight-hour,
detection probability and delays, and the threshold trade-offs they were chosen from.

    python -m bench.benchmarks.awareness_mc --flights N --jobs 2 --out logs/awareness_mc.json
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace

import numpy as np

from aircraft.flight import start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from bench.onboard.awareness import Awareness, Truth
from bench.onboard.awareness.fuel_filter import FuelFilter
from bench.onboard.awareness.monitor import DEFAULT_SETTINGS, first_persistent
from bench.onboard.awareness.sensors import Sensors

#: (case name, fault kind, size): leak in kg/h, power as the volumetric-efficiency fraction.
CASES = (("nominal", None, 0.0), ("leak_2kgh", "leak", 2.0), ("leak_10kgh", "leak", 10.0),
         ("power_0.8", "power", 0.8), ("power_0.6", "power", 0.6), ("engine_stop", "stop", 0.0),
         ("leak_4kgh", "leak", 4.0), ("leak_40kgh", "leak", 40.0))
# (the last two were appended so that the draws of the others, seeded by their index, stay)
FLIGHT_S = 3600
LEG_S = 600  # racetrack: 180 deg turn every 10 min
FAULT_WINDOW_S = (900.0, 2100.0)
MAX_TAS_PROBE_S = 300  # after the hour, full power for this long measures the real max TAS

LEAK_Q = (1e-11, 3e-11, 1e-10, 3e-10, 1e-9)
LEAK_FLOOR_KGH = (0.5, 1.0, 1.5, 2.0, 3.0)
LEAK_K = (2.0, 3.0, 4.0)
LEAK_N = (30, 60, 120, 300)
POWER_TAU_S = (10.0, 30.0, 60.0)
POWER_THRESHOLD = (0.06, 0.08, 0.10, 0.15, 0.20)
POWER_N = (10, 30, 60, 120)
NAIVE_Z = 3.29  # two-sided p = 0.001 per step, on the innovation over the per-sample sigma


@dataclass(frozen=True)
class FlightSpec:
    """One Monte Carlo flight, all drawn from its seed."""

    case: str
    fault: str | None
    size: float
    seed: int
    alt_m: float
    tas_mps: float
    fuel_kg: float
    heading_rad: float
    fault_time_s: float


def draw_spec(case: str, fault: str | None, size: float, seed: int,
              table: PerformanceTable) -> FlightSpec:
    """Altitude 1.5-4.5 km, fuel 150-290 kg, TAS 3-12 m/s above the minimum, fault time in
    the 15-35 min window: all from one generator seeded by (case index, seed)."""
    rng = np.random.default_rng([seed, [c[0] for c in CASES].index(case)])
    alt = float(rng.uniform(1500.0, 4500.0))
    fuel = float(rng.uniform(150.0, 290.0))
    v_min, v_max = table.tas_limits_mps(alt, 716.0 + fuel)
    tas = float(min(v_min + rng.uniform(3.0, 12.0), v_max - 5.0))
    return FlightSpec(case=case, fault=fault, size=size, seed=seed, alt_m=alt, tas_mps=tas,
                      fuel_kg=fuel, heading_rad=float(rng.uniform(0, 2 * math.pi)),
                      fault_time_s=float(rng.uniform(*FAULT_WINDOW_S)))


def fly(spec: FlightSpec) -> tuple[list[Truth], float | None]:
    """One hour at 1 Hz of Truth; for a power loss, then full power to measure the max TAS."""
    ac = Aircraft()
    start_trimmed(ac, lat_rad=0.75, lon_rad=0.05, alt_m=spec.alt_m, tas_mps=spec.tas_mps,
                  heading_rad=spec.heading_rad, fuel_kg=spec.fuel_kg, payload_kg=204.0)
    ac.set_turbulence(severity=1, wind_20ft_mps=7.5, seed=spec.seed)
    per_s = round(1.0 / ac.dt_s)
    t0 = ac.time_s
    truths = []
    faulted = False
    for k in range(FLIGHT_S):
        if not faulted and k >= spec.fault_time_s:
            faulted = True
            if spec.fault == "leak":
                ac.set_fuel_leak(tank=0, rate_kg_s=spec.size / 3600.0)
            elif spec.fault == "power":
                ac.set_power_fraction(spec.size)
            elif spec.fault == "stop":
                ac.stop_engine()
        if k and k % LEG_S == 0:
            ac.set_autopilot(heading_rad=spec.heading_rad + math.pi * ((k // LEG_S) % 2))
        ac.step(per_s)
        st = ac.state()
        truths.append(Truth.from_state(replace(st, time_s=st.time_s - t0)))
    max_tas = None
    if spec.fault == "power":
        ac.set_autopilot(tas_mps=80.0)
        tail = []
        for _ in range(MAX_TAS_PROBE_S):
            ac.step(per_s)
            tail.append(ac.state().tas_mps)
        max_tas = float(np.mean(tail[-30:]))
    return truths, max_tas


def _first_time(times: np.ndarray, cond: np.ndarray, n: int) -> float | None:
    i = first_persistent(cond, n)
    return None if i is None else float(times[i])


def _leak_sweep(truths: list[Truth], spec: FlightSpec, times: np.ndarray) -> dict:
    """First leak-alarm time for every (q, floor, k, n) of the grid, and the naive per-step
    innovation test's exceedances (default q)."""
    out, naive = {}, None
    for q in LEAK_Q:
        s = replace(DEFAULT_SETTINGS.fuel_filter, leak_rw_kg2_s3=q)
        sensors = Sensors(DEFAULT_SETTINGS.sensors, np.random.default_rng(spec.seed))
        ff = FuelFilter(spec.fuel_kg, specs=DEFAULT_SETTINGS.sensors, settings=s)
        est = []
        for tr in truths:
            m = sensors.measure(tr)
            e = ff.step(m.time_s, m.fuel_flow_kg_s, m.gauge_kg)
            est.append((e.leak_kg_s, e.leak_std_kg_s, e.innovation_kg, e.fuel_std_kg))
        a = np.array(est)
        if q == DEFAULT_SETTINGS.fuel_filter.leak_rw_kg2_s3:
            sp = DEFAULT_SETTINGS.sensors  # per-sample gauge sigma: white and slosh, no inflation
            z = np.abs(a[:, 2]) / np.sqrt(sp.gauge_white_sigma_kg ** 2
                                          + sp.gauge_slosh_sigma_kg ** 2 + a[:, 3] ** 2)
            naive = {"exceedances": int(np.sum(z > NAIVE_Z)),
                     "first_s": _first_time(times, z > NAIVE_Z, 1)}
        for floor, k, n in itertools.product(LEAK_FLOOR_KGH, LEAK_K, LEAK_N):
            cond = (a[:, 0] > floor / 3600.0) & (a[:, 0] > k * a[:, 1])
            out[f"{q:g}|{floor:g}|{k:g}|{n}"] = _first_time(times, cond, n)
    return {"leak": out, "naive": naive}


def _power_sweep(raw_deficit: np.ndarray, times: np.ndarray) -> dict:
    """First power-alarm time for every (tau, threshold, n) of the grid, from the raw
    per-step deficit (the same first-order smoothing as `Awareness`)."""
    out = {}
    for tau in POWER_TAU_S:
        a = 1.0 - math.exp(-1.0 / tau)
        smooth = np.empty_like(raw_deficit)
        valid = np.isfinite(raw_deficit)
        v = None
        for i, x in enumerate(raw_deficit):
            if valid[i]:
                v = x if v is None else v + a * (x - v)
            smooth[i] = 0.0 if v is None else v
        for thr, n in itertools.product(POWER_THRESHOLD, POWER_N):
            out[f"{tau:g}|{thr:g}|{n}"] = _first_time(times, valid & (smooth > thr), n)
    return out


def _running_min_peak(x: np.ndarray, n: int) -> float | None:
    """Largest value that x exceeded for n consecutive steps (max of the n-step running min):
    how close a fault-free stretch came to a persistence alarm."""
    if x.size < n:
        return None
    return float(np.max(np.lib.stride_tricks.sliding_window_view(x, n).min(axis=1)))


def _margins(series: np.ndarray, th) -> dict:
    """Closest approach of the fault-free part of the default run to each alarm's condition."""
    if series.size == 0:
        return {}
    leak, std, deficit = series[:, 0], series[:, 1], series[:, 2]
    return {"leak_over_sigma": _running_min_peak(leak / std, th.leak_steps),
            "leak_kg_h": _running_min_peak(leak * 3600.0, th.leak_steps),
            "leak_alarm_ratio": _running_min_peak(np.minimum(
                leak / th.leak_floor_kg_s, leak / (th.leak_k_sigma * std)), th.leak_steps),
            "deficit": _running_min_peak(deficit, th.deficit_steps)}


def run_flight(spec: FlightSpec) -> dict:
    """Fly, run the default Awareness, sweep the thresholds; a small dict of results."""
    wall0 = time.perf_counter()
    table = PerformanceTable()
    truths, max_tas_true = fly(spec)
    wall_fly = time.perf_counter() - wall0
    aw = Awareness(table, settings=DEFAULT_SETTINGS, seed=spec.seed, fuel_kg0=spec.fuel_kg)
    alarms: dict[str, float] = {}
    at_alarm: dict[str, float] = {}
    raw_deficit, series = [], []
    for tr in truths:
        est, raised = aw.update(tr)
        raw_deficit.append(1.0 - aw.last_power.power_fraction if aw.last_power.valid
                           else math.nan)
        series.append((est.leak_est_kg_s, est.leak_std_kg_s, est.thrust_deficit_frac))
        for al in raised:
            alarms[al.kind] = al.time_s
            if al.kind == "fuel_leak":  # the leak as the alarm's replan is given it
                at_alarm = {"leak_est_kg_s": est.leak_est_kg_s,
                            "leak_std_kg_s": est.leak_std_kg_s}
    times = np.array([tr.time_s for tr in truths])
    clear = times < (spec.fault_time_s if spec.fault else math.inf)
    margin = _margins(np.array(series)[clear], DEFAULT_SETTINGS.thresholds)
    last = truths[-1]
    return {
        "spec": spec.__dict__, "alarms": alarms, "wall_fly_s": wall_fly, "margin": margin,
        "leak_at_alarm": at_alarm,
        "wall_total_s": time.perf_counter() - wall0,
        "end": {"fuel_kg": last.fuel_kg, "fuel_est_kg": est.fuel_est_kg,
                "fuel_std_kg": est.fuel_std_kg, "leak_est_kg_s": est.leak_est_kg_s,
                "leak_std_kg_s": est.leak_std_kg_s, "deficit": est.thrust_deficit_frac,
                "max_tas_est_mps": est.max_tas_est_mps, "max_tas_factor": est.max_tas_factor,
                "fuel_flow_factor": est.fuel_flow_factor, "max_tas_true_mps": max_tas_true,
                "tas_mps": last.tas_mps, "throttle": last.throttle,
                "leak_knots": len(aw.leak.knots_s)},
        "sweep": {**_leak_sweep(truths, spec, times),
                  "power": _power_sweep(np.array(raw_deficit), times)},
    }


def _delays(results: list[dict], kind: str, key=None) -> dict:
    """Detection probability within the flight and delay quantiles, s, of one alarm kind;
    `key` reads a sweep entry instead of the default run's alarm."""
    delays, early = [], 0
    for r in results:
        t = r["alarms"].get(kind) if key is None else key(r)
        if t is None:
            continue
        d = t - r["spec"]["fault_time_s"]
        if d < 0:
            early += 1
        else:
            delays.append(d)
    n = len(results)
    return {"flights": n, "detected": len(delays), "p_detect": len(delays) / n if n else math.nan,
            "alarm_before_fault": early,
            "median_delay_s": float(np.median(delays)) if delays else None,
            "p90_delay_s": float(np.percentile(delays, 90)) if delays else None}


def _false_alarms(results: list[dict], kind: str, key=None) -> dict:
    """Alarms raised with no fault yet: over the whole hour of nominal flights and before the
    fault of the others. Alarms latch, so this counts flights with at least one."""
    seconds, count = 0.0, 0
    for r in results:
        clear_s = FLIGHT_S if r["spec"]["fault"] is None else r["spec"]["fault_time_s"]
        t = r["alarms"].get(kind) if key is None else key(r)
        seconds += clear_s
        count += t is not None and t < clear_s
    hours = seconds / 3600.0
    return {"fault_free_hours": hours, "false_alarms": count,
            "false_alarms_per_flight_hour": count / hours if hours else math.nan}


def _leak_figures(results: list[dict], where: str) -> dict:
    """The leak estimate (kg/h) of the flights that raised a leak alarm, at the alarm or at the
    end of the flight: mean, sd and median, mean sigma, and the fraction of 2-sigma intervals
    that hold the true leak."""
    alarmed = [r for r in results if r.get("leak_at_alarm")]
    est, std = (np.array([r[where][k] for r in alarmed]) * 3600.0
                for k in ("leak_est_kg_s", "leak_std_kg_s"))
    true = np.array([r["spec"]["size"] for r in alarmed])
    if est.size == 0:
        return {"flights": 0}
    return {"flights": int(est.size), "mean_kg_h": float(np.mean(est)),
            "sd_kg_h": float(np.std(est)), "median_kg_h": float(np.median(est)),
            "mean_sigma_kg_h": float(np.mean(std)),
            "coverage_2sigma": float(np.mean(np.abs(est - true) <= 2.0 * std))}


def _leak_coverage(results: list[dict]) -> dict:
    """The leak's estimate right after its alarm and at the end of the flight (README)."""
    return {"at_alarm": _leak_figures(results, "leak_at_alarm"),
            "at_end": _leak_figures(results, "end"),
            "flights_with_a_change_seen": sum(r["end"].get("leak_knots", 0) > 1
                                              for r in results)}


def summarise(results: list[dict]) -> dict:
    """Default-settings figures per case, and the sweep trade-off tables."""
    by_case = {c[0]: [r for r in results if r["spec"]["case"] == c[0]] for c in CASES}
    nominal = by_case["nominal"]
    out: dict = {"default_settings": json.loads(json.dumps(
        DEFAULT_SETTINGS, default=lambda o: o.__dict__)), "cases": {}}
    out["false_alarms"] = {k: _false_alarms(results, k)
                           for k in ("fuel_leak", "power_loss", "engine_stop")}
    alarm_of = {"leak": "fuel_leak", "power": "power_loss", "stop": "engine_stop"}
    for name, fault, _ in CASES:
        rs = by_case[name]
        if not rs or fault is None:
            continue
        case = {"detection": _delays(rs, alarm_of[fault])}
        if fault == "power":
            est = np.array([r["end"]["max_tas_est_mps"] for r in rs])
            true = np.array([r["end"]["max_tas_true_mps"] for r in rs])
            case["max_tas_error_mps"] = {"mean": float(np.mean(est - true)),
                                         "rms": float(np.sqrt(np.mean((est - true) ** 2)))}
            case["deficit_end"] = {"mean": float(np.mean([r["end"]["deficit"] for r in rs])),
                                   "sd": float(np.std([r["end"]["deficit"] for r in rs]))}
        case["fuel_flow_factor_end"] = float(np.mean([r["end"]["fuel_flow_factor"] for r in rs]))
        if fault == "leak":
            err = [(r["end"]["leak_est_kg_s"] - r["spec"]["size"] / 3600)
                   / r["end"]["leak_std_kg_s"] for r in rs]
            case["leak_end_error_in_sigmas"] = {"mean": float(np.mean(err)),
                                                "rms": float(np.sqrt(np.mean(np.square(err))))}
            case["leak_after_alarm"] = _leak_coverage(rs)
        out["cases"][name] = case
    margins = [r["margin"] for r in results if r.get("margin")]
    if margins:
        out["fault_free_margins_max"] = {
            k: max(m[k] for m in margins if m.get(k) is not None) for k in margins[0]}
    fuel_err = [(r["end"]["fuel_est_kg"] - r["end"]["fuel_kg"]) / r["end"]["fuel_std_kg"]
                for r in nominal]
    if fuel_err:
        out["nominal_fuel_error_in_sigmas_rms"] = float(np.sqrt(np.mean(np.square(fuel_err))))
        out["naive_innovation_test"] = {
            "threshold_abs_z": NAIVE_Z,
            "exceedances_per_flight_hour": float(np.mean(
                [r["sweep"]["naive"]["exceedances"] for r in nominal])),
            "flights_with_alarm": sum(1 for r in nominal
                                      if r["sweep"]["naive"]["first_s"] is not None)}
    out["sweep_leak"] = _sweep_table(by_case, "leak", ("leak_2kgh", "leak_10kgh"), "fuel_leak")
    out["sweep_power"] = _sweep_table(by_case, "power", ("power_0.8", "power_0.6"),
                                      "power_loss")
    return out


def _sweep_table(by_case: dict, sweep: str, cases: tuple[str, ...], kind: str) -> list[dict]:
    nominal = by_case["nominal"]
    everything = [r for rs in by_case.values() for r in rs]
    keys = next(iter(nominal))["sweep"][sweep].keys() if nominal else []
    rows = []
    for key in keys:
        def read(r, key=key):
            return r["sweep"][sweep][key]
        row = {"setting": key,
               "fa_per_h": _false_alarms(everything, kind, read)["false_alarms_per_flight_hour"],
               "fa_nominal_flights": _false_alarms(nominal, kind, read)["false_alarms"]}
        for c in cases:
            d = _delays(by_case[c], kind, read)
            row[c] = {k: d[k] for k in ("p_detect", "median_delay_s", "p90_delay_s")}
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> None:
    """Run the Monte Carlo and write the JSON summary (and raw per-flight results)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--flights", type=int, default=10, help="flights per case")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cases", default=",".join(c[0] for c in CASES))
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--out", default="logs/awareness_mc.json")
    parser.add_argument("--resummarise", metavar="FILE",
                        help="recompute the summary of an earlier --out file, fly nothing")
    args = parser.parse_args(argv)
    if args.resummarise:
        with open(args.resummarise) as f:
            saved = json.load(f)
        summary = {**saved["summary"], **summarise(saved["flights"]),
                   "default_settings": saved["summary"]["default_settings"]}
        with open(args.out, "w") as f:
            json.dump({"summary": summary, "flights": saved["flights"]}, f, indent=1,
                      default=float)
        print(json.dumps({k: v for k, v in summary.items() if not k.startswith("sweep")},
                         indent=1, default=float))
        return
    table = PerformanceTable()
    wanted = set(args.cases.split(","))
    specs = [draw_spec(name, fault, size, seed, table)
             for name, fault, size in CASES if name in wanted
             for seed in range(args.first_seed, args.first_seed + args.flights)]
    wall0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_flight, spec) for spec in specs]
        for done, _ in enumerate(as_completed(futures), 1):
            print(f"{done}/{len(specs)} flights, {time.perf_counter() - wall0:.0f} s",
                  file=sys.stderr, flush=True)
        results = [f.result() for f in futures]
    summary = summarise(results)
    summary["wall_s"] = time.perf_counter() - wall0
    summary["flights_per_case"] = args.flights
    summary["mean_wall_per_flight_s"] = float(np.mean([r["wall_total_s"] for r in results]))
    with open(args.out, "w") as f:
        json.dump({"summary": summary, "flights": results}, f, indent=1, default=float)
    brief = {k: v for k, v in summary.items() if not k.startswith("sweep")}
    print(json.dumps(brief, indent=1, default=float))


if __name__ == "__main__":
    main()
