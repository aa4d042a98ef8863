"""`bench batch [PATHS...] [--jobs N] [--junit FILE] [--json FILE] [--report-dir DIR]
[--dask ADDRESS]`: every scenario, headless, in parallel (local processes or a Dask cluster);
exit code the worst of the runs."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from bench.errors import UsageError
from bench.exit_codes import ExitCode

NAME = "batch"
HELP = "run many scenarios headless in parallel and summarise; exit code the worst run's"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("paths", nargs="*", type=Path, default=[Path("scenarios")],
                        help="scenario files or folders (default: scenarios/)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("logs"), help="where the logs go")
    parser.add_argument("--junit", type=Path, default=None, help="write JUnit XML here")
    parser.add_argument("--json", type=Path, default=None, help="write the results as JSON here")
    parser.add_argument("--report-dir", type=Path, default=None,
                        help="write the summary figure summary.png here (default: beside the "
                             "--json file; neither given: no figure)")
    parser.add_argument("--dask", metavar="ADDRESS", default=None,
                        help="run on an existing Dask distributed cluster (scheduler address, "
                             "e.g. tcp://host:8786; needs the 'dask' extra); --jobs is ignored")


def _dask_executor(address: str):
    """(client, executor) of the Dask scheduler at `address`; a one-line error otherwise."""
    try:
        from distributed import Client
    except ImportError:
        raise UsageError("--dask needs Dask distributed: pip install 'male-bench[dask]'") \
            from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise UsageError(f"--dask {address}: cannot connect to the scheduler: "
                          f"{type(exc).__name__}: {exc}".splitlines()[0]) from None
    return client, client.get_executor()


def run(args: argparse.Namespace) -> int:
    """Run the batch and print the summary."""
    from bench.batch import (
        junit_xml,
        row_dicts,
        run_batch,
        scenario_paths,
        summary_lines,
        worst_exit,
    )

    if args.jobs < 1:
        print(f"bench batch: error: --jobs {args.jobs}: must be >= 1", file=sys.stderr)
        return ExitCode.BAD_INPUT
    paths = scenario_paths(args.paths)
    missing = [p for p in paths if not p.is_file()]
    if missing or not paths:
        what = missing[0] if missing else ", ".join(map(str, args.paths))
        print(f"bench batch: error: {what}: no scenario file", file=sys.stderr)
        return ExitCode.BAD_INPUT

    def progress(row):
        print(f"  done {row.path}: exit {row.exit_code}", file=sys.stderr, flush=True)

    client = executor = None
    if args.dask:
        try:
            client, executor = _dask_executor(args.dask)
        except UsageError as exc:
            print(f"bench batch: error: {exc}", file=sys.stderr)
            return ExitCode.BAD_INPUT
    try:
        rows = run_batch(paths, jobs=args.jobs, seed=args.seed, out_dir=args.out,
                         progress=progress, executor=executor)
    finally:
        if client is not None:
            client.close()
    print("\n".join(summary_lines(rows)))
    if args.junit:
        args.junit.write_text(junit_xml(rows))
    if args.json:
        args.json.write_text(json.dumps(row_dicts(rows), sort_keys=True))
    figure_dir = args.report_dir or (args.json.parent if args.json else None)
    if figure_dir is not None:
        from bench.report.batch_figure import write_batch_figure

        figure_dir.mkdir(parents=True, exist_ok=True)
        print(f"summary figure: {write_batch_figure(row_dicts(rows), figure_dir / 'summary.png')}")
    code = worst_exit(rows)
    print(f"batch: {len(rows)} scenarios, worst exit {code}")
    return code
