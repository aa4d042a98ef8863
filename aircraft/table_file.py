"""Reading `performance.csv` and `envelope.csv` (format 2) into grids, and the grids of one
payload from them.

The files hold one (TAS, altitude, climb rate) grid per calibrated loading, a (mass, payload)
pair: at every mass of the grid the nominal loading rule's payload (`loading_for_mass`) and the
payloads of `Grid.payload_kg`. `PayloadGrids.for_payload` gives the (TAS, altitude, mass, climb
rate) grids of one payload: the nominal loading's own rows for the nominal payload (so that
`PerformanceTable()` is the table it always was), else at each mass an interpolation in payload
(`aircraft.payload_blend`). Units as in the files, converted to SI here: fuel flow kg/s, power W.
"""

from __future__ import annotations

import csv
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aircraft import payload_blend
from aircraft.errors import PerformanceTableError
from aircraft.loading import NOMINAL_PAYLOAD_KG, loading_for_mass

_STEADY_NUMBERS = ("tas_mps", "alt_m", "mass_kg", "payload_kg", "vs_mps", "fuel_flow_kg_h",
                   "throttle", "shaft_power_kw", "elevator_norm")
_ENVELOPE_NUMBERS = ("alt_m", "mass_kg", "payload_kg", "min_tas_mps", "stall_tas_mps",
                     "max_level_tas_mps")


def read_table_file(path: Path, numeric: tuple[str, ...], text: tuple[str, ...] = ()
                    ) -> tuple[dict[str, str], dict[str, np.ndarray]]:
    """(`# key=value` header lines, column name -> column) of the named columns: floats for
    `numeric`, strings for `text`. PerformanceTableError naming a missing file or column."""
    if not path.is_file():
        raise PerformanceTableError(f"{path}: missing; generate it with `bench calibrate`")
    meta: dict[str, str] = {}
    lines: list[str] = []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            key, sep, value = line[1:].strip().partition("=")
            if sep:
                meta[key] = value
        elif line:
            lines.append(line)
    header = next(csv.reader(lines[:1]), [])
    for name in (*numeric, *text):
        if name not in header:
            raise PerformanceTableError(f"{path}: no column {name!r}; regenerate with "
                                        "`bench calibrate`")
    return meta, _columns(path, header, lines[1:], numeric, text)


def _columns(path: Path, header: list[str], rows: list[str], numeric: tuple[str, ...],
             text: tuple[str, ...]) -> dict[str, np.ndarray]:
    # A failure's status may hold quoted commas: numpy's CSV reader takes quotes, and the csv
    # module splits the few lines that have them.
    try:
        numbers = np.loadtxt(rows, delimiter=",", quotechar='"', dtype=float, ndmin=2,
                             usecols=[header.index(n) for n in numeric])
    except ValueError as exc:
        raise PerformanceTableError(f"{path}: {exc}") from None
    columns = {name: numbers[:, k] for k, name in enumerate(numeric)}
    if text:
        last = max(header.index(n) for n in text)
        cells = [next(csv.reader([r])) if '"' in r else r.split(",", last + 1) for r in rows]
        for name in text:
            k = header.index(name)
            columns[name] = np.array([c[k] for c in cells])
    return columns


@dataclass(frozen=True)
class Axes:
    """Axes of the table (SI): TAS m/s, altitude m, mass kg, climb rate m/s."""

    tas: np.ndarray
    alt: np.ndarray
    mass: np.ndarray
    vs: np.ndarray


@dataclass(frozen=True)
class Grids:
    """The grids of one payload: fuel flow kg/s (tas, alt, mass, vs), throttle and shaft power W
    (tas, alt, mass, vs, 2), full-throttle climb rate m/s (tas, alt, mass), and the envelope's
    minimum, stall and maximum level TAS m/s (alt, mass). NaN where the model did not trim."""

    fuel_flow: np.ndarray
    throttle_power: np.ndarray
    full_throttle_vs: np.ndarray
    v_min: np.ndarray
    v_stall: np.ndarray
    v_max: np.ndarray


