"""Batch CDR encoding of fixed-layout ROS 2 messages with numpy structured arrays.

``rclpy.serialization.serialize_message`` costs ≈ 11 µs per message and building the rosidl
Python object about as much again (docs/performance.md "Per-message costs that shape the
design"); the offline engine writes ≈ 6 messages per sample, so per-message encoding dominated
its recording. Here a message type whose layout does not change within a batch (every
string and sequence has the same length in every message: the frame ids and sensor names are
constant) is encoded for all rows at once.

Layout (XCDR1, little endian, what rmw_fastrtps writes): a 4-byte encapsulation header
``00 01 00 00`` (CDR_LE), then the fields in declaration order, each primitive aligned to its
own size (at most 8) relative to the end of the encapsulation header; a string is a uint32
length (including the terminating NUL), its bytes and the NUL; a sequence is a uint32 count and
its elements; fixed arrays and nested messages are inlined. The layout is read from a *template*
message (a rosidl instance): every field not given as a column keeps the template's value, and
the template fixes the string and sequence lengths. Padding bytes are zero here (rclpy leaves
them undefined), so encoded messages are checked by decoding them
(``rclpy.serialization.deserialize_message``), never by comparing bytes.
"""

from __future__ import annotations

import importlib
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["CdrLayout", "CdrReader", "MessageCodec", "encode_batch", "encode_rows", "split_blobs",
           "stamp_columns"]

ENCAPSULATION_CDR_LE = b"\x00\x01\x00\x00"

_PRIMITIVES = {
    "double": "<f8", "float": "<f4",
    "int64": "<i8", "uint64": "<u8", "int32": "<i4", "uint32": "<u4",
    "int16": "<i2", "uint16": "<u2", "int8": "i1", "uint8": "u1",
    "octet": "u1", "char": "u1", "boolean": "u1",
}


def _align(pos: int, size: int) -> int:
    a = min(size, 8)
    return (pos + a - 1) // a * a


def _nested_class(type_name: str):
    pkg, name = type_name.split("/")[0], type_name.split("/")[-1]
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


@dataclass(frozen=True)
class _Field:
    path: str
    offset: int  # from the start of the serialised buffer (encapsulation header included)
    dtype: str
    shape: tuple[int, ...]
    value: object


class CdrLayout:
    """The byte layout of one message type for a given template (fixed strings/sequences)."""

    def __init__(self, template) -> None:
        self.template = template
        self.fields: list[_Field] = [_Field("_encapsulation", 0, "u1", (4,),
                                            np.frombuffer(ENCAPSULATION_CDR_LE, np.uint8))]
        self._pos = 0  # relative to the end of the encapsulation header
        self._walk(template, "")
        self.size = 4 + self._pos
        names = [f.path for f in self.fields]
        formats = [(f.dtype, f.shape) if f.shape else f.dtype for f in self.fields]
        self.dtype = np.dtype({"names": names, "formats": formats,
                               "offsets": [f.offset for f in self.fields],
                               "itemsize": self.size})
        self.paths = frozenset(names)

    def _add(self, path: str, dtype: str, shape: tuple[int, ...], value) -> None:
        size = np.dtype(dtype).itemsize
        self._pos = _align(self._pos, size)
        self.fields.append(_Field(path, 4 + self._pos, dtype, shape, value))
        self._pos += size * int(np.prod(shape, dtype=np.int64)) if shape else size

    def _string(self, path: str, text: str) -> None:
        data = text.encode("utf-8") + b"\x00"
        self._add(path + "#length", "<u4", (), len(data))
        self.fields.append(_Field(path, 4 + self._pos, f"S{len(data)}", (), data))
        self._pos += len(data)

    def _walk(self, msg, prefix: str) -> None:
        for name, type_name in msg.get_fields_and_field_types().items():
            path = prefix + name
            value = getattr(msg, name)
            base, shape, sequence = type_name, (), False
            if type_name.startswith("sequence<"):
                base, sequence = type_name[len("sequence<"):-1].split(",")[0], True
                shape = (len(value),)
            elif type_name.endswith("]"):
                base, count = type_name[:-1].split("[")
                shape = (int(count),)
            if sequence:
                self._add(path + "#count", "<u4", (), len(value))
            if base in _PRIMITIVES:
                if shape and shape[0] == 0:
                    continue
                self._add(path, _PRIMITIVES[base], shape,
                          np.asarray(value if base != "boolean" else np.asarray(value, bool),
                                     dtype=_PRIMITIVES[base]))
            elif base == "string" and not shape:
                self._string(path, value)
            elif "/" in base and not shape:
                self._walk(value, path + ".")
            else:
                raise TypeError(f"{path}: {type_name} is not supported by batch CDR encoding")

    def encode(self, columns: Mapping[str, object], n: int) -> np.ndarray:
        """A structured array of ``n`` encoded messages: ``columns`` (dotted field path →
        array of n values, or of shape (n, *shape) for arrays) override the template."""
        unknown = set(columns) - self.paths
        if unknown:
            raise KeyError(f"no such field(s): {', '.join(sorted(unknown))}")
        out = np.zeros(n, dtype=self.dtype)
        for f in self.fields:
            if f.path in columns:
                out[f.path] = np.asarray(columns[f.path])
            else:
                out[f.path] = f.value
        return out


