"""`bench calibrate`: regenerate the aircraft's performance table by trimming the model, or
(`--turbulence`) the turbulence costs by flying it in closed loop."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from bench.exit_codes import ExitCode

NAME = "calibrate"
HELP = ("trim the JSBSim model over the TAS/altitude/mass/climb-rate grid and write the table; "
        "--turbulence: fly it in turbulence and write what turbulence costs; --takeoff: fly "
        "take-offs and write what they cost; --landing: fly landings and write what they cost")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("--model", default="male", help="aircraft model folder (default male)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="worker processes (default: all cores)")
    parser.add_argument("--turbulence", action="store_true",
                        help="only the turbulence costs (turbulence.csv, about 300 flights of "
                             "17 min simulated each, from the current table's speed band)")
    parser.add_argument("--takeoff", action="store_true",
                        help="only the take-off costs (takeoff.csv, 100 take-offs flown from "
                             "rest to 500 m above the runway)")
    parser.add_argument("--landing", action="store_true",
                        help="only the landing costs (landing.csv, 144 landings flown from the "
                             "FAF to a stop)")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default: beside the model, aircraft/MODEL/)")


def run(args: argparse.Namespace) -> int:
    """Calibrate and say where the table went."""
    from aircraft.calibrate import calibrate

    if args.out is not None and not args.out.is_dir():
        print(f"bench calibrate: error: --out {args.out}: not a directory", file=sys.stderr)
        return ExitCode.BAD_INPUT
    if args.jobs < 1:
        print(f"bench calibrate: error: --jobs {args.jobs}: must be >= 1", file=sys.stderr)
        return ExitCode.BAD_INPUT

    def progress(msg: str) -> None:
        print(f"  {msg}", file=sys.stderr)

    if args.turbulence + args.takeoff + args.landing > 1:
        print("bench calibrate: error: --turbulence, --takeoff, --landing: one at a time",
              file=sys.stderr)
        return ExitCode.BAD_INPUT
    if args.landing:
        from bench.calibration.landing import calibrate_landing
        path = calibrate_landing(args.out, model=args.model, jobs=args.jobs, progress=progress)
        print(f"wrote {path}")
        return ExitCode.OK
    if args.takeoff:
        from bench.calibration.takeoff import calibrate_takeoff
        path = calibrate_takeoff(args.out, model=args.model, jobs=args.jobs, progress=progress)
        print(f"wrote {path}")
        return ExitCode.OK
    if args.turbulence:
        from bench.calibration.turbulence import FLIGHTS_FILE_NAME, calibrate_turbulence
        path = calibrate_turbulence(args.out, model=args.model, jobs=args.jobs,
                                    progress=progress)
        print(f"wrote {path}\nwrote {path.with_name(FLIGHTS_FILE_NAME)}")
        return ExitCode.OK
    perf, env = calibrate(args.out, model=args.model, jobs=args.jobs, progress=progress)
    print(f"wrote {perf}\nwrote {env}")
    return ExitCode.OK
