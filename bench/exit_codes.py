"""Process exit codes shared by every sub-command (README "Commands"); which exception gets
which code is decided in `bench.errors.exit_code_of`."""

from enum import IntEnum


class ExitCode(IntEnum):
    """What a `bench` process tells its caller."""

    OK = 0  # every check passed
    CHECK_FAILED = 1  # a constraint or check was violated
    BAD_INPUT = 2  # bad input or usage
    RUN_FAILED = 3  # the run could not complete (diverged, interrupted, internal error)