@dataclass(frozen=True)
class PayloadGrids:
    """Every calibrated loading's grids; loading s is (mass axis[mass_index[s]], payload[s])."""

    axes: Axes
    mass_index: np.ndarray  # (S,)
    payload_kg: np.ndarray  # (S,)
    steady: np.ndarray  # (S, tas, alt, vs, 4): fuel flow kg/s, throttle, power W, elevator
    full: np.ndarray  # (S, tas, alt, 2): climb rate m/s, elevator
    envelope: np.ndarray  # (S, alt, 3): min, stall, max level TAS m/s

    @classmethod
    def read(cls, perf_path: Path, perf: dict[str, np.ndarray], env_path: Path,
             env: dict[str, np.ndarray]) -> PayloadGrids:
        """From the columns of performance.csv and envelope.csv."""
        ok = perf["status"] == "ok"
        steady, full = perf["kind"] == "steady", perf["kind"] == "full_throttle"
        tas, alt, mass, payload, vs = (perf[c] for c in _STEADY_NUMBERS[:5])
        if not (ok & steady).any():
            raise PerformanceTableError("performance.csv holds no trimmed point")
        axes = Axes(*(np.unique(v[steady]) for v in (tas, alt, mass, vs)))
        loadings = np.unique(np.stack([mass, payload], axis=1), axis=0)
        s = _loading_index(perf_path, loadings, mass, payload)
        it, ia, iv = (np.searchsorted(a, v) for a, v in ((axes.tas, tas), (axes.alt, alt),
                                                         (axes.vs, vs)))
        shape = (len(loadings), axes.tas.size, axes.alt.size)
        values = np.stack([perf["fuel_flow_kg_h"] / 3600.0, perf["throttle"],
                           perf["shaft_power_kw"] * 1000.0, perf["elevator_norm"]], axis=1)
        _check_unique(perf_path, "steady", (s[steady], it[steady], ia[steady], iv[steady]),
                      (*shape, axes.vs.size))
        grid_steady = np.full((*shape, axes.vs.size, 4), np.nan)
        rows = ok & steady
        grid_steady[s[rows], it[rows], ia[rows], iv[rows]] = values[rows]
        grid_full = np.full((*shape, 2), np.nan)
        rows = ok & full
        grid_full[s[rows], it[rows], ia[rows]] = np.stack([vs[rows], values[rows, 3]], axis=1)
        grid_env = np.full((len(loadings), axes.alt.size, 3), np.nan)
        es = _loading_index(env_path, loadings, env["mass_kg"], env["payload_kg"])
        ea = np.searchsorted(axes.alt, env["alt_m"])
        grid_env[es, ea] = np.stack([env[c] for c in _ENVELOPE_NUMBERS[3:]], axis=1)
        found = np.zeros(grid_env.shape[:2], dtype=bool)
        found[es, ea] = True
        if not found.all():
            raise PerformanceTableError(f"{env_path}: no envelope for some altitude and loading "
                                        "of performance.csv; regenerate with `bench calibrate`")
        return cls(axes, np.searchsorted(axes.mass, loadings[:, 0]), loadings[:, 1],
                   grid_steady, grid_full, grid_env)

    def for_payload(self, payload_kg: float) -> Grids:
        """The grids of `payload_kg`: the nominal loading's rows for the nominal payload, else
        interpolated in payload at every mass. PerformanceTableError outside what was
        calibrated at some mass."""
        per_mass = []
        for j, m in enumerate(self.axes.mass):
            idx = np.flatnonzero(self.mass_index == j)
            idx = idx[np.argsort(self.payload_kg[idx])]
            if payload_kg == NOMINAL_PAYLOAD_KG:
                pick = idx[self.payload_kg[idx] == loading_for_mass(float(m))[1]]
                if pick.size != 1:
                    raise PerformanceTableError(
                        f"performance.csv: no rows of the nominal loading at mass {m:g} kg; "
                        "regenerate with `bench calibrate`")
                per_mass.append((self.steady[pick[0]][..., :3], self.full[pick[0]][..., 0],
                                 self.envelope[pick[0]]))
                continue
            try:
                per_mass.append(self._interpolate(payload_kg, idx))
            except ValueError as exc:
                raise PerformanceTableError(f"performance.csv at mass {m:g} kg: {exc}") from None
        steady, full, env = (np.stack(parts, axis=2 if k < 2 else 1)
                             for k, parts in enumerate(zip(*per_mass, strict=True)))
        return Grids(steady[..., 0], steady[..., 1:3], full, env[..., 0], env[..., 1],
                     env[..., 2])

    def _interpolate(self, payload_kg: float, idx: np.ndarray):
        payloads = self.payload_kg[idx]
        st = self.steady[idx]
        elevator = np.broadcast_to(st[..., 3:4], st[..., :3].shape)
        steady = payload_blend.interpolate(payload_kg, payloads, st[..., :3], elevator)
        full = payload_blend.interpolate(payload_kg, payloads, self.full[idx][..., 0],
                                         self.full[idx][..., 1])
        env = payload_blend.interpolate(payload_kg, payloads, self.envelope[idx])
        return steady, full, env


