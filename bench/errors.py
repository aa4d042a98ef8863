"""Errors of the bench layer; the CLI turns them into one-line messages and exit codes."""

from aircraft.errors import InputError


class ScenarioError(InputError):
    """A scenario file that is malformed or inconsistent; the message names file, key, reason."""

    def __init__(self, path: str, key: str, reason: str):
        super().__init__(f"{path}: {key}: {reason}")
        self.path, self.key, self.reason = path, key, reason
