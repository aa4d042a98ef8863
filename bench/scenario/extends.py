"""`extends = "base.toml"`: a scenario written as the changes to another one.

The chain is read child first (each base path relative to the file that names it), then merged
base first: plain tables key by key, arrays of tables with ids by `id` (same id replaces that
entry in place, a new id is appended), `[[events]]` appended; `name` and `description` are the
file's own and never inherited. Every merged key remembers the file and key path it is written
at, so that a defect found later names that file (`Resolved.locate`).
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bench.errors import ScenarioError

MAX_FILES = 8
"""Longest `extends` chain, the loaded file included."""
MERGED_TABLES = ("origin", "aircraft", "environment", "costs", "planner", "checks", "flight")
BY_ID_ARRAYS = ("waypoints", "subsets", "objectives", "danger_zones", "stations", "runways")
APPENDED_ARRAYS = ("events",)
OWN_KEYS = ("name", "description")

Origins = dict[str, tuple[str, str]]
"""Merged key path -> (file, key path in that file), for the keys that locate a defect."""


@dataclass(frozen=True)
class Resolved:
    """A scenario's merged document (without `extends`), its chain base first as (path, text),
    and where each merged key is written."""

    doc: dict[str, Any]
    sources: tuple[tuple[str, str], ...]
    origins: Origins

    def locate(self, exc: ScenarioError) -> ScenarioError:
        """The same defect named at the file and key path where the offending key is written."""
        if len(self.sources) == 1:
            return exc
        file, key = where_written(self.origins, exc.key, self.sources[-1][0])
        return ScenarioError(file, key, exc.reason)


def where_written(origins: Origins, key: str, default_file: str) -> tuple[str, str]:
    """File and local key path of merged `key`: its longest recorded prefix, else as given in
    `default_file`."""
    cuts = [len(key)] + [i for i in range(len(key) - 1, 0, -1) if key[i] in ".["]
    for cut in cuts:
        if key[:cut] in origins:
            file, local = origins[key[:cut]]
            return file, local + key[cut:]
    return default_file, key


def _read(path: str, referrer: str | None) -> tuple[str, dict[str, Any]]:
    """Text and parsed TOML of one file; a missing or unreadable base names its referrer."""
    file, key = (path, "(file)") if referrer is None else (referrer, "extends")
    prefix = "" if referrer is None else f"{path}: "
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(file, key, f"{prefix}no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(file, key, f"{prefix}cannot read: {exc}") from None
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(path, "(syntax)", str(exc)) from None
    except RecursionError:
        raise ScenarioError(path, "(syntax)", "arrays or tables nested too deeply for the "
                            "TOML parser") from None


def resolve(path: str | Path) -> Resolved:
    """Read `path` and its `extends` chain and merge them; raises ScenarioError on a missing,
    unreadable or malformed file, a cycle, or a chain longer than MAX_FILES."""
    chain: list[tuple[str, str, dict[str, Any]]] = []
    seen: list[Path] = []
    current, referrer = str(path), None
    while True:
        real = Path(current).resolve()
        if real in seen:
            loop = " -> ".join([p for p, _, _ in chain] + [current])
            raise ScenarioError(chain[-1][0], "extends", f"cycle: {loop}")
        if len(chain) == MAX_FILES:
            raise ScenarioError(chain[-1][0], "extends",
                                f"chain longer than {MAX_FILES} files")
        seen.append(real)
        text, doc = _read(current, referrer)
        chain.append((current, text, doc))
        base = doc.pop("extends", None)
        if base is None:
            break
        if not isinstance(base, str) or not base:
            raise ScenarioError(current, "extends",
                                "expected a path (a non-empty string) relative to this file")
        referrer, current = current, os.path.normpath(Path(current).parent / base)
    chain.reverse()
    try:
        doc, origins = merge([(p, d) for p, _, d in chain])
    except RecursionError:
        raise ScenarioError(chain[-1][0], "(syntax)", "arrays or tables nested too deeply "
                            "to merge") from None
    return Resolved(doc, tuple((p, t) for p, t, _ in chain), origins)


def merge(chain: Sequence[tuple[str, dict[str, Any]]]) -> tuple[dict[str, Any], Origins]:
    """Merge parsed documents (path, doc), base first, without `extends` keys; returns the
    merged document and where each key is written."""
    out: dict[str, Any] = {}
    origins: Origins = {}
    for k, (path, doc) in enumerate(chain):
        if k:
            out = {key: v for key, v in out.items() if key not in OWN_KEYS}
            origins = {key: o for key, o in origins.items() if _top(key) not in OWN_KEYS}
        for key, value in doc.items():
            old = out.get(key)
            if key in MERGED_TABLES and isinstance(value, dict) and isinstance(old, dict):
                out[key] = {**old, **value}
                origins[key] = (path, key)
                origins.update({f"{key}.{sub}": (path, f"{key}.{sub}") for sub in value})
            elif key in BY_ID_ARRAYS and isinstance(value, list) and isinstance(old, list):
                out[key] = _merge_by_id(origins, path, key, old, value)
            elif key in APPENDED_ARRAYS and isinstance(value, list) and isinstance(old, list):
                n = len(old)
                out[key] = old + value
                origins[key] = (path, key)
                origins.update({f"{key}[{n + j}]": (path, f"{key}[{j}]")
                                for j in range(len(value))})
            else:
                out[key] = value
                origins = {o: w for o, w in origins.items() if _top(o) != key}
                _record(origins, path, key, value)
    return out, origins


def _top(key: str) -> str:
    return key.split(".", 1)[0].split("[", 1)[0]


def _record(origins: Origins, path: str, key: str, value: Any) -> None:
    origins[key] = (path, key)
    if isinstance(value, dict):
        origins.update({f"{key}.{sub}": (path, f"{key}.{sub}") for sub in value})
    elif isinstance(value, list):
        origins.update({f"{key}[{j}]": (path, f"{key}[{j}]") for j in range(len(value))})


def _merge_by_id(origins: Origins, path: str, key: str, old: list, new: list) -> list:
    """Entries of `new` replace those of `old` with the same id in place, others are appended;
    `new` must be tables with unique string ids (named in `path`)."""
    entries = [(item, origins.get(f"{key}[{i}]", origins.get(key, (path, key))))
               for i, item in enumerate(old)]
    position = {item["id"]: i for i, (item, _) in enumerate(entries)
                if isinstance(item, dict) and isinstance(item.get("id"), str)}
    given: set[str] = set()
    for j, item in enumerate(new):
        here = f"{key}[{j}]"
        if not isinstance(item, dict):
            raise ScenarioError(path, here, "expected a table")
        if "id" not in item:
            raise ScenarioError(path, f"{here}.id", "missing (merged with the base by id)")
        eid = item["id"]
        if not isinstance(eid, str):
            raise ScenarioError(path, f"{here}.id", f"expected a string, got {type(eid).__name__}")
        if eid in given:
            raise ScenarioError(path, f"{here}.id", f"duplicate id {eid!r}")
        given.add(eid)
        if eid in position:
            entries[position[eid]] = (item, (path, here))
        else:
            position[eid] = len(entries)
            entries.append((item, (path, here)))
    for o in [o for o in origins if _top(o) == key]:
        del origins[o]
    origins[key] = (path, key)
    origins.update({f"{key}[{i}]": where for i, (_, where) in enumerate(entries)})
    return [item for item, _ in entries]
