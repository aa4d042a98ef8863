"""Command-line entry point: one sub-command per module under `bench/commands/`."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from bench.commands import COMMANDS
from bench.errors import CLI_HANDLED, exit_code_of, message_of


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
    except CLI_HANDLED as exc:  # the code and the words come from bench.errors alone
        print(f"bench {args.command}: {message_of(exc)}", file=sys.stderr)
        return exit_code_of(exc)