_STRUCT_CODES = {"<f8": "d", "<f4": "f", "<i8": "q", "<u8": "Q", "<i4": "i", "<u4": "I",
                 "<i2": "h", "<u2": "H", "i1": "b", "u1": "B"}
STAMP_FIELDS = ("header.stamp.sec", "header.stamp.nanosec")
_NUMPY_CODES = {code: dtype for dtype, code in _STRUCT_CODES.items()}


class MessageCodec:
    """One message at a time, for the nodes' hot paths: ``encode`` writes the given fields
    into the template's bytes (``struct.pack_into`` at their offsets; ≈ 1 µs for an ``Imu``
    against ≈ 14 µs to build the rosidl object and serialise it), ``decode`` reads them from
    received CDR (≈ 0.5 µs against ≈ 18 µs for ``deserialize_message``).

    ``fields`` are dotted paths as in :class:`CdrLayout` (:data:`STAMP_FIELDS` for the
    stamp); values are given and returned in that order, arrays as sequences. ``decode``
    returns None for bytes whose layout up to the last of the fields differs from the
    template's — another encapsulation, string length or sequence count before it (e.g.
    another frame id), or too few bytes — so callers fall back to ``deserialize_message``;
    what follows the fields (e.g. a trailing string) may differ. Every other field of an
    encoded message is the template's.
    """

    def __init__(self, template, fields: Sequence[str]) -> None:
        layout = CdrLayout(template)
        self.size = layout.size
        self.template = layout.encode({}, 1).tobytes()
        self.fields = tuple(fields)
        by_path = {f.path: f for f in layout.fields}
        unknown = [path for path in self.fields if path not in by_path]
        if unknown:
            raise KeyError(f"no such field(s): {', '.join(unknown)}")
        self._packs = []  # per field: (offset, struct, element count, integer)
        for path in self.fields:
            f = by_path[path]
            count = int(np.prod(f.shape)) if f.shape else 1
            if f.dtype not in _STRUCT_CODES:
                raise TypeError(f"{path}: {f.dtype} fields cannot be encoded one by one")
            integer = f.dtype[-2] in "iu"
            self._packs.append((f.offset, struct.Struct("<" + _STRUCT_CODES[f.dtype] * count),
                                count, integer))
        # where the fields end, and the bytes before that which fix the layout:
        # encapsulation, string lengths and sequence counts
        self._end = max(offset + packer.size for offset, packer, _, _ in self._packs)
        self._layout_bytes = [(0, 4, self.template[:4])] + [
            (f.offset, f.offset + 4, self.template[f.offset:f.offset + 4])
            for f in layout.fields
            if f.path.endswith(("#length", "#count")) and f.offset < self._end]
        self.sizes = tuple(count for _, _, count, _ in self._packs)
        # encode: fields in layout order whose gaps hold only zeros in the template (alignment
        # padding, or fields left at their zero default — not a string or count) are written
        # by one pack, its pad bytes ("x", written as zeros) across the gaps: (offset, struct,
        # first and end index of its numbers)
        self._runs: list[tuple[int, struct.Struct, int, int]] = []
        fmt, start, at, first, n = "", 0, -1, 0, 0
        for offset, packer, count, _ in self._packs:
            gap = self.template[at:offset] if 0 <= at <= offset else b"\x01"
            if any(gap):  # a new run
                if fmt:
                    self._runs.append((start, struct.Struct("<" + fmt), first, n))
                fmt, start, first = "", offset, n
            else:
                fmt += f"{offset - at}x"
            fmt += packer.format.lstrip("<")
            at, n = offset + packer.size, n + count
        if fmt:
            self._runs.append((start, struct.Struct("<" + fmt), first, n))
        self._n_numbers = n
        # decode: scalar fields in layout order are read by one unpack (pad bytes between)
        self._unpack = None
        if all(count == 1 for _, _, count, _ in self._packs):
            fmt, at = "<", 0
            for offset, packer, _, _ in self._packs:
                if offset < at:  # not in layout order (or overlapping): field by field
                    break
                fmt += f"{offset - at}x" + packer.format.lstrip("<")
                at = offset + packer.size
            else:
                self._unpack = struct.Struct(fmt)

    def encode(self, *values) -> bytes:
        """The template with ``values`` (one per field) in place, as CDR bytes."""
        if len(values) != len(self._packs):
            raise ValueError(f"{len(values)} values for {len(self._packs)} fields")
        numbers: list = []
        for (_, _, count, integer), value in zip(self._packs, values, strict=True):
            if count == 1:
                numbers.append(int(value) if integer else value)
            else:
                numbers.extend(value)
        return self.encode_flat(*numbers)

    def encode_flat(self, *numbers) -> bytes:
        """:meth:`encode` of the fields' numbers given flat (each array field element by
        element, :attr:`sizes` numbers a field; integer fields as ints): one pack per run of
        fields in place — the hot path's form."""
        if len(numbers) != self._n_numbers:
            raise ValueError(f"{len(numbers)} numbers for {self._n_numbers}")
        buf = bytearray(self.template)
        for offset, packer, lo, hi in self._runs:
            packer.pack_into(buf, offset, *numbers[lo:hi])
        return bytes(buf)

    def values_of(self, msg) -> tuple:
        """The fields' values from a rosidl message object, as :meth:`decode` gives them from
        its bytes (what a caller falls back to when ``decode`` refuses the layout)."""
        out = []
        for path in self.fields:
            value = msg
            for name in path.split("."):
                value = getattr(value, name)
            out.append(value if np.ndim(value) == 0 else tuple(value))
        return tuple(out)

    @property
    def size_needed(self) -> int:
        """Bytes of a message up to the end of the last field (what :meth:`decode_rows` reads)."""
        return self._end

    @property
    def columns_needed(self) -> np.ndarray:
        """The byte positions :meth:`decode_rows` reads (layout bytes and fields), sorted:
        the other bytes of its rows may be anything."""
        spans = [(lo, hi) for lo, hi, _ in self._layout_bytes] + [
            (offset, offset + packer.size) for offset, packer, _, _ in self._packs]
        return np.unique(np.concatenate([np.arange(lo, hi) for lo, hi in spans]))

    def decode_rows(self, rows: np.ndarray) -> list[np.ndarray] | None:
        """:meth:`decode` of many messages at once: ``rows`` an (n, width) uint8 array of
        their first ``width`` ≥ :attr:`size_needed` bytes; per field an array of n values
        (of the field's dtype; (n, count) for arrays), None if any row's layout differs."""
        if rows.ndim != 2 or rows.shape[1] < self._end:
            return None
        for lo, hi, expected in self._layout_bytes:
            if (rows[:, lo:hi] != np.frombuffer(expected, dtype=np.uint8)).any():
                return None
        out = []
        for offset, packer, count, _ in self._packs:
            dtype = _NUMPY_CODES[packer.format.lstrip("<")[0]]
            values = np.ascontiguousarray(rows[:, offset:offset + packer.size]).view(dtype)
            out.append(values[:, 0] if count == 1 else values)
        return out

    def decode(self, data: bytes) -> tuple | None:
        """The fields' values from CDR bytes of the template's layout, else None."""
        if len(data) < self._end:
            return None
        for lo, hi, expected in self._layout_bytes:
            if data[lo:hi] != expected:
                return None
        if self._unpack is not None:
            return self._unpack.unpack_from(data)  # scalar fields in layout order
        out = []
        for offset, packer, count, _ in self._packs:
            v = packer.unpack_from(data, offset)
            out.append(v[0] if count == 1 else v)
        return tuple(out)