_CACHE: OrderedDict[tuple, tuple[dict[str, str], dict[str, str], PayloadGrids]] = OrderedDict()
_CACHE_SIZE = 4


def load_grids(folder: Path, *, format_version: int
               ) -> tuple[dict[str, str], dict[str, str], PayloadGrids]:
    """(performance.csv's header, envelope.csv's header, the grids) of the table in `folder`;
    PerformanceTableError unless both files are of `format_version`. Kept per process while
    both files are unchanged (same size and modification time), so that a second table, of
    another payload, does not parse the 100,000 rows again."""
    paths = (folder / "performance.csv", folder / "envelope.csv")
    key = tuple((str(p.resolve()), p.stat().st_mtime_ns, p.stat().st_size) if p.is_file()
                else (str(p),) for p in paths)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    perf_meta, perf = read_table_file(paths[0], _STEADY_NUMBERS, ("kind", "status"))
    env_meta, env = read_table_file(paths[1], _ENVELOPE_NUMBERS)
    for path, meta in zip(paths, (perf_meta, env_meta), strict=True):
        if meta.get("format_version") != str(format_version):
            raise PerformanceTableError(
                f"{path}: format_version {meta.get('format_version')!r}, expected "
                f"{format_version}; regenerate with `bench calibrate`")
    grids = PayloadGrids.read(paths[0], perf, paths[1], env)
    for array in (grids.steady, grids.full, grids.envelope):
        array.flags.writeable = False  # shared by every table built from the cache
    _CACHE[key] = (perf_meta, env_meta, grids)
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return _CACHE[key]


def _loading_index(path: Path, loadings: np.ndarray, mass: np.ndarray,
                   payload: np.ndarray) -> np.ndarray:
    """Row of `loadings` (unique (mass, payload) pairs, sorted) of each (mass, payload)."""
    keys = loadings[:, 0] * 1e4 + loadings[:, 1]
    index = np.minimum(np.searchsorted(keys, mass * 1e4 + payload), len(keys) - 1)
    if not (np.array_equal(loadings[index, 0], mass)
            and np.array_equal(loadings[index, 1], payload)):
        raise PerformanceTableError(f"{path}: a loading (mass, payload) that performance.csv "
                                    "does not have; regenerate with `bench calibrate`")
    return index


def _check_unique(path: Path, kind: str, index: tuple[np.ndarray, ...],
                  shape: tuple[int, ...]) -> None:
    flat = np.ravel_multi_index(index, shape)
    if np.unique(flat).size != flat.size:
        raise PerformanceTableError(f"{path}: two {kind} rows for the same point and loading")
