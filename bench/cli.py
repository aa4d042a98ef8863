"""Command-line entry point: one sub-command per module under `bench/commands/`."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import tempfile
import traceback
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

from bench.commands import COMMANDS
from bench.errors import ExitCode, Interrupted, exit_code_of, is_known, message_of, one_line

_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)  # both end a command with exit 3
_TRACE_SUFFIX = ".trace.txt"
_MAX_TRACE_NAMES = 1000  # NAME.trace.txt, NAME-2.trace.txt, ... before giving up on a folder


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
    """Parse, dispatch, and turn every exception into one line and an exit code (0-3)."""
    command, args = "?", None
    with _stop_signals_raise():
        try:
            parser = build_parser()
            try:
                args = parser.parse_args(argv)
            except SystemExit as exc:  # argparse exits 2 on usage errors, 0 on --help
                return _exit_status(exc)
            command = args.command
            return _checked_code(args.handler(args))
        except BaseException as exc:
            return _report(command, exc, args)


@contextmanager
def _stop_signals_raise() -> Iterator[None]:
    """SIGINT and SIGTERM raise `Interrupted` once; a repeated one is ignored while the first
    unwinds (so the log can still be finished). Only in this process: a forked worker keeps
    the default behaviour (SIGTERM ends it, SIGINT raises KeyboardInterrupt)."""
    if not _in_main_thread():  # signal handlers can only be set from the main thread
        yield
        return
    owner = os.getpid()
    received: list[str] = []

    def on_signal(signum: int, frame: FrameType | None) -> None:
        name = signal.Signals(signum).name
        if os.getpid() != owner:  # a child forked by a pool: behave as Python would
            if signum == signal.SIGINT:
                raise KeyboardInterrupt
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        received.append(name)
        if len(received) == 1:
            raise Interrupted(name)

    previous = {s: signal.getsignal(s) for s in _STOP_SIGNALS}
    for s in _STOP_SIGNALS:
        if previous[s] is not None:
            signal.signal(s, on_signal)
    try:
        yield
    finally:
        for s in _STOP_SIGNALS:
            if previous[s] is not None:
                signal.signal(s, signal.SIG_IGN if received else previous[s])


def _in_main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _exit_status(exc: SystemExit) -> int:
    """The code argparse (or a handler) exited with, as one of ours."""
    code = exc.code
    if code is None:
        return ExitCode.OK
    if isinstance(code, int) and code in set(ExitCode):
        return code
    if not isinstance(code, int):  # sys.exit("message") prints the message, exits 1
        print(one_line(str(code)), file=sys.stderr)
    return ExitCode.RUN_FAILED


def _checked_code(code: object) -> int:
    """A handler's return value; anything but 0-3 is a bug."""
    if isinstance(code, int) and not isinstance(code, bool) and code in set(ExitCode):
        return int(code)
    raise TypeError(f"command returned {code!r}, not an exit code")


def _report(command: str, exc: BaseException, args: argparse.Namespace | None) -> int:
    """Print the one line for `exc` and give its code; an unknown class is an internal error."""
    try:
        if isinstance(exc, SystemExit):
            return _exit_status(exc)
        if is_known(exc):
            print(f"bench {command}: {message_of(exc)}", file=sys.stderr)
            return exit_code_of(exc)
        where = _save_trace(exc, args)
        print(f"bench {command}: internal error: {type(exc).__name__}: "
              f"{one_line(str(exc))} ({where})", file=sys.stderr)
        return ExitCode.RUN_FAILED
    except BaseException:
        return ExitCode.RUN_FAILED


def _trace_dirs(args: argparse.Namespace | None) -> list[Path]:
    """Where a trace may go, best first: beside the logs (`--out`), the cwd, the temp dir."""
    dirs = []
    out = getattr(args, "out", None)
    if isinstance(out, Path) and out.is_dir():
        dirs.append(out)
    return [*dirs, Path.cwd(), Path(tempfile.gettempdir())]


def _trace_stem(args: argparse.Namespace | None) -> str:
    """`<input name>-seed<N>` as the log is named, or `bench-<command>`."""
    from bench.mcaplog.writer import safe_log_stem

    source = getattr(args, "scenario", None) or getattr(args, "log", None)
    stem = f"bench-{getattr(args, 'command', 'main')}"
    if isinstance(source, Path):
        stem = safe_log_stem(source.name.split(".", 1)[0] or stem)
    seed = getattr(args, "seed", None)
    return f"{stem}-seed{seed}" if isinstance(seed, int) else stem


def _save_trace(exc: BaseException, args: argparse.Namespace | None) -> str:
    """Write the full trace to a new file; 'trace saved to PATH' (or why it could not be)."""
    text = "".join(traceback.format_exception(exc))
    stem, reason = _trace_stem(args), "no folder to write to"
    for folder in _trace_dirs(args):
        for k in range(1, _MAX_TRACE_NAMES + 1):
            path = folder / f"{stem}{'' if k == 1 else f'-{k}'}{_TRACE_SUFFIX}"
            try:
                with open(path, "x", encoding="utf-8") as f:
                    f.write(text)
                return f"trace saved to {path}"
            except FileExistsError:
                continue
            except OSError as err:
                reason = f"{folder}: {err.strerror}"
                break
    return f"trace not saved: {reason}"
