"""`RunLogWriter`: one crash-safe, deterministic MCAP file per run.

The file is written by Foxglove's SDK (`foxglove-sdk`: its MCAP writer is Rust, about 2 µs a
message against about 5 µs for the pure-Python `mcap` writer, which matters at the state rate);
files are read back with the `mcap` library, Foxglove's reference reader.

The file is written as `NAME.mcap.partial` and renamed to `NAME.mcap` once `finish()` has
written the summary: on a normal end, on an exception in the `with` block, and on SIGINT or
SIGTERM. A run never overwrites another's file: the `.partial` is created exclusively
(`NAME-2.mcap.partial`, ... when taken) and the finished file is hard-linked to the first of
`NAME.mcap`, `NAME-2.mcap`, ... that does not exist (`RunLogWriter.path` then names it).

A chunk is closed and flushed to the operating system before it would exceed
`chunk_size_bytes` (uncompressed) or span `flush_interval_s` of simulated time, so a writer
killed with SIGKILL loses at most the chunk it was filling (`reader.recover_partial` reads the
rest). The interval's default is 60 s: closing a chunk costs 0.2-0.9 ms whatever its size
(2.4 µs per /state message at 10 s, 0.4 µs at 60 s), and 60 s of a flight flown at a few
hundred times real time is a fraction of a second of wall time.

The messages of `write_encoded` are handed to the SDK `batch_messages` at a time (and always
before a chunk is closed, a metadata record written or the file closed), in the order they
were written: the file is the same bytes as with each handed over at once. They are also
handed over as soon as the chunk being filled has become old, so that a chunk closed by time
is on disk as before (a writer killed loses the chunk it was filling and what is held; a
chunk full by size closes up to `batch_messages` - 1 messages late). Between two of the
flight loop's writes JSBSim's steps have evicted the caches, and a lone SDK call then costs
about 7 µs against 1 µs in a batch.

Log time is simulated time in nanoseconds. Nothing in the file depends on the wall clock, and
messages are canonical JSON or packed protobuf, so one sequence of calls always gives the same
bytes.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import signal
import threading
import unicodedata
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from types import FrameType, TracebackType
from typing import IO, Any, Self

import foxglove
from foxglove.mcap import MCAPCompression, MCAPWriteOptions, MCAPWriter

from bench.mcaplog import protobuf, schemas
from bench.mcaplog.encoding import NS_PER_S, encode_message, seconds_to_ns
from bench.mcaplog.errors import (
    LogWriteError,
    MessageValidationError,
    UnknownTopicError,
    WriterStateError,
)

LIBRARY = "male-bench mcaplog"  # the `library` of files the bench rewrites (salvage, tests)
RUN_METADATA = "run"  # metadata record with the scenario name and the seed
END_METADATA = "run_end"  # metadata record written by close(): status, reason, message count
_FAST_TIME_LIMIT_S = 1e9  # log times below it (31 years) take the inline conversion
_MESSAGE_RECORD_OVERHEAD = 31  # opcode, length, channel id, sequence, log and publish times
_COMPRESSION = {"zstd": MCAPCompression.Zstd, "lz4": MCAPCompression.Lz4, "none": None}
_SIGNALS = (signal.SIGINT, signal.SIGTERM)
PARTIAL_SUFFIX = ".partial"
MAX_STEM_CHARS = 100  # a log's name from a scenario name: short enough for any file system
MAX_UNIQUE_NAMES = 10_000  # NAME, NAME-2, ... tried before a folder counts as full
_UNSAFE_CATEGORIES = ("C", "Zl", "Zp")  # control, format, surrogate, unassigned; line breaks
_NO_HARD_LINKS = {errno.EPERM, errno.EOPNOTSUPP, errno.ENOTSUP, errno.ENOSYS, errno.EMLINK,
                  errno.EXDEV}  # file systems without link(2): reserve the name, then replace


def partial_path(path: str | os.PathLike[str]) -> Path:
    """Where the log of final path `path` is written until it is finished (if not taken)."""
    return Path(f"{os.fspath(path)}{PARTIAL_SUFFIX}")


def safe_log_stem(name: str) -> str:
    """A file-name stem from `name`: no path separator, no control or format character, no
    leading dot, at most MAX_STEM_CHARS characters ('run' if nothing is left)."""
    chars = ["_" if c in "/\\" or c == os.sep or c == os.altsep
             or unicodedata.category(c).startswith(_UNSAFE_CATEGORIES) else c for c in str(name)]
    stem = "".join(chars).lstrip(". ")[:MAX_STEM_CHARS].rstrip(" ")
    return stem or "run"


def log_path(out_dir: str | os.PathLike[str], name: str, seed: int) -> Path:
    """`out_dir/NAME-seedN.mcap`, NAME made safe; refuses anything that would leave out_dir."""
    out = Path(out_dir)
    path = out / f"{safe_log_stem(name)}-seed{int(seed)}.mcap"
    if Path(os.path.normpath(path)).parent != Path(os.path.normpath(out)):
        raise ValueError(f"log name {name!r} would leave {out}")
    return path


def unique_names(path: Path, suffix: str = "") -> Iterator[Path]:
    """`NAME.mcap<suffix>`, `NAME-2.mcap<suffix>`, ...: the names a log may take, in order
    (made as they are tried: the first is nearly always free)."""
    stem = path.name[: -len(path.suffix)] if path.suffix else path.name
    return (path.with_name(f"{stem}{'' if k == 1 else f'-{k}'}{path.suffix}{suffix}")
            for k in range(1, MAX_UNIQUE_NAMES + 1))


def _create_exclusive(path: Path) -> tuple[IO[bytes], Path]:
    """Create the first free `.partial` name for `path` (O_EXCL: never an existing file)."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for candidate in unique_names(path, PARTIAL_SUFFIX):
        try:
            fd = os.open(candidate, flags, 0o666)
        except FileExistsError:
            continue
        except OSError as exc:
            raise LogWriteError(f"{candidate}: cannot create the log: "
                                f"{exc.strerror or exc}") from None
        return os.fdopen(fd, "wb"), candidate
    raise LogWriteError(f"{path}: cannot create the log: {MAX_UNIQUE_NAMES} names taken")


