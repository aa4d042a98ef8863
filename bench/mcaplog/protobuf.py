"""The /state topic in protobuf: its schema, its encoder and the decoder of any protobuf topic.

/state is written ten times a simulated second, and writing its fourteen floats as JSON text
costs about 7 µs (the shortest round-trip `repr` of each), ten times a binary encoding. So
/state is a protobuf message of doubles, `bench.AircraftState`, whose fields are those of its
JSON Schema (`schemas/bench.AircraftState.json`, which stays the documentation and what
`validate=True` checks), numbered in `STATE_FIELDS` order. Foxglove reads protobuf channels
from the FileDescriptorSet in the schema record.

The encoder packs the wire format of that one message with `struct`: every field a tag byte
(field number << 3 | 1, i.e. 64-bit) and a little-endian double, all fields written (also
zeros, which proto3 allows). The protobuf runtime decodes it (tested) and builds the messages
of `RunLogWriter.write`.
"""

from __future__ import annotations

import functools
import math
import numbers
import struct
from collections.abc import Mapping
from typing import Any

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.message import DecodeError, Message

from bench.mcaplog.errors import LogReadError, MessageValidationError

SCHEMA_ENCODING = "protobuf"
MESSAGE_ENCODING = "protobuf"
STATE_SCHEMA = "bench.AircraftState"
STATE_FIELDS = ("time_s", "lat_deg", "lon_deg", "alt_m", "tas_mps", "gs_mps", "heading_rad",
                "roll_rad", "pitch_rad", "vs_mps", "fuel_kg", "fuel_flow_kg_s", "throttle", "rpm")
_WIRE_64_BIT = 1
_STATE_PACK = struct.Struct("<" + "Bd" * len(STATE_FIELDS)).pack
_STATE_TAGS = tuple((k + 1) << 3 | _WIRE_64_BIT for k in range(len(STATE_FIELDS)))


def _state_file() -> descriptor_pb2.FileDescriptorProto:
    proto = descriptor_pb2.FileDescriptorProto(name="bench/AircraftState.proto",
                                               package="bench", syntax="proto3")
    message = proto.message_type.add(name="AircraftState")
    for k, name in enumerate(STATE_FIELDS):
        message.field.add(name=name, number=k + 1,
                          type=descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
                          label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
    return proto


@functools.cache
def schema_data(name: str) -> bytes:
    """The schema record's data of protobuf schema `name`: a serialised FileDescriptorSet."""
    if name != STATE_SCHEMA:
        raise KeyError(name)
    return descriptor_pb2.FileDescriptorSet(file=[_state_file()]).SerializeToString()


def is_protobuf(name: str) -> bool:
    """Whether schema `name` is written as protobuf (else JSON)."""
    return name == STATE_SCHEMA


def encode_state(values: tuple[float, ...]) -> bytes:
    """The /state message of `values` in STATE_FIELDS order; a non-finite value is refused
    (MessageValidationError naming the field): a non-finite state is a diverged simulation."""
    if not math.isfinite(sum(values)):  # a sum of finite floats is finite, or overflows
        for name, v in zip(STATE_FIELDS, values, strict=True):
            if not math.isfinite(v):
                raise MessageValidationError("/state", name, f"non-finite number {v!r}")
    t, lat, lon, alt, tas, gs, heading, roll, pitch, vs, fuel, flow, throttle, rpm = values
    return _STATE_PACK(  # each field's tag ((k + 1) << 3 | 1) before its double
        9, t, 17, lat, 25, lon, 33, alt, 41, tas, 49, gs, 57, heading, 65, roll, 73, pitch,
        81, vs, 89, fuel, 97, flow, 105, throttle, 113, rpm)


@functools.cache
def _message_class(name: str, data: bytes) -> type[Message]:
    """The message class of `name` from the FileDescriptorSet `data`."""
    pool = descriptor_pool.DescriptorPool()
    for file in descriptor_pb2.FileDescriptorSet.FromString(data).file:
        pool.Add(file)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(name))


def encode_message(topic: str, name: str, message: Mapping[str, Any]) -> bytes:
    """Protobuf bytes of the dict `message` of schema `name` (the general path)."""
    if name == STATE_SCHEMA:
        missing = [k for k in STATE_FIELDS if k not in message]
        extra = sorted(set(message) - set(STATE_FIELDS))
        if missing or extra:
            field = (missing or extra)[0]
            raise MessageValidationError(topic, field, "required field is missing" if missing
                                         else "unknown field")
        bad = next((k for k in STATE_FIELDS if isinstance(message[k], bool)
                    or not isinstance(message[k], numbers.Real)), None)  # numpy's too
        if bad is not None:
            raise MessageValidationError(topic, bad, f"not a number: {message[bad]!r}")
        return encode_state(tuple(float(message[k]) for k in STATE_FIELDS))
    raise KeyError(name)


def decode(topic: str, name: str, schema: bytes, data: bytes) -> dict[str, Any]:
    """A protobuf message as a dict of every field (zeros included), in field order."""
    try:
        cls = _message_class(name, schema)
        message = cls.FromString(data)
    except (DecodeError, KeyError, TypeError) as exc:
        raise LogReadError(f"topic {topic}: cannot decode protobuf {name}: {exc}") from None
    return {f.name: getattr(message, f.name) for f in message.DESCRIPTOR.fields}
