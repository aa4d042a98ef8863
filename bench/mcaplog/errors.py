"""Exceptions of the MCAP logging layer; messages name the topic or file, field and reason."""

from __future__ import annotations


class McapLogError(Exception):
    """Base of every error raised by `bench.mcaplog`."""


class MessageValidationError(McapLogError, ValueError):
    """A message does not match its channel's schema (or cannot be encoded as JSON).

    `topic` is the channel, `field` a JSON-pointer-like path to the offending field
    ("" for the message itself), `reason` what is wrong with it.
    """

    def __init__(self, topic: str, field: str, reason: str) -> None:
        self.topic = topic
        self.field = field
        self.reason = reason
        where = f"field '{field}'" if field else "message"
        super().__init__(f"topic {topic}: {where}: {reason}")


class UnknownTopicError(McapLogError, KeyError):
    """A message was written to a topic that has no schema registered."""

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


class WriterStateError(McapLogError, RuntimeError):
    """The writer was used out of order: written to before `open()` or after `close()`."""


class LogReadError(McapLogError):
    """A log file cannot be read: missing, not MCAP, or not written by this package."""



class LogWriteError(McapLogError):
    """The log file cannot be created or written (read-only or missing folder, full disk); the
    message names the file and the operating system's reason."""