class CdrReader:
    """Reads a message of variable layout (strings, sequences) field by field from its CDR
    bytes, in declaration order — for small control messages, where ``deserialize_message``'s
    build of the rosidl object costs several times the reading (≈ 12 µs for a StreamStatus).
    Raises ValueError for another encapsulation, a malformed string or too few bytes."""

    __slots__ = ("data", "pos")

    def __init__(self, data: bytes) -> None:
        if data[:4] != ENCAPSULATION_CDR_LE:
            raise ValueError("not little-endian CDR")
        self.data = data
        self.pos = 4

    def _aligned(self, pos: int, size: int) -> int:
        """``pos`` aligned for a primitive of ``size`` bytes (relative to the end of the
        encapsulation header, as :class:`CdrLayout`)."""
        return 4 + _align(pos - 4, size)

    def _unpack(self, unpack, size: int):
        pos = self._aligned(self.pos, size)
        try:
            values = unpack(self.data, pos)
        except struct.error as exc:
            raise ValueError(f"CDR ends within a field at byte {pos}") from exc
        self.pos = pos + size
        return values

    def int32(self) -> int:
        return self._unpack(_I4, 4)[0]

    def uint32(self) -> int:
        return self._unpack(_U4, 4)[0]

    def boolean(self) -> bool:
        return self._unpack(_U1, 1)[0] != 0

    def string(self) -> str:
        return self.strings(1)[0]

    def strings(self, n: int | None = None) -> list[str]:
        """A string sequence (count first), or ``n`` strings in a row."""
        if n is None:
            n = self.uint32()
        data, pos, out = self.data, self.pos, []
        for _ in range(n):
            pos = self._aligned(pos, 4)
            if pos + 4 > len(data):
                raise ValueError(f"CDR ends within a string length at byte {pos}")
            (size,) = _U4(data, pos)
            pos += 4
            end = pos + size
            if size < 1 or end > len(data):
                raise ValueError(f"CDR string of {size} bytes at byte {pos}")
            out.append(data[pos:end - 1].decode("utf-8"))
            pos = end
        self.pos = pos
        return out

    def uint32s(self) -> list[int]:
        return self._array("I", 4)

    def uint64s(self) -> list[int]:
        return self._array("Q", 8)

    def _array(self, code: str, size: int) -> list:
        n = self.uint32()
        if not n:
            return []
        pos = self._aligned(self.pos, size)
        if pos + n * size > len(self.data):
            raise ValueError(f"CDR sequence of {n} elements at byte {self.pos}")
        self.pos = pos + n * size
        return list(struct.unpack_from(f"<{n}{code}", self.data, pos))  # format cached


