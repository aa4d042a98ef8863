"""MCAP logging of bench runs: one crash-safe, deterministic, Foxglove-readable file per run.

Write with `RunLogWriter` (topics in `Topic`, Foxglove message builders in `foxglove_msgs`),
read back with `read_run`, and recover a killed writer's `.mcap.partial` with `recover_partial`
or `salvage`. Schemas live in `schemas/` as JSON files.
"""

from bench.mcaplog.errors import (
    LogReadError,
    LogWriteError,
    McapLogError,
    MessageValidationError,
    UnknownTopicError,
    WriterStateError,
)
from bench.mcaplog.foxglove_msgs import (
    LogLevel,
    PositionCovarianceType,
    danger_zone_features,
    geojson_message,
    location_fix,
    log_message,
    path_features,
)
from bench.mcaplog.reader import (
    LoggedMessage,
    Recovery,
    RunLog,
    read_run,
    recover_partial,
    salvage,
)
from bench.mcaplog.schemas import DEFAULT_TOPICS, Topic, schema, schema_names, validate
from bench.mcaplog.writer import (
    RunLogWriter,
    log_path,
    package_versions,
    partial_path,
    safe_log_stem,
)

__all__ = [
    "DEFAULT_TOPICS",
    "LogLevel",
    "LogReadError",
    "LogWriteError",
    "LoggedMessage",
    "McapLogError",
    "MessageValidationError",
    "PositionCovarianceType",
    "Recovery",
    "RunLog",
    "RunLogWriter",
    "Topic",
    "UnknownTopicError",
    "WriterStateError",
    "danger_zone_features",
    "geojson_message",
    "location_fix",
    "log_message",
    "log_path",
    "package_versions",
    "partial_path",
    "path_features",
    "read_run",
    "recover_partial",
    "safe_log_stem",
    "salvage",
    "schema",
    "schema_names",
    "validate",
]
