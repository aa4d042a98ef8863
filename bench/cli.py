"""Command-line entry point: one sub-command per module under `bench/commands/`."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from aircraft.errors import AircraftError, InputError
from bench.commands import COMMANDS
from bench.exit_codes import ExitCode
from bench.mcaplog.errors import McapLogError


def build_parser() -> argparse.ArgumentParser:
    """The `bench` argument parser with every registered sub-command."""
    parser = argparse.ArgumentParser(prog="bench", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        p = sub.add_parser(command.NAME, help=command.HELP, description=command.HELP)
        command.add_arguments(p)
        p.set_defaults(handler=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse, dispatch, and turn known errors into one-line messages and exit codes."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on usage errors, 0 on --help
        return int(exc.code or 0)
    try:
        return int(args.handler(args))
    except InputError as exc:
        print(f"bench {args.command}: error: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    except AircraftError as exc:
        print(f"bench {args.command}: failed: {exc}", file=sys.stderr)
        return ExitCode.RUN_FAILED
    except KeyboardInterrupt:
        print(f"bench {args.command}: interrupted", file=sys.stderr)
        return ExitCode.RUN_FAILED
    except McapLogError as exc:  # e.g. the log was finished by a signal the process ignores
        print(f"bench {args.command}: failed: run log: {exc}", file=sys.stderr)
        return ExitCode.RUN_FAILED
    except NotImplementedError as exc:  # e.g. a plan with bypass arcs, not flown yet
        print(f"bench {args.command}: failed: not supported: {exc}", file=sys.stderr)
        return ExitCode.RUN_FAILED