_I4, _U4, _U1 = (struct.Struct(f).unpack_from for f in ("<i", "<I", "<B"))


def stamp_values(t_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of a stamp in integer nanoseconds (:data:`STAMP_FIELDS`)."""
    return divmod(int(t_ns), 1_000_000_000)


def split_blobs(encoded: np.ndarray) -> list[bytes]:
    """One ``bytes`` per message: per element of a structured array from
    :meth:`CdrLayout.encode`, or per row of :func:`encode_rows`."""
    if encoded.shape[0] == 0:
        return []
    size = encoded.nbytes // encoded.shape[0]
    buf = encoded.tobytes()
    return [buf[i:i + size] for i in range(0, len(buf), size)]


def encode_batch(template, columns: Mapping[str, object], n: int) -> list[bytes]:
    """Encode ``n`` messages of ``template``'s type (see :class:`CdrLayout`)."""
    return split_blobs(CdrLayout(template).encode(columns, n))


def encode_rows(template, columns: Mapping[str, object], n: int) -> np.ndarray:
    """The ``n`` messages of :func:`encode_batch` as an (n, size) uint8 array, one CDR message
    per row (fixed-layout types only: every message has the same size)."""
    encoded = CdrLayout(template).encode(columns, n)
    return encoded.view(np.uint8).reshape(n, encoded.dtype.itemsize)


def stamp_columns(t_ns, prefix: str = "header.stamp") -> dict[str, np.ndarray]:
    """builtin_interfaces/Time columns (sec, nanosec) from integer nanoseconds."""
    sec, nanosec = np.divmod(np.asarray(t_ns, dtype=np.int64), 1_000_000_000)
    return {f"{prefix}.sec": sec.astype(np.int32), f"{prefix}.nanosec": nanosec.astype(np.uint32)}
