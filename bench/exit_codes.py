"""Process exit codes shared by every sub-command (see DESIGN.md, 'Interface')."""

from enum import IntEnum


class ExitCode(IntEnum):
    """What a `bench` process tells its caller."""

    OK = 0  # every check passed
    CHECK_FAILED = 1  # a constraint or check was violated
    BAD_INPUT = 2  # bad input or usage
    RUN_FAILED = 3  # the run could not complete (diverged, internal error)
