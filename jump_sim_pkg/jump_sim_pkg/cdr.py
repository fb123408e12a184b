"""Serialized (CDR) forms of the sim node's per-sample messages, pure Python (struct), no rclpy.

rclpy publishes a `bytes` object as an already serialized message: that skips its Python-to-C
message conversion and the middleware's serialization, about 2 us a message here instead of
5-6 us for the message object (bench/bench_sim.py). Per state sample the sim node publishes a
JumpState and a sensor_msgs/JointState, and a rosgraph_msgs/Clock at its own rate; these
encoders write them in one struct.pack call each.

The layout is plain CDR as every ROS 2 middleware exchanges it: the 4-byte encapsulation header
00 01 00 00 (CDR, little-endian), then the fields in message order, each primitive aligned to
its own size counted from the end of that header; a string is a uint32 length (counting its NUL)
then its bytes and the NUL; a sequence is a uint32 count then its items. Strings and sequence
lengths that stay the same for a whole run (frame_id, design_id, joint names) are encoded once.
The tests decode every encoder's output with rclpy.serialization.deserialize_message.
"""

from __future__ import annotations

import struct

ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR, little-endian, no options
NANOSECONDS = 1_000_000_000  # [ns/s]


def split_stamp(seconds: float) -> tuple[int, int]:
    """builtin_interfaces/Time fields (sec, nanosec) of a time in seconds, rounded to 1 ns."""
    return divmod(round(seconds * NANOSECONDS), NANOSECONDS)


class _Layout:
    """Builds the struct format of one fixed CDR layout, field by field.

    A field that changes from message to message is a struct code; a part that is the same in
    every message (a string, a sequence count) is a bytes field `Ns` whose value is returned to
    be passed to pack() in its place.
    """

    def __init__(self) -> None:
        self.format = "<4s"  # the encapsulation header
        self.offset = 0  # bytes after the encapsulation header, which alignment counts from

    def _align(self, size: int) -> None:
        pad = -self.offset % size
        if pad:
            self.format += f"{pad}x"
            self.offset += pad

    def value(self, code: str) -> None:
        """A primitive whose value is given at each pack: 'i', 'I', 'B', 'd'."""
        size = struct.calcsize("<" + code)
        self._align(size)
        self.format += code
        self.offset += size

    def _constant(self, data: bytes) -> bytes:
        """Fixed bytes led by a uint32 (a string's length, a count), aligned as it; returns them."""
        self._align(4)
        self.format += f"{len(data)}s"
        self.offset += len(data)
        return data

    def string(self, text: str) -> bytes:
        raw = text.encode("utf-8") + b"\0"
        return self._constant(struct.pack("<I", len(raw)) + raw)

    def count(self, n: int) -> bytes:
        return self._constant(struct.pack("<I", n))

    def compile(self) -> struct.Struct:
        return struct.Struct(self.format)


class ClockEncoder:
    """rosgraph_msgs/Clock: the stamp only."""

    def __init__(self) -> None:
        layout = _Layout()
        layout.value("i")  # clock.sec
        layout.value("I")  # clock.nanosec
        self._struct = layout.compile()

    def encode(self, sec: int, nanosec: int) -> bytes:
        return self._struct.pack(ENCAPSULATION, sec, nanosec)


class JumpStateEncoder:
    """jump_msgs_defs/JumpState of one run: header, design_id, phase, then its float64 fields.

    `fields` are the float64 fields in message order (convert.STATE_FIELDS)."""

    def __init__(self, design_id: str, fields: tuple[str, ...], frame_id: str = "") -> None:
        layout = _Layout()
        layout.value("i")  # header.stamp.sec
        layout.value("I")  # header.stamp.nanosec
        self._frame = layout.string(frame_id)
        self._design = layout.string(design_id)
        layout.value("B")  # phase
        for _ in fields:
            layout.value("d")
        self._struct = layout.compile()

    def encode(self, sec: int, nanosec: int, phase: int, values) -> bytes:
        return self._struct.pack(ENCAPSULATION, sec, nanosec, self._frame, self._design, phase,
                                 *values)


class JointStateEncoder:
    """sensor_msgs/JointState of fixed joints: name, then position, velocity, effort of each."""

    def __init__(self, names: tuple[str, ...], frame_id: str = "") -> None:
        layout = _Layout()
        layout.value("i")  # header.stamp.sec
        layout.value("I")  # header.stamp.nanosec
        self._head = (layout.string(frame_id), layout.count(len(names)),
                      *(layout.string(name) for name in names))
        for _ in ("position", "velocity", "effort"):
            self._count = layout.count(len(names))
            for _ in names:
                layout.value("d")
        self._struct = layout.compile()

    def encode(self, sec: int, nanosec: int, position, velocity, effort) -> bytes:
        """position, velocity, effort: one value per joint, in the order of the names."""
        count = self._count
        return self._struct.pack(ENCAPSULATION, sec, nanosec, *self._head, count, *position,
                                 count, *velocity, count, *effort)
