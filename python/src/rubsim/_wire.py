"""Decodes the rubsim protobuf messages straight from the wire format
(protobuf encoding spec: varint, 64-bit, length-delimited and 32-bit
fields), without a protobuf runtime: sample blocks go into numpy arrays with
one copy. Field numbers and types follow ``proto/rubsim/recording.proto``;
the independent check is ``rubsim.reference``, which decodes with the
protobuf library and the descriptors embedded in the file.
"""

from __future__ import annotations

import struct

VARINT, I64, LEN, I32 = 0, 1, 2, 5


def _varint(buf, pos):
    result = shift = 0
    while True:
        b = buf[pos]
        pos += 1
        result |= (b & 0x7F) << shift
        if b < 0x80:
            return result, pos
        shift += 7


def fields(buf):
    """``{field number: [values]}``: ints for varints, bytes-likes for
    length-delimited fields, raw 4 or 8 bytes for fixed-width fields."""
    out = {}
    pos, end = 0, len(buf)
    while pos < end:
        key, pos = _varint(buf, pos)
        number, kind = key >> 3, key & 7
        if kind == VARINT:
            value, pos = _varint(buf, pos)
        elif kind == I64:
            value, pos = buf[pos : pos + 8], pos + 8
        elif kind == LEN:
            n, pos = _varint(buf, pos)
            value, pos = buf[pos : pos + n], pos + n
        elif kind == I32:
            value, pos = buf[pos : pos + 4], pos + 4
        else:
            raise ValueError(f"protobuf wire type {kind} (field {number}) is not used by rubsim")
        out.setdefault(number, []).append(value)
    if pos != end:
        raise ValueError("protobuf message ends inside a field")
    return out


def _one(f, number, default):
    values = f.get(number)
    return values[-1] if values else default


def double(raw) -> float:
    return struct.unpack("<d", raw)[0]


def single(raw) -> float:
    return struct.unpack("<f", raw)[0]


def block(buf):
    """``(first_sample, payload bytes)`` of a SampleBlock (field 2: packed
    float32 samples) or RubStateBlock (field 2: one byte per flag)."""
    f = fields(buf)
    payload = f.get(2, [])
    return _one(f, 1, 0), payload[0] if len(payload) == 1 else b"".join(payload)


def time_value(buf) -> float:
    """The double of a TachPulse (``time_s``) or RotorSpeed (``rpm``)."""
    return double(_one(fields(buf), 1, b"\0" * 8))


def rub_event(buf) -> tuple:
    """``(start_s, end_s, blade, peak_force_n, peak_penetration_m)`` of a RubEvent."""
    f = fields(buf)
    d = lambda n: double(_one(f, n, b"\0" * 8))  # noqa: E731
    return d(7), d(8), _one(f, 4, 0), d(5), d(6)


def floats(buf, count: int) -> tuple:
    """The ``optional float`` fields 1..count of an Envelope, ContactWindow or Sample."""
    f = fields(buf)
    return tuple(single(_one(f, n, b"\0" * 4)) for n in range(1, count + 1))
