"""The bench's exceptions, and the one place where every layer's exceptions get an exit code.

This module is at the top of the layering: it may import the lower layers' errors (aircraft,
guidance, the MCAP log) to classify them, and they never import it. The bench's own tree:

    BenchError
    ├── InputError (exit 2: bad input or usage)
    │   ├── ScenarioError   a scenario file malformed or inconsistent
    │   ├── ReportError     a run log `bench report` cannot read, or a report it cannot write
    │   └── UsageError      a bad option value
    └── RunError (exit 3: the run could not complete)
        └── SupervisorError the supervisor driven in a way its net forbids (a bench bug)
    Interrupted (a KeyboardInterrupt, exit 3): SIGINT or SIGTERM, naming the signal

`exit_code_of(exc)` classifies any exception (README "Commands": 0 pass, 1 a check failed,
2 bad input or usage, 3 could not complete); `message_of(exc)` is its one-line reason. An
exception of no class named here is an internal error (a bug): `bench.cli` saves its trace.
"""

from __future__ import annotations

from aircraft import errors as aircraft_errors
from bench.exit_codes import ExitCode
from bench.mcaplog.errors import LogReadError, McapLogError
from guidance.flight_plan import FlightPlanError
from planner.optw import OptwFormatError
from planner.search import MissionTooLargeError

__all__ = ["CLI_HANDLED", "BenchError", "ExitCode", "InputError", "Interrupted", "ReportError",
           "RunError", "ScenarioError", "SupervisorError", "UsageError", "exit_code_of",
           "is_known", "message_of", "one_line"]

MAX_MESSAGE_CHARS = 500  # a one-line message is cut here: a crafted input can make it huge


class BenchError(Exception):
    """Base of every error the bench layer raises (not an aircraft error)."""


class InputError(BenchError):
    """Bad input or usage: the user can fix it (exit 2)."""


class RunError(BenchError):
    """The run could not complete (exit 3)."""


class ScenarioError(InputError):
    """A scenario file that is malformed or inconsistent; the message names file, key, reason."""

    def __init__(self, path: str, key: str, reason: str):
        super().__init__(f"{path}: {key}: {reason}")
        self.path, self.key, self.reason = path, key, reason


class ReportError(InputError):
    """A log that `bench report` cannot read: the message names the file and the reason."""


class UsageError(InputError):
    """A bad option value; the message is one line."""


class SupervisorError(RunError):
    """The supervisor was driven in a way its net does not allow: a bench bug (exit 3)."""


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM received: the run was stopped (exit 3); `signal_name` says which."""

    def __init__(self, signal_name: str):
        super().__init__(signal_name)
        self.signal_name = signal_name


#: The classes `bench.cli.main` reports with their own code and one-line message; any other
#: exception is an internal error (exit 3, one line, the trace saved to a file).
CLI_HANDLED: tuple[type[BaseException], ...] = (
    BenchError, aircraft_errors.AircraftError, FlightPlanError, KeyboardInterrupt, McapLogError,
    NotImplementedError, OSError, OptwFormatError, MissionTooLargeError)

# Most specific first: the first class `exc` is an instance of gives its code.
_CODES: tuple[tuple[type[BaseException], ExitCode], ...] = (
    (InputError, ExitCode.BAD_INPUT),
    (RunError, ExitCode.RUN_FAILED),
    # aircraft: unknown model, missing file, bad initial condition or property, stale table
    (aircraft_errors.InputError, ExitCode.BAD_INPUT),
    # aircraft: no trim, diverged simulation
    (aircraft_errors.AircraftError, ExitCode.RUN_FAILED),
    # guidance rejects a plan the bench derived from the planner's: planner and guidance
    # disagree, the flight cannot go on (no user input reaches guidance unvalidated)
    (FlightPlanError, ExitCode.RUN_FAILED),
    # a log file given that is missing, not MCAP or not ours
    (LogReadError, ExitCode.BAD_INPUT),
    # an OPTW instance file that is malformed (file, line, column, field named)
    (OptwFormatError, ExitCode.BAD_INPUT),
    # a mission too large for the planner's wall-time budget (the limit named)
    (MissionTooLargeError, ExitCode.BAD_INPUT),
    # writer used out of order (e.g. finished by a signal), message not as its schema says
    (McapLogError, ExitCode.RUN_FAILED),
    (KeyboardInterrupt, ExitCode.RUN_FAILED),
    (NotImplementedError, ExitCode.RUN_FAILED),  # e.g. a plan with bypass arcs, not flown yet
    # the file system refused: --out read-only, a file, below a file; a full disk
    (OSError, ExitCode.RUN_FAILED),
)


def exit_code_of(exc: BaseException) -> ExitCode:
    """The exit code `exc` means; any exception not named here is an internal error (3)."""
    for cls, code in _CODES:
        if isinstance(exc, cls):
            return code
    return ExitCode.RUN_FAILED


def is_known(exc: BaseException) -> bool:
    """Whether `exc` is of a class with its own message (else it is an internal error)."""
    return isinstance(exc, CLI_HANDLED)


def one_line(text: str) -> str:
    """`text` as one line: its first non-empty line, cut to MAX_MESSAGE_CHARS."""
    first = next((line.strip() for line in str(text).splitlines() if line.strip()), "")
    if len(first) > MAX_MESSAGE_CHARS:
        first = first[: MAX_MESSAGE_CHARS - 3] + "..."
    return first


def _os_error_text(exc: OSError) -> str:
    """'PATH: reason' (both paths for a rename or link) or the reason alone."""
    reason = exc.strerror or type(exc).__name__
    paths = [p for p in (exc.filename, exc.filename2) if p is not None]
    if not paths:
        return f"{reason}: {exc}" if exc.strerror is None and str(exc) else reason
    return f"{' -> '.join(map(str, paths))}: {reason}"


def message_of(exc: BaseException) -> str:
    """One line saying what went wrong, prefixed as `bench` prints it after 'CMD: '."""
    if isinstance(exc, Interrupted):
        return f"interrupted ({exc.signal_name})"
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted"
    kind = "error" if exit_code_of(exc) == ExitCode.BAD_INPUT else "failed"
    if isinstance(exc, McapLogError):
        return one_line(f"{kind}: run log: {exc}")
    if isinstance(exc, NotImplementedError):
        return one_line(f"{kind}: not supported: {exc}")
    if isinstance(exc, OSError) and not isinstance(exc, BenchError):
        return one_line(f"{kind}: {_os_error_text(exc)}")
    return one_line(f"{kind}: {exc}")
