"""Whether two `bench run --json` outputs and their MCAP logs say the same flight: the check a
performance change of the flight loop must pass (nothing flown or logged may change).

    python -m bench.benchmarks.same_runs REF_DIR NEW_DIR

Each directory holds, per run, `NAME.json` (what `bench run SCEN --json` printed) and the log
it names (its `mcap` field, looked up in the same directory by file name). Compared:

- the JSON, field by field, apart from the wall-clock ones (`realtime_factor`, each replan's
  `wall_s`) and the log's path (`mcap`);
- the logs, topic by topic: each channel's schema and encoding and its sequence of
  (log_time, publish_time, sequence, data), decoded with the `mcap` reader; the metadata
  records (name and content);
- and whether the two files are byte for byte the same (reported, not required: the streams
  are what the bench promises).

Prints one line per run (`same` or the first differences) and exits 0 when every run is the
same, 1 otherwise, 2 when a file is missing. A benchmark helper, not a test.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

from mcap.reader import make_reader

#: JSON fields that measure the machine, not the flight: at the top, and at any depth
WALL_FIELDS = frozenset({"realtime_factor", "mcap"})
WALL_FIELDS_ANYWHERE = frozenset({"wall_s"})
MAX_REPORTED = 8  # differences listed per run


def json_differences(a: Any, b: Any, path: str = "") -> list[str]:
    """Paths (and values) where two JSON values differ, wall-clock fields left out."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            if (key in WALL_FIELDS and not path) or key in WALL_FIELDS_ANYWHERE:
                continue
            if key not in a or key not in b:
                out.append(f"{path}/{key}: only in {'new' if key in b else 'ref'}")
                continue
            out += json_differences(a[key], b[key], f"{path}/{key}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items against {len(b)}"]
        out = []
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            out += json_differences(x, y, f"{path}[{i}]")
        return out
    # bit for bit: a float that differs in its last digit is a different flight
    same = (type(a) is type(b) and a == b) or (a != a and b != b)
    return [] if same else [f"{path}: {a!r} against {b!r}"]


def read_streams(path: Path) -> tuple[dict[str, Any], dict[str, list[tuple]], list[tuple]]:
    """Per topic: (schema name, schema encoding, message encoding, schema data) and the list
    of (log_time, publish_time, sequence, data); and the metadata records (name, content)."""
    channels: dict[str, Any] = {}
    streams: dict[str, list[tuple]] = defaultdict(list)
    with path.open("rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            channels[channel.topic] = (schema.name if schema else None,
                                       schema.encoding if schema else None,
                                       channel.message_encoding,
                                       bytes(schema.data) if schema else None)
            streams[channel.topic].append((message.log_time, message.publish_time,
                                           message.sequence, bytes(message.data)))
        metadata = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
    return channels, dict(streams), metadata


def log_differences(ref: Path, new: Path) -> list[str]:
    """How the logs `ref` and `new` differ, topic by topic (empty: the same streams)."""
    ca, sa, ma = read_streams(ref)
    cb, sb, mb = read_streams(new)
    out = []
    for topic in sorted(set(sa) | set(sb)):
        if topic not in sa or topic not in sb:
            out.append(f"{topic}: only in {'new' if topic in sb else 'ref'}")
            continue
        if ca[topic] != cb[topic]:
            out.append(f"{topic}: channel or schema differs")
        xa, xb = sa[topic], sb[topic]
        if len(xa) != len(xb):
            out.append(f"{topic}: {len(xa)} messages against {len(xb)}")
        for k, (x, y) in enumerate(zip(xa, xb, strict=False)):
            if x != y:
                what = "log time" if x[0] != y[0] else "data" if x[3] != y[3] else "header"
                out.append(f"{topic}: message {k} ({what}) differs: {x[3][:80]!r} against "
                           f"{y[3][:80]!r}")
                break
    if ma != mb:
        out.append("metadata records differ")
    return out


def compare_dirs(ref_dir: Path, new_dir: Path) -> tuple[dict[str, list[str]], dict[str, bool]]:
    """Per run (NAME.json in `ref_dir`): its differences, and whether its log files are the
    same bytes. FileNotFoundError when a run or a log is missing in either directory."""
    diffs: dict[str, list[str]] = {}
    same_bytes: dict[str, bool] = {}
    runs = sorted(ref_dir.glob("*.json"))
    if not runs:
        raise FileNotFoundError(f"{ref_dir}: no NAME.json of a run")
    for ref_json in runs:
        name = ref_json.stem
        a = json.loads(ref_json.read_text())
        b = json.loads((new_dir / ref_json.name).read_text())
        out = json_differences(a, b)
        ref_log, new_log = ref_dir / Path(a["mcap"]).name, new_dir / Path(b["mcap"]).name
        out += log_differences(ref_log, new_log)
        diffs[name] = out
        same_bytes[name] = ref_log.read_bytes() == new_log.read_bytes()
    return diffs, same_bytes


def main() -> None:
    """Command-line entry (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ref", type=Path, help="folder of the reference runs (NAME.json + log)")
    parser.add_argument("new", type=Path, help="folder of the runs to compare")
    args = parser.parse_args()
    try:
        diffs, same_bytes = compare_dirs(args.ref, args.new)
    except (FileNotFoundError, KeyError, json.JSONDecodeError) as exc:
        print(f"same_runs: {exc}", file=sys.stderr)
        sys.exit(2)
    for name, out in diffs.items():
        if not out:
            files = "byte-identical" if same_bytes[name] else "differ in bytes"
            print(f"{name}: same (log files {files})")
            continue
        print(f"{name}: {len(out)} difference(s)")
        for line in out[:MAX_REPORTED]:
            print(f"  {line}")
    sys.exit(1 if any(diffs.values()) else 0)


if __name__ == "__main__":
    main()