def _publish(partial: Path, path: Path) -> Path:
    """Give the finished `partial` the first free name of `unique_names(path)`, atomically and
    without overwriting anything; the name it got."""
    for candidate in unique_names(path):
        try:
            os.link(partial, candidate)
        except FileExistsError:
            continue
        except OSError as exc:
            if exc.errno not in _NO_HARD_LINKS:
                raise LogWriteError(f"{partial} -> {candidate}: cannot rename the finished "
                                    f"log: {exc.strerror or exc}") from None
            if not _reserve_and_replace(partial, candidate):
                continue
            return candidate
        partial.unlink()
        return candidate
    raise LogWriteError(f"{path}: cannot name the finished log: {MAX_UNIQUE_NAMES} names taken")


def _reserve_and_replace(partial: Path, candidate: Path) -> bool:
    """Without hard links: claim `candidate` with an empty O_EXCL file, then replace it (ours)."""
    try:
        os.close(os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except FileExistsError:
        return False
    except OSError as exc:
        raise LogWriteError(f"{candidate}: cannot name the finished log: "
                            f"{exc.strerror or exc}") from None
    os.replace(partial, candidate)
    return True


class RunLogWriter:
    """Writes one run's MCAP log; use as a context manager (or `open()` ... `close()`).

    `path` is the name wanted and must end in `.mcap`; once closed, `path` is the name the
    file got (`NAME-2.mcap`, ... when `NAME.mcap` exists) and `partial_path` the one it had.
    `scenario` and `seed` go into the `run` metadata record; `metadata` adds more records
    (name -> {key: value}, strings only), written
    in name order. `topics` maps topic -> schema name (default `schemas.DEFAULT_TOPICS`).
    `validate=True` checks every message against its schema before writing it (needs
    `jsonschema`; slower, meant for tests). With `handle_signals`, SIGINT and SIGTERM finish the
    file while it is open (only when opened in the main thread); the previous handlers are then
    restored and the signal is passed on to them, so the caller still sees the interruption.
    `batch_messages` is how many messages are held before they are handed to the SDK (module
    docstring; 1: each at once).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        scenario: str,
        seed: int,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        topics: Mapping[str, str] | None = None,
        chunk_size_bytes: int = 256 * 1024,
        flush_interval_s: float = 60.0,
        compression: str = "zstd",
        validate: bool = False,
        handle_signals: bool = True,
        batch_messages: int = 32,
    ) -> None:
        self.path = Path(path)
        self.requested_path = self.path
        if self.path.suffix != ".mcap":
            raise ValueError(f"log path must end in .mcap, got {os.fspath(path)!r}")
        if not isinstance(scenario, str):
            raise TypeError(f"scenario must be a string (its name), got {scenario!r}")
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise TypeError(f"seed must be an int, got {seed!r}")
        if chunk_size_bytes < 1024:
            raise ValueError(f"chunk_size_bytes must be >= 1024, got {chunk_size_bytes}")
        if not flush_interval_s > 0:
            raise ValueError(f"flush_interval_s must be > 0 s, got {flush_interval_s} s")
        if isinstance(batch_messages, bool) or not isinstance(batch_messages, int) \
                or batch_messages < 1:
            raise ValueError(f"batch_messages must be an int >= 1, got {batch_messages!r}")
        if compression not in _COMPRESSION:
            raise ValueError(f"compression must be one of {sorted(_COMPRESSION)}, "
                             f"got {compression!r}")
        self.partial_path = partial_path(self.path)
        self.scenario = scenario
        self.seed = seed
        self._metadata = {RUN_METADATA: {"scenario": scenario, "seed": str(seed)}}
        for name, data in sorted((metadata or {}).items()):
            self._metadata[name] = _check_metadata(name, data)
        self._topics = dict(schemas.DEFAULT_TOPICS if topics is None else topics)
        for schema_name in self._topics.values():
            schemas.record_data(schema_name)  # unknown schema names fail here, not mid-run
        self._chunk_size = chunk_size_bytes
        self._flush_interval_ns = seconds_to_ns(flush_interval_s)
        self._compression = _COMPRESSION[compression]
        self._validate = validate
        self._handle_signals = handle_signals
        self._file: IO[bytes] | None = None
        self._mcap: MCAPWriter | None = None
        self._sink: _Sink | None = None
        self._context: foxglove.Context | None = None
        self._schemas_written: set[str] = set()
        self._channels: dict[str, foxglove.Channel] = {}
        self._logs: dict[str, Any] = {}  # topic -> its SDK channel's `log(data, log_time_ns)`
        self._batch = batch_messages
        # (log, encode or None, data or encode's args, log time ns) not yet handed over
        self._held: list[tuple[Any, Any, Any, int]] = []
        self._unflushed_bytes = 0  # size of the chunk being filled, as MCAP will count it
        self._chunk_start_ns: int | None = None  # log time of its first message
        self._previous_handlers: dict[int, Any] = {}
        self._busy = False
        self._pending: int | None = None  # a signal that arrived inside a write
        self._stopping: int | None = None  # the signal being handled: later ones are dropped
        self.message_counts: dict[str, int] = {}
        self.status: str | None = None  # "completed", "interrupted" or "error" once closed

    # -- life cycle -------------------------------------------------------------------------
    @property
    def is_open(self) -> bool:
        return self._mcap is not None

    def open(self) -> Self:
        """Create `NAME.mcap.partial`, write header and metadata, flush, install handlers."""
        if self._mcap is not None or self.status is not None:
            raise WriterStateError(f"{self.path}: a RunLogWriter can be opened only once")
        self._file, self.partial_path = _create_exclusive(self.requested_path)
        self._sink = _Sink(self._file)
        self._context = foxglove.Context()
        try:
            # the SDK's own chunk limit is set above ours, so that chunks close where we decide;
            # one compression thread: the bytes do not depend on the machine, and a batch of
            # runs does not compete with itself for cores
            self._mcap = foxglove.open_mcap(
                self._sink, context=self._context, writer_options=MCAPWriteOptions(
                    compression=self._compression, profile="",
                    chunk_size=max(2 * self._chunk_size, self._chunk_size + 65536),
                    compression_threads=0))
            with self._sdk_errors():
                for name, data in self._metadata.items():
                    self._mcap.write_metadata(name, data)
            self._flush()
        except BaseException:
            self._mcap = None
            _close_quietly(self._file)
            self._file = None
            self.partial_path.unlink(missing_ok=True)
            raise
        if self._handle_signals and threading.current_thread() is threading.main_thread():
            self._install_signal_handlers()
        return self

    def close(self, *, status: str = "completed", reason: str = "") -> Path:
        """Write the `run_end` record and the summary, rename to `NAME.mcap` (or the first free
        `NAME-k.mcap`); the name the file got."""
        if self._mcap is None or self._file is None:
            raise WriterStateError(f"{self.path}: close() of a writer that is not open")
        self._busy = True
        try:
            total = sum(self.message_counts.values())
            with self._sdk_errors():
                self._hand_over()
                self._mcap.write_metadata(END_METADATA, {"status": status, "reason": reason,
                                                         "messages": str(total)})
                self._mcap.close()
                self._sink.raise_error()
                self._file.flush()
                os.fsync(self._file.fileno())
                self._file.close()
            self.path = _publish(self.partial_path, self.requested_path)
            self.status = status
        finally:
            self._mcap = None
            self._busy = False
            _close_quietly(self._file)
            self._file = None
            self._restore_signal_handlers()
        self._deliver_pending()
        return self.path

    def __enter__(self) -> Self:
        return self.open()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._mcap is None:
            return  # already closed, e.g. by a signal
        if exc is None:
            self.close()
            return
        try:
            if isinstance(exc, KeyboardInterrupt):
                self.close(status="interrupted", reason=type(exc).__name__)
            else:
                self.close(status="error", reason=f"{type(exc).__name__}: {exc}")
        except (LogWriteError, OSError):
            pass  # e.g. the disk is still full: `exc` says what happened; the .partial stays

    # -- writing ----------------------------------------------------------------------------
    def write(self, topic: str, t_s: float, message: Mapping[str, Any]) -> None:
        """Write `message` on `topic` at simulated time `t_s` (seconds since the run's start)."""
        if self._mcap is None:
            raise WriterStateError(f"{self.path}: write to {topic} on a writer that is not open")
        schema_name = self._topics.get(topic)
        if schema_name is None:
            raise UnknownTopicError(f"topic {topic!r} has no schema; known topics: "
                                    f"{', '.join(sorted(self._topics))}")
        if protobuf.is_protobuf(schema_name):
            if self._validate:
                schemas.validate(topic, schema_name, dict(message))
            data = protobuf.encode_message(topic, schema_name, message)
        else:
            data = encode_message(topic, message)
            if self._validate:  # what is checked is what the file will hold (numpy as JSON)
                schemas.validate(topic, schema_name, json.loads(data))
        self.write_encoded(topic, t_s, data)

    def write_encoded(self, topic: str, t_s: float, data: bytes) -> None:
        """Write the encoded message `data` on `topic` at `t_s` (s): the path of the topics
        written at a rate, whose encoders (`bench.mcaplog.fast` for JSON, `.protobuf` for
        /state) are tested to give what `write` would write or decode to the same message."""
        log = self._logs.get(topic)
        if log is None or self._mcap is None:
            log = self._open_topic(topic)
        if t_s.__class__ is float and 0.0 <= t_s < _FAST_TIME_LIMIT_S:  # seconds_to_ns inline
            whole = int(t_s)
            t_ns = whole * NS_PER_S + round((t_s - whole) * NS_PER_S)
        else:
            t_ns = _log_time_ns(topic, t_s)
        other = data.__class__ is not bytes  # what the SDK's `Channel.log` takes besides bytes
        if other:
            channel = self._channels[topic]
            log = lambda d, t: channel.log(d, log_time=t)  # noqa: E731
        self._hold(topic, log, None, data, t_ns, other)

    def write_later(self, topic: str, t_s: float, encode: Callable[..., bytes],
                    args: tuple) -> None:
        """`write_encoded(topic, t_s, encode(*args))`, the encoding made when the message is
        handed to the SDK (in a batch, while the encoder is warm): for an `encode` that cannot
        fail on `args` (the caller has checked them: a rate topic's finite values)."""
        log = self._logs.get(topic)
        if log is None or self._mcap is None or not (
                t_s.__class__ is float and 0.0 <= t_s < _FAST_TIME_LIMIT_S):
            self.write_encoded(topic, t_s, encode(*args))
            return
        whole = int(t_s)
        self._hold(topic, log, encode, args, whole * NS_PER_S + round((t_s - whole) * NS_PER_S))

    def _hold(self, topic: str, log: Any, encode: Callable[..., bytes] | None, data: Any,
              t_ns: int, now: bool = False) -> None:
        """Count and hold one message as one write (a signal meanwhile waits for its end: the
        `run_end` record's count is then the file's), handed over with those held when the
        batch is full or the chunk being filled has become old (then a kill loses no more than
        before: the chunk closed by time is on disk)."""
        self._busy = True
        try:
            self.message_counts[topic] += 1
            held = self._held
            held.append((log, encode, data, t_ns))
            start = self._chunk_start_ns
            if start is None:  # the chunk's first message is held
                start = held[0][3]
            if now or len(held) >= self._batch or t_ns - start >= self._flush_interval_ns:
                self._hand_over()
        finally:
            self._busy = False
        if self._pending is not None:
            self._deliver_pending()

    def _open_topic(self, topic: str) -> Any:
        """The SDK log of `topic`, its channel registered on its first message (after the
        messages held: the chunk's accounting in the order of the file)."""
        if self._mcap is None:
            raise WriterStateError(f"{self.path}: write to {topic} on a writer that is not open")
        if topic not in self._topics:
            raise UnknownTopicError(f"topic {topic!r} has no schema; known topics: "
                                    f"{', '.join(sorted(self._topics))}")
        self._hand_over_now()
        self._register(topic, self._topics[topic])
        return self._logs[topic]

    def _hand_over_now(self) -> None:
        """`_hand_over` as one write: a signal meanwhile waits for its end."""
        self._busy = True
        try:
            self._hand_over()
        finally:
            self._busy = False
        if self._pending is not None:
            self._deliver_pending()

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        """Add a metadata record (strings only), e.g. the scenario text or package versions."""
        if self._mcap is None:
            raise WriterStateError(f"{self.path}: add_metadata on a writer that is not open")
        checked = _check_metadata(name, data)
        self._busy = True
        try:
            with self._sdk_errors():
                self._hand_over()
                self._mcap.write_metadata(name, checked)
        finally:
            self._busy = False
        self._deliver_pending()

    def flush(self) -> None:
        """Close the chunk being filled and hand everything written to the operating system."""
        if self._mcap is None:
            raise WriterStateError(f"{self.path}: flush on a writer that is not open")
        self._busy = True
        try:
            self._flush()
        finally:
            self._busy = False
        self._deliver_pending()

    def _write_error(self, exc: OSError) -> LogWriteError:
        """The one-line error for an OSError while writing the file."""
        return LogWriteError(f"{self.partial_path}: cannot write the log: "
                             f"{exc.strerror or exc}")

    @contextlib.contextmanager
    def _sdk_errors(self):
        """An OSError, or the SDK's RuntimeError for a failed write, as one LogWriteError that
        says what the operating system said."""
        try:
            yield
            self._sink.raise_error()
        except OSError as exc:
            raise self._write_error(self._sink.error or exc) from None
        except RuntimeError as exc:
            raise self._write_error(self._sink.error or OSError(str(exc))) from None

    def _hand_over(self) -> None:
        """Hand the messages held to the SDK in the order they were written, each encoded if
        it was held unencoded; a chunk is closed before it would exceed `chunk_size_bytes`
        (uncompressed) or span `flush_interval_s` of simulated time."""
        held = self._held
        if not held:
            return
        self._held = []
        chunk_size, interval_ns = self._chunk_size, self._flush_interval_ns
        start, unflushed = self._chunk_start_ns, self._unflushed_bytes  # kept as locals
        try:
            for log, encode, data, t_ns in held:
                if encode is not None:
                    data = encode(*data)
                size = len(data) + _MESSAGE_RECORD_OVERHEAD
                if start is not None and (unflushed + size > chunk_size
                                          or t_ns - start >= interval_ns):
                    self._close_chunk()  # the chunk is full (bytes) or old (simulated time)
                    start, unflushed = None, 0
                log(data, t_ns)
                unflushed += size
                if start is None:
                    start = t_ns
        finally:
            self._chunk_start_ns, self._unflushed_bytes = start, unflushed

    def _flush(self) -> None:
        assert self._mcap is not None
        self._hand_over()
        self._close_chunk()

    def _close_chunk(self) -> None:
        with self._sdk_errors():
            self._mcap.flush()  # finishes the chunk and writes it to the file
        self._unflushed_bytes = 0
        self._chunk_start_ns = None

    def _register(self, topic: str, schema_name: str) -> foxglove.Channel:
        data = schemas.record_data(schema_name)
        schema_encoding, message_encoding = schemas.record_encodings(schema_name)
        channel = foxglove.Channel(
            topic, message_encoding=message_encoding, context=self._context,
            schema=foxglove.Schema(name=schema_name, encoding=schema_encoding, data=data))
        if schema_name not in self._schemas_written:
            self._schemas_written.add(schema_name)
            self._unflushed_bytes += _record_size(schema_name, schema_encoding, data) + 2
        self._channels[topic] = channel
        self._logs[topic] = channel.base.log
        self._unflushed_bytes += _record_size(topic, message_encoding) + 4
        self.message_counts[topic] = 0
        return channel

    # -- signals ----------------------------------------------------------------------------
    def _install_signal_handlers(self) -> None:
        for signum in _SIGNALS:
            previous = signal.getsignal(signum)
            if previous is None:  # installed outside Python: leave that signal alone
                continue
            self._previous_handlers[signum] = previous
            signal.signal(signum, self._on_signal)

    def _restore_signal_handlers(self) -> None:
        for signum, previous in self._previous_handlers.items():
            signal.signal(signum, previous)
        self._previous_handlers = {}

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        if self._stopping is not None:  # finishing for an earlier signal, re-raised after
            return
        if self._busy:  # inside a write: finish it first (see _deliver_pending)
            if self._pending is None:
                self._pending = signum
            return
        self._interrupt(signum)

    def _deliver_pending(self) -> None:
        if self._pending is not None:
            signum = self._pending
            self._pending = None
            self._interrupt(signum)

    def _interrupt(self, signum: int) -> None:
        """Finish the file (which restores the previous handlers), then re-raise the signal.

        Re-raised, the signal meets the handler the caller had: Python's default SIGINT
        handler raises KeyboardInterrupt, SIG_DFL ends the process, SIG_IGN ignores it (the
        run then goes on without a log: further writes raise WriterStateError).
        """
        self._stopping = signum
        if self._mcap is not None:
            self.close(status="interrupted", reason=signal.Signals(signum).name)
        signal.raise_signal(signum)


def _log_time_ns(topic: str, t_s: float) -> int:
    """Log time (ns) of simulated time `t_s` (s); MessageValidationError when it is none."""
    try:
        return seconds_to_ns(t_s)
    except ValueError as exc:
        raise MessageValidationError(topic, "", f"log time: {exc}") from None


class _Sink:
    """The file as the SDK writes it. An OSError is kept, not raised into the SDK (which would
    only print that "a write failed" on every later message): the writer raises it, naming what
    the operating system said, at the flush or close that wrote the failed bytes."""

    def __init__(self, file: IO[bytes]):
        self._file = file
        self.error: OSError | None = None

    def write(self, data: bytes) -> int:
        if self.error is None:
            try:
                return self._file.write(data)
            except OSError as exc:
                self.error = exc
        return len(data)

    def seek(self, offset: int, whence: int = 0) -> int:
        try:  # a seek flushes the file's buffer: a write error can surface here
            return self._file.seek(offset, whence)
        except OSError as exc:
            self.error = self.error or exc
            raise

    def tell(self) -> int:
        try:
            return self._file.tell()
        except OSError as exc:
            self.error = self.error or exc
            raise

    def flush(self) -> None:
        if self.error is None:
            try:
                self._file.flush()
            except OSError as exc:
                self.error = exc

    def raise_error(self) -> None:
        """Raise the first write error, if any."""
        if self.error is not None:
            raise self.error


def _close_quietly(file: IO[bytes] | None) -> None:
    """Close `file` if open; an error flushing it (already reported) is not raised again."""
    if file is not None and not file.closed:
        with contextlib.suppress(OSError):
            file.close()


def _record_size(*fields: str | bytes) -> int:
    """Bytes of a schema or channel record: prefix, id, and length-prefixed fields."""
    return 9 + 2 + sum(4 + len(f.encode() if isinstance(f, str) else f) for f in fields)


def _check_metadata(name: str, data: Mapping[str, str]) -> dict[str, str]:
    if not isinstance(name, str) or not name:
        raise TypeError(f"metadata record name must be a non-empty string, got {name!r}")
    if name in (RUN_METADATA, END_METADATA):
        raise ValueError(f"metadata record name {name!r} is reserved for the writer")
    bad = [k for k, v in data.items() if not isinstance(k, str) or not isinstance(v, str)]
    if bad:
        raise TypeError(f"metadata record {name!r}: keys and values must be strings "
                        f"(bad key {bad[0]!r})")
    return {k: data[k] for k in sorted(data)}


def package_versions(*names: str) -> dict[str, str]:
    """Installed versions of the named distributions ('not installed' when absent)."""
    from importlib import metadata

    versions = {}
    for name in names:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions
