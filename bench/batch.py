"""Headless batch: many scenarios in parallel over `concurrent.futures`, each run isolated in
its own process; a crashed worker is that run's failure, not the batch's."""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape

from bench.exit_codes import ExitCode


@dataclass
class BatchRow:
    """Outcome of one scenario of a batch."""

    path: str
    exit_code: int
    result: dict = field(default_factory=dict)
    error: str = ""


def _run_one(path: str, seed: int, out_dir: str) -> BatchRow:
    """Worker: load and run one scenario; every known failure becomes an exit code."""
    from aircraft.errors import AircraftError
    from bench.errors import BenchError, exit_code_of
    from bench.run import run_scenario
    from bench.scenario import load_scenario

    try:
        sc = load_scenario(path)
        result = run_scenario(sc, seed=seed, out_dir=Path(out_dir))
    except (BenchError, AircraftError, NotImplementedError) as exc:
        return BatchRow(path, exit_code_of(exc), error=str(exc))
    code = ExitCode.OK if result.verdict == "pass" else ExitCode.CHECK_FAILED
    return BatchRow(path, code, result=result.as_dict())


def scenario_paths(paths: list[Path]) -> list[Path]:
    """Expand folders to their *.toml files, sorted; keep files as given."""
    out: list[Path] = []
    for p in paths:
        out.extend(sorted(p.glob("*.toml")) if p.is_dir() else [p])
    return out


def run_batch(paths: list[Path], *, jobs: int, seed: int = 0, out_dir: Path = Path("logs"),
              executor: Executor | None = None, progress=None,
              worker: Callable[[str, int, str], BatchRow] = _run_one) -> list[BatchRow]:
    """Run every scenario; rows in the order of `paths`.

    `executor` is any `concurrent.futures.Executor` (default: a ProcessPoolExecutor of `jobs`
    processes, shut down at the end; a given one is left open), e.g. a Dask client's
    `get_executor()`. `worker(path, seed, out_dir)` runs one scenario (tests pass fakes).
    """
    own = executor is None
    pool = executor or ProcessPoolExecutor(max_workers=jobs)
    try:
        futures = [pool.submit(worker, str(p), seed, str(out_dir)) for p in paths]
        rows = []
        for p, fut in zip(paths, futures, strict=True):
            try:
                row = fut.result()
            except BrokenProcessPool as exc:
                row = BatchRow(str(p), ExitCode.RUN_FAILED, error=f"worker died: {exc}")
            except Exception as exc:  # a crash inside the worker is this run's failure
                row = BatchRow(str(p), ExitCode.RUN_FAILED,
                               error=f"{type(exc).__name__}: {exc}")
            rows.append(row)
            if progress:
                progress(row)
        return rows
    finally:
        if own:
            pool.shutdown()


def row_dicts(rows: list[BatchRow]) -> list[dict]:
    """The `--json` objects: each run's `bench run --json` object with path, exit_code, error."""
    return [{"path": r.path, "exit_code": r.exit_code, "error": r.error, **r.result}
            for r in rows]


def worst_exit(rows: list[BatchRow]) -> int:
    """The batch's exit code: the worst of its runs (3 > 2 > 1 > 0)."""
    return max((r.exit_code for r in rows), default=ExitCode.OK)


def junit_xml(rows: list[BatchRow]) -> str:
    """JUnit XML: one test suite per scenario, one test case per check."""
    suites = []
    for r in rows:
        name = escape(r.result.get("scenario", Path(r.path).stem))
        cases = []
        if r.error or not r.result:
            cases.append(f'    <testcase classname="{name}" name="run"><error message='
                         f'"{escape(r.error, {chr(34): "&quot;"})}"/></testcase>')
        for c in r.result.get("checks", []):
            body = ""
            if not c["passed"]:
                msg = f"{c['name']}: {c['value']} {c['unit']} against limit {c['limit']}"
                body = f'<failure message="{escape(msg, {chr(34): "&quot;"})}"/>'
            cases.append(f'    <testcase classname="{name}" name="{escape(c["name"])}">'
                         f"{body}</testcase>")
        failures = sum(1 for c in r.result.get("checks", []) if not c["passed"])
        errors = 1 if (r.error or not r.result) else 0
        suites.append(f'  <testsuite name="{name}" tests="{len(cases)}" failures="{failures}" '
                      f'errors="{errors}">\n' + "\n".join(cases) + "\n  </testsuite>")
    return '<?xml version="1.0" encoding="UTF-8"?>\n<testsuites>\n' + "\n".join(suites) + \
        "\n</testsuites>\n"


def summary_lines(rows: list[BatchRow]) -> list[str]:
    """Compact table: per scenario verdict, fuel and time planned vs flown."""
    def f(x, p=1):
        return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{p}f}"
    lines = [f"{'scenario':<22}{'exit':>5}{'fuel plan':>11}{'flown':>8}{'time plan':>11}"
             f"{'flown':>8}  failed checks / error"]
    for r in rows:
        res = r.result
        failed = [c["name"] for c in res.get("checks", []) if not c["passed"]]
        lines.append(
            f"{res.get('scenario', Path(r.path).stem):<22}{r.exit_code:>5}"
            f"{f(res.get('fuel_planned_kg'), 2):>11}{f(res.get('fuel_flown_kg'), 2):>8}"
            f"{f(res.get('duration_planned_s'), 0):>11}{f(res.get('duration_flown_s'), 0):>8}"
            f"  {', '.join(failed) or r.error}")
    return lines
