"""`bench batch [PATHS...] [--jobs N] [--junit FILE] [--json FILE]`: every scenario, headless,
in parallel; exit code the worst of the runs."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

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


def run(args: argparse.Namespace) -> int:
    """Run the batch and print the summary."""
    from bench.batch import junit_xml, run_batch, scenario_paths, summary_lines, worst_exit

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

    rows = run_batch(paths, jobs=args.jobs, seed=args.seed, out_dir=args.out, progress=progress)
    print("\n".join(summary_lines(rows)))
    if args.junit:
        args.junit.write_text(junit_xml(rows))
    if args.json:
        args.json.write_text(json.dumps(
            [{"path": r.path, "exit_code": r.exit_code, "error": r.error, **r.result}
             for r in rows], sort_keys=True))
    code = worst_exit(rows)
    print(f"batch: {len(rows)} scenarios, worst exit {code}")
    return code
