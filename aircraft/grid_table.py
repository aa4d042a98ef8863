"""A calibrated table on a full regular grid (the take-off's and the landing's costs): read
from its file with the model's hash checked, interpolated linearly in every axis; a query
outside the grid is an error naming the file, the axis and the calibrated range."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from aircraft.calibrate import model_hash
from aircraft.errors import PerformanceTableError
from aircraft.table_file import read_table_file


class GridTable:
    """`values` of a table file interpolated on its `axes` (column names)."""

    def __init__(self, path: Path, *, axes: tuple[str, ...], values: tuple[str, ...],
                 model: str, regenerate: str):
        self.path = Path(path)
        self.axis_names = axes
        self.meta, cols = read_table_file(self.path, (*axes, *values))
        if self.meta.get("model_sha256") != model_hash(model):
            raise PerformanceTableError(f"{self.path}: made for another version of the model "
                                        f"{model!r}; regenerate with `{regenerate}`")
        self.axes = tuple(np.unique(cols[a]) for a in axes)
        shape = tuple(len(a) for a in self.axes)
        if int(np.prod(shape)) != len(cols[axes[0]]):
            raise PerformanceTableError(f"{self.path}: not a full regular grid over {axes}")
        order = np.lexsort(tuple(cols[a] for a in reversed(axes)))
        self._interp = {v: RegularGridInterpolator(self.axes, cols[v][order].reshape(shape),
                                                   bounds_error=True) for v in values}

    def limits(self) -> dict[str, tuple[float, float]]:
        """Each axis's range (its name -> (min, max))."""
        return {a: (float(ax[0]), float(ax[-1]))
                for a, ax in zip(self.axis_names, self.axes, strict=True)}

    def at(self, point: tuple[float, ...]) -> dict[str, float]:
        """Every value at `point` (one coordinate per axis, in the axes' order)."""
        for name, x, (lo, hi) in zip(self.axis_names, point, self.limits().values(),
                                     strict=True):
            if not lo - 1e-9 <= x <= hi + 1e-9:
                raise PerformanceTableError(
                    f"{self.path}: {name} {x:g} outside the calibrated {lo:g}..{hi:g}")
        q = np.array([[min(max(x, ax[0]), ax[-1]) for x, ax in zip(point, self.axes,
                                                                     strict=True)]])
        return {k: float(f(q)[0]) for k, f in self._interp.items()}
