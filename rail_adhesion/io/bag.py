"""MCAP bags in the rosbag2 layout: schema text, writing and reading (docs/interface.md "Bags").

A bag is a directory with ``metadata.yaml`` and one MCAP file (profile ``ros2``, schema encoding
``ros2msg`` with full nested definitions, message encoding ``cdr``, ``offered_qos_profiles`` and
``topic_type_hash`` in the channel metadata). The schema text follows rosbag2_storage_mcap's
MessageDefinitionCache: the root ``.msg`` verbatim, then every dependency not yet emitted,
depth first in sorted order, each after a line of 80 ``=`` and ``MSG: pkg/Type``.

This module needs the ament index (AMENT_PREFIX_PATH including the venv and the install tree)
for schema text, and rclpy only to serialise and deserialise messages.
"""

from __future__ import annotations

import json
import os
import re
from collections import Counter
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from io import StringIO
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from rail_adhesion.config import default_config_dir, parse_yaml, read_text_file
from rail_adhesion.io.mcap_reader import read_summary
from rail_adhesion.io.mcap_writer import McapBulkWriter, RecordRows
from rail_adhesion.io.topics import BY_NAME, Topic, qos_profile_dict

ROS_DISTRO = "kilted"
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = {
    "bool",
    "byte",
    "char",
    "float32",
    "float64",
    "int8",
    "uint8",
    "int16",
    "uint16",
    "int32",
    "uint32",
    "int64",
    "uint64",
    "string",
    "wstring",
}


MAX_STAMP_NS = (2**31 - 1) * 1_000_000_000  # a ROS time stamp's seconds are an int32


class BagError(ValueError):
    """A bag that cannot be read or written: missing, empty, not MCAP, inconsistent. The
    message is one line of at most 300 characters (paths and values from a bag are cut)."""

    def __init__(self, message: str) -> None:
        text = str(message).replace("\r", "\\r").replace("\n", "\\n")
        super().__init__(text if len(text) <= 300 else text[:299] + "…")


def _split(type_name: str) -> tuple[str, str, str]:
    parts = type_name.split("/")
    return (parts[0], parts[1], parts[2]) if len(parts) == 3 else (parts[0], "msg", parts[1])


def _share(package: str) -> Path:
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory(package))


def _msg_text(type_name: str) -> str:
    pkg, ns, name = _split(type_name)
    return (_share(pkg) / ns / f"{name}.msg").read_text()


def _dependencies(text: str, package: str) -> list[str]:
    found = set()
    for field_type in _FIELD_TYPE.findall(_strip_comments(text)):
        base = re.sub(r"<=\d+$", "", field_type)
        if base in _PRIMITIVES or base.startswith(("string<", "wstring<")):
            continue
        if base == "Header":
            base = "std_msgs/Header"
        found.add(base if "/" in base else f"{package}/{base}")
    return sorted(found)


def _strip_comments(text: str) -> str:
    lines = []
    for line in text.splitlines():
        code = line.split("#", 1)[0].strip()
        if code and "=" not in code.split()[-1] and not _is_constant(code):
            lines.append(code)
    return "\n" + "\n".join(lines) + "\n"


def _is_constant(code: str) -> bool:
    parts = code.split(None, 1)
    return len(parts) == 2 and "=" in parts[1]


@cache
def full_msg_definition(type_name: str) -> str:
    """The ``ros2msg`` schema text of ``pkg/msg/Type`` with every nested definition."""
    seen: set[str] = set()

    def rec(name: str) -> str:
        text = _msg_text(name)
        out = text
        for dep in _dependencies(text, _split(name)[0]):
            if dep not in seen:
                seen.add(dep)
                out += "\n" + "=" * 80 + "\nMSG: " + dep + "\n" + rec(dep)
        return out

    return rec(type_name)


@cache
def type_hash(type_name: str) -> str:
    """The RIHS01 type hash of ``pkg/msg/Type`` from its installed type description."""
    pkg, ns, name = _split(type_name)
    data = json.loads((_share(pkg) / ns / f"{name}.json").read_text())
    wanted = f"{pkg}/{ns}/{name}"
    return next(h["hash_string"] for h in data["type_hashes"] if h["type_name"] == wanted)


@cache
def message_class(type_name: str):
    """The rosidl Python class of ``pkg/msg/Type`` (rosidl_runtime_py is not in the wheels)."""
    import importlib

    pkg, ns, name = _split(type_name)
    return getattr(importlib.import_module(f"{pkg}.{ns}"), name)


#: libyaml's emitter where PyYAML has it: the same text as the pure-Python one (the same
#: representer; tests/test_bag.py compares the two on every packaged scenario's bag texts),
#: several times faster (≈ 15 ms of a run's metadata.yaml)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def dump_yaml(data, stream=None):
    """``yaml.safe_dump(data, stream, sort_keys=False)`` (the text when ``stream`` is None)."""
    return yaml.dump(data, stream, Dumper=_DUMPER, sort_keys=False)


@cache
def _qos_yaml(kind: str) -> str:
    stream = StringIO()
    dump_yaml([qos_profile_dict(kind)], stream)
    return stream.getvalue().strip()


class _TopicInfo(NamedTuple):
    type_name: str
    qos: list  # offered QoS profiles (rosbag2 metadata form)
    type_hash: str


class BagWriter:
    """Write a rosbag2 directory ``DIR/metadata.yaml`` + ``DIR/<name>_0.mcap``.

    Use as a context manager: the MCAP summary and metadata.yaml are written on exit, also when
    the body raises, so a crash loses nothing already written.

    ``flush_period_s`` bounds what a killed process (SIGKILL, power loss) can lose: the chunk in
    progress is finished and handed to the OS once it spans that much log time (and on
    :meth:`flush`), not only when it reaches ``chunk_size``. A bag without its summary is then
    readable up to the last finished chunk (:func:`recover_bag`, ``rail-adhesion reindex``).

    ``bulk=True`` writes through :class:`rail_adhesion.io.mcap_writer.McapBulkWriter`, which lays
    out whole chunks from message columns (:meth:`write_columns`, :meth:`write_rows`: the
    offline engine) and from messages written one by one (:meth:`write`: the recorder node).
    The file holds the same topics, messages and metadata either way. ``background`` (bulk
    only): full chunks are compressed and written by a worker thread (the recorder node, which
    must not stall a live stream; :meth:`flush` still waits for them).
    """

    def __init__(
        self,
        directory: str | os.PathLike,
        *,
        chunk_size: int = 256 * 1024,
        compression: str = "zstd",
        flush_period_s: float | None = None,
        bulk: bool = False,
        background: bool = False,
    ) -> None:
        from mcap.writer import CompressionType, Writer

        if bulk and compression not in ("zstd", "none"):
            raise ValueError("bulk writing supports zstd or no compression")
        if background and not bulk:
            raise ValueError("background chunk writing needs bulk=True")

        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        if (self.directory / "metadata.yaml").exists():
            raise BagError(f"{self.directory}: already holds a bag")
        self.file_name = f"{self.directory.name or 'bag'}_0.mcap"
        self.path = self.directory / self.file_name
        self._file = open(self.path, "wb")
        kinds = {
            "zstd": CompressionType.ZSTD,
            "lz4": CompressionType.LZ4,
            "none": CompressionType.NONE,
        }
        if bulk:

            self._writer = McapBulkWriter(self._file, chunk_size=chunk_size,
                                          compression="" if compression == "none" else "zstd",
                                          background=background)
        else:
            self._writer = Writer(self._file, chunk_size=chunk_size,
                                  compression=kinds[compression])
        self._bulk = bulk
        self._writer.start(profile="ros2", library="rail_adhesion")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._topics: dict[str, _TopicInfo] = {}
        self._counts: dict[str, int] = {}
        self._sequence = 0
        self._first_ns: int | None = None
        self._last_ns: int | None = None
        self._serialize = None
        self._run_info: dict[str, str] = {}
        self._run_info_written: dict[str, str] = {}
        self._flush_ns = None if not flush_period_s else round(flush_period_s * 1e9)
        self._chunk_first_ns: int | None = None
        self.flushes = 0
        self.closed = False

    def add_topic(self, topic: Topic | str) -> int:
        if isinstance(topic, str):
            topic = BY_NAME[topic]
        if topic.name in self._channels:
            return self._channels[topic.name]
        schema_id = self._schemas.get(topic.type_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                name=topic.type_name,
                encoding="ros2msg",
                data=full_msg_definition(topic.type_name).encode(),
            )
            self._schemas[topic.type_name] = schema_id
        channel_id = self._writer.register_channel(
            topic=topic.name,
            message_encoding="cdr",
            schema_id=schema_id,
            metadata={
                "offered_qos_profiles": _qos_yaml(topic.qos),
                "topic_type_hash": type_hash(topic.type_name),
            },
        )
        self._channels[topic.name] = channel_id
        self._topics[topic.name] = _TopicInfo(topic.type_name, [qos_profile_dict(topic.qos)],
                                              type_hash(topic.type_name))
        self._counts[topic.name] = 0
        return channel_id

    def channel_id(self, topic_name: str) -> int | None:
        """The channel id of a topic added, None for another."""
        return self._channels.get(topic_name)

    def add_channel(self, topic_name: str, type_name: str, schema_data: bytes,
                    channel_metadata: dict[str, str]) -> int:
        """Register a topic as another bag stored it (schema text and channel metadata copied
        verbatim): how :func:`recover_bag` keeps what it recovers."""
        if topic_name in self._channels:
            return self._channels[topic_name]
        schema_id = self._schemas.get(type_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(name=type_name, encoding="ros2msg",
                                                     data=schema_data)
            self._schemas[type_name] = schema_id
        channel_id = self._writer.register_channel(topic=topic_name, message_encoding="cdr",
                                                   schema_id=schema_id,
                                                   metadata=dict(channel_metadata))
        try:
            qos = yaml.safe_load(channel_metadata.get("offered_qos_profiles", "")) or []
        except yaml.YAMLError:
            qos = []
        self._channels[topic_name] = channel_id
        self._topics[topic_name] = _TopicInfo(type_name, qos if isinstance(qos, list) else [],
                                              channel_metadata.get("topic_type_hash", ""))
        self._counts[topic_name] = 0
        return channel_id

    def write(self, topic_name: str, t_ns: int, data: bytes) -> None:
        """Write one serialised (CDR) message with log and publish time ``t_ns``."""
        channel_id = self._channels.get(topic_name)
        if channel_id is None:
            channel_id = self.add_topic(topic_name)
        self._writer.add_message(
            channel_id=channel_id,
            log_time=t_ns,
            publish_time=t_ns,
            data=data,
            sequence=self._sequence,
        )
        self._sequence += 1
        self._counts[topic_name] += 1
        if self._first_ns is None or t_ns < self._first_ns:
            self._first_ns = t_ns
        if self._last_ns is None or t_ns > self._last_ns:
            self._last_ns = t_ns
        if self._flush_ns is not None:
            if self._chunk_first_ns is None:
                self._chunk_first_ns = t_ns
            elif t_ns - self._chunk_first_ns >= self._flush_ns:
                self.flush()

    def flush(self) -> None:
        """Finish the chunk in progress and hand everything written so far to the OS (a
        process killed after this loses none of it)."""
        if self.closed:
            return
        self._writer.flush()  # mcap >= 1.2: finishes the open chunk, flushes the stream
        self._chunk_first_ns = None
        self.flushes += 1

    def commit_run_info(self) -> None:
        """Write the run information now (not only at close), so that a bag whose recorder
        was killed still carries its scenario."""
        if self._run_info and self._run_info != self._run_info_written:
            self._writer.add_metadata(RUN_INFO, self._run_info)
            self._run_info_written = dict(self._run_info)

    def write_message(self, topic_name: str, t_ns: int, msg) -> None:
        if self._serialize is None:
            from rclpy.serialization import serialize_message

            self._serialize = serialize_message
        self.write(topic_name, t_ns, self._serialize(msg))

    def write_many(self, topic_name: str, stamps_ns: Iterable[int], blobs: Iterable[bytes]) -> None:
        blobs = list(blobs)
        self.write_columns([topic_name] * len(blobs), stamps_ns, blobs)

    def write_rows(self, topic_names: Sequence[str], stamps_ns: Sequence[int],
                   rows: Sequence) -> None:
        """For every stamp k, one message per topic j (in ``topic_names`` order) with CDR
        ``rows[j][k]`` ((n, size) uint8 arrays, a message per row): the same as
        :meth:`write` per message in that order; laid out in whole chunks when bulk."""
        stamps = [int(t) for t in stamps_ns]
        c, n = len(topic_names), len(stamps)
        if len(rows) != c or any(len(r) != n for r in rows):
            raise ValueError("rows need one array of len(stamps_ns) messages per topic")
        if not self._bulk or self._flush_ns is not None or n == 0:
            blobs = [[bytes(r[k]) for r in rows] for k in range(n)]
            self.write_columns(list(topic_names) * n, [t for t in stamps for _ in range(c)],
                               [b for group in blobs for b in group])
            return
        ids = [self._channels.get(name) or self.add_topic(name) for name in topic_names]
        self._writer.add_rows(ids, stamps, rows, self._sequence)
        self._account(dict.fromkeys(topic_names, n), stamps)

    def record_rows(self, topic_names: Sequence[str],
                    payloads: Sequence[tuple[np.dtype, bytes]]) -> RecordRows:
        """The record layout of :meth:`write_record_rows` for these topics (registered here
        if new), each with its CDR layout and template bytes."""
        ids = [self._channels.get(name) or self.add_topic(name) for name in topic_names]
        return RecordRows(ids, payloads)

    def write_record_rows(self, layout: RecordRows, topic_names: Sequence[str],
                          stamps_ns: Sequence[int], rows: np.ndarray) -> None:
        """:meth:`write_rows` of rows already laid out as the chunk's records
        (:meth:`RecordRows.rows`, their payload fields filled): no copy of the messages when
        bulk."""
        stamps = np.asarray(stamps_ns, dtype=np.int64)
        if not stamps.size:
            return
        if not self._bulk or self._flush_ns is not None:
            raw = rows.view(np.uint8).reshape(stamps.size, -1)
            payloads, at = [], 0
            for size in layout.payload_sizes:
                payloads.append(raw[:, at + 31:at + 31 + size])
                at += 31 + size
            self.write_rows(topic_names, stamps.tolist(), payloads)
            return
        self._writer.add_record_rows(layout, rows, stamps, self._sequence)
        self._account(dict.fromkeys(topic_names, stamps.size),
                      [int(stamps.min()), int(stamps.max())])

    def write_columns(self, topic_names: Sequence[str], stamps_ns: Iterable[int],
                      blobs: Sequence[bytes]) -> None:
        """Write message k = (topic_names[k], stamps_ns[k], blobs[k]) for every k, in order:
        the same as :meth:`write` per message; one call into the MCAP writer when bulk."""
        stamps = [int(t) for t in stamps_ns]
        if not len(topic_names) == len(stamps) == len(blobs):
            raise ValueError("topic_names, stamps_ns and blobs need one length")
        if not self._bulk or self._flush_ns is not None:
            for name, t_ns, data in zip(topic_names, stamps, blobs, strict=True):
                self.write(name, t_ns, data)
            return
        if not stamps:
            return
        ids = {name: self._channels.get(name) or self.add_topic(name)
               for name in dict.fromkeys(topic_names)}
        self._writer.add_messages([ids[name] for name in topic_names], stamps, blobs,
                                  range(self._sequence, self._sequence + len(stamps)))
        self._account(Counter(topic_names), stamps)

    def write_records(self, names: Mapping[int, str], records) -> None:
        """Copy message records read from another bag (a
        :class:`rail_adhesion.io.mcap_reader.RecordBatch` packed in order, channel ids of
        that bag, ``names`` their topics): the same as :meth:`write` of each message in
        order, the CDR bytes copied as they are (one call into the MCAP writer when bulk)."""
        n = len(records)
        if n == 0:
            return
        if not self._bulk or self._flush_ns is not None:
            channel = records.channel.tolist()
            self.write_columns([names[c] for c in channel], records.log_ns.tolist(),
                               [records.data(k) for k in range(n)])
            return
        if records.offset[0] != 0 or (np.diff(records.offset) != records.size[:-1] + 31).any():
            raise ValueError("write_records needs records packed in order (RecordBatch.take)")
        present = np.unique(records.channel)
        lut = np.zeros(int(present[-1]) + 1, dtype=np.uint16)
        for cid in present.tolist():
            lut[cid] = self._channels.get(names[cid]) or self.add_topic(names[cid])
        self._writer.add_records(lut[records.channel], records.log_ns, self._sequence,
                                 records.buffer, records.size)
        counts = np.bincount(records.channel, minlength=lut.size)
        self._account({names[c]: int(counts[c]) for c in present.tolist()},
                      [int(records.log_ns.min()), int(records.log_ns.max())])

    def copy_chunk(self, names: Mapping[int, str], chunk: bytes, message_indexes: bytes,
                   index) -> None:
        """Copy a chunk of another bag as it is (:func:`rail_adhesion.io.mcap_reader.
        chunk_bytes`; ``index`` its chunk index there, ``names`` that bag's channel id →
        topic): its messages are this bag's when each of its channel ids is this bag's id
        for the same topic (else ValueError); bulk writing only."""
        if not self._bulk or self._flush_ns is not None:
            raise ValueError("copy_chunk needs bulk writing without a flush period")
        counts = _message_index_counts(message_indexes)
        wrong = [c for c in counts if self._channels.get(names.get(c, "")) != c]
        if wrong:
            raise ValueError(f"channel id(s) {wrong} are not this bag's for their topics")
        self._writer.add_chunk(chunk, message_indexes, index, counts)
        self._account({names[c]: n for c, n in counts.items()},
                      [index.message_start_time, index.message_end_time])

    def _account(self, counts: Mapping[str, int], stamps: Sequence[int]) -> None:
        """Sequence numbers, per-topic counts and the time span of a bulk write (what
        :meth:`write` keeps per message)."""
        self._sequence += sum(counts.values())
        for name, count in counts.items():
            self._counts[name] += count
        lo, hi = min(stamps), max(stamps)
        self._first_ns = lo if self._first_ns is None else min(self._first_ns, lo)
        self._last_ns = hi if self._last_ns is None else max(self._last_ns, hi)

    def add_run_info(self, info: dict[str, str]) -> None:
        """Key/value text stored as the MCAP metadata record ``rail_adhesion`` and in
        metadata.yaml's ``custom_data``."""
        self._run_info.update({str(k): str(v) for k, v in info.items()})

    @property
    def message_count(self) -> int:
        return sum(self._counts.values())

    @property
    def message_counts(self) -> dict[str, int]:
        """Messages written so far per topic (what a reader's ``message_counts`` will say)."""
        return dict(self._counts)

    def metadata(self) -> dict:
        start = self._first_ns or 0
        duration = (self._last_ns - self._first_ns) if self._first_ns is not None else 0
        topics = [
            {
                "topic_metadata": {
                    "name": name,
                    "type": topic.type_name,
                    "serialization_format": "cdr",
                    "offered_qos_profiles": topic.qos,
                    "type_description_hash": topic.type_hash,
                },
                "message_count": self._counts[name],
            }
            for name, topic in self._topics.items()
        ]
        return {
            "rosbag2_bagfile_information": {
                "version": 9,
                "storage_identifier": "mcap",
                "duration": {"nanoseconds": duration},
                "starting_time": {"nanoseconds_since_epoch": start},
                "message_count": self.message_count,
                "topics_with_message_count": topics,
                "compression_format": "",
                "compression_mode": "",
                "relative_file_paths": [self.file_name],
                "files": [
                    {
                        "path": self.file_name,
                        "starting_time": {"nanoseconds_since_epoch": start},
                        "duration": {"nanoseconds": duration},
                        "message_count": self.message_count,
                    }
                ],
                "custom_data": {k: v for k, v in self._run_info.items()
                                if not k.startswith("file:")},
                "ros_distro": ROS_DISTRO,
            }
        }

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        text = dump_yaml(self.metadata())
        self._writer.add_metadata("rosbag2", {"serialized_metadata": text})
        if self._run_info and self._run_info != self._run_info_written:
            self._writer.add_metadata(RUN_INFO, self._run_info)
        self._writer.finish()
        self._file.close()
        tmp = self.directory / "metadata.yaml.tmp"
        tmp.write_text(text)
        tmp.replace(self.directory / "metadata.yaml")

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


def resolve_bag(path: str | os.PathLike) -> Path:
    """The MCAP file of a bag given as a rosbag2 directory or a bare ``.mcap`` file.

    The storage file named by ``metadata.yaml`` must be a plain relative name inside the bag
    directory (no absolute path, no ``..``, no link out of it): a bag is input from elsewhere."""
    p = Path(path)
    if not p.exists():
        raise BagError(f"{_short(path)}: no such bag (neither a directory nor an .mcap file)")
    if p.is_file():
        return p
    if not p.is_dir():
        raise BagError(f"{_short(path)}: not a bag (neither a directory nor a regular file)")
    meta = p / "metadata.yaml"
    if meta.exists() or meta.is_symlink():
        files = _storage_files(p, meta)
        candidate = confined_path(p, files[0], f"{meta}: relative_file_paths[0]")
        if not candidate.is_file():
            raise BagError(f"{_short(candidate)}: storage file named in metadata.yaml is missing")
        return candidate
    mcaps = sorted(p.glob("*.mcap"))
    if len(mcaps) == 1:
        return mcaps[0]
    raise BagError(f"{_short(path)}: directory holds no metadata.yaml and {len(mcaps)} .mcap "
                   "files")


def _short(value, limit: int = 200) -> str:
    text = str(value)
    return text if len(text) <= limit else f"{text[:limit]}… ({len(text)} chars)"


def _storage_files(bag_dir: Path, meta: Path) -> list[str]:
    """``relative_file_paths`` of a bag's metadata.yaml, read with the bounded loader and
    checked to be a non-empty list of strings."""
    hint = "recover the bag from its MCAP file with `rail-adhesion reindex FILE.mcap --out DIR`"
    try:
        data = parse_yaml(read_text_file(meta))
        files = data["rosbag2_bagfile_information"]["relative_file_paths"]
    except (ValueError, yaml.YAMLError, KeyError, TypeError, RecursionError) as exc:
        reason = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise BagError(f"{meta}: not a rosbag2 metadata file ({_short(reason, 80)}); "
                       f"{hint}") from None
    if not isinstance(files, list) or not files:
        raise BagError(f"{meta}: relative_file_paths must be a non-empty list of file names "
                       f"(got {_short(repr(files), 80)})")
    bad = [f for f in files if not isinstance(f, str)]
    if bad:
        raise BagError(f"{meta}: relative_file_paths must hold file names (got "
                       f"{_short(repr(bad[0]), 80)})")
    return files


def confined_path(base: Path, name: str, what: str) -> Path:
    """``base / name`` for a relative ``name`` that stays inside ``base`` (links resolved);
    anything else (absolute, ``..``, a link pointing out) raises :class:`BagError`."""
    rel = Path(name)
    if not name or rel.is_absolute() or ".." in rel.parts or "\x00" in name:
        raise BagError(f"{what}: {_short(repr(name), 120)} is not a file name inside the bag "
                       "(absolute paths and '..' are refused)")
    candidate = base / rel
    try:
        inside = candidate.resolve().is_relative_to(base.resolve())
    except (OSError, RuntimeError):
        inside = False
    if not inside:
        raise BagError(f"{what}: {_short(repr(name), 120)} leads out of the bag")
    return candidate


class BagReader:
    """Read the messages of a bag (rosbag2 directory or bare ``.mcap``), in log-time order."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = resolve_bag(path)
        if self.path.stat().st_size == 0:
            raise BagError(f"{self.path}: empty file")
        with open(self.path, "rb") as f:
            magic = f.read(8)
        if magic != b"\x89MCAP0\r\n":
            raise BagError(f"{self.path}: not an MCAP file")
        self.topics: dict[str, str] = {}
        self.qos: dict[str, str] = {}
        with open(self.path, "rb") as f:
            try:
                summary = read_summary(self.path, f)
            except Exception as exc:  # the mcap library raises several types on bad input
                reason = _short(f"{type(exc).__name__}: {exc}", 80)
                # the way out before the reason: a line cut to its limit keeps the hint
                raise BagError(f"{self.path}: unreadable MCAP summary; if the recording was "
                               f"cut short, recover it with `rail-adhesion reindex "
                               f"{_short(path, 80)}` ({reason})") from None
        _check_summary_crc(self.path, path)
        self.skipped: list[str] = []
        self.on_skip = _warn_skipped
        self._summary = summary
        if summary is None:
            raise BagError(f"{self.path}: MCAP file has no summary (truncated, or its recorder "
                           f"was killed); recover its messages with `rail-adhesion reindex "
                           f"{path}`")
        for channel in summary.channels.values():
            schema = summary.schemas.get(channel.schema_id)
            if channel.message_encoding != "cdr" or (schema and schema.encoding != "ros2msg"):
                raise BagError(f"{self.path}: topic {_short(channel.topic, 80)}: not a ROS 2 "
                               f"channel (encoding {_short(channel.message_encoding, 40)})")
            self.topics[channel.topic] = schema.name if schema else ""
            self.qos[channel.topic] = channel.metadata.get("offered_qos_profiles", "")
        stats = summary.statistics
        self.start_ns = stats.message_start_time if stats and stats.message_count else None
        self.end_ns = stats.message_end_time if stats and stats.message_count else None
        self.message_counts = (
            {
                summary.channels[cid].topic: n
                for cid, n in summary.statistics.channel_message_counts.items()
            }
            if summary.statistics
            else {}
        )

    @property
    def channel_ids(self) -> dict[str, list[int]]:
        """The file's channel ids of each topic."""
        ids: dict[str, list[int]] = {}
        for cid, channel in sorted(self._summary.channels.items()):
            ids.setdefault(channel.topic, []).append(cid)
        return ids

    def raw(self, topics: Iterable[str] | None = None) -> Iterator[tuple[str, int, bytes]]:
        """(topic, log_time_ns, CDR bytes) in log-time order.

        Every chunk is checked as it is read (its CRC, its records, its channels); a damaged
        chunk is skipped whole and named in :attr:`skipped` and through :attr:`on_skip`
        (default: a warning line on stderr), so damage never passes silently."""
        wanted = set(topics) if topics is not None else None
        beyond = 0
        for item in _checked_messages(self, wanted):
            if not 0 <= item[1] <= MAX_STAMP_NS:
                beyond += 1
                if beyond == 1:
                    self._skip(f"{self.path}: message on {item[0]} stamped {item[1]} ns, outside "
                               "what a ROS time stamp holds (0 to 2**31 s); such messages are "
                               "skipped")
                continue
            yield item

    def _skip(self, what: str) -> None:
        self.skipped.append(what)
        if self.on_skip is not None:
            self.on_skip(what)

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[tuple[str, int, object]]:
        """(topic, log_time_ns, deserialised message) in log-time order."""
        from rclpy.serialization import deserialize_message

        classes = {name: message_class(t) for name, t in self.topics.items()}
        for topic, t_ns, data in self.raw(topics):
            yield topic, t_ns, deserialize_message(data, classes[topic])


def _message_index_counts(records: bytes) -> dict[int, int]:
    """Messages per channel that a chunk's message index records list."""
    import struct

    counts, at = {}, 0
    while at + 9 <= len(records):
        opcode, length = struct.unpack_from("<BQ", records, at)
        if opcode == 0x07:  # message index: channel, then 16 bytes an entry
            channel, n_bytes = struct.unpack_from("<HI", records, at + 9)
            counts[channel] = counts.get(channel, 0) + n_bytes // 16
        at += 9 + length
    return counts


def _warn_skipped(what: str) -> None:
    import sys

    print(f"warning: {what}", file=sys.stderr, flush=True)


def _check_summary_crc(mcap_path: Path, given) -> None:
    """Refuse a file whose footer's summary CRC does not match its summary section (a
    damaged channel or chunk index would otherwise misdirect the reader silently)."""
    import struct
    import zlib

    size = mcap_path.stat().st_size
    footer_len = 1 + 8 + 8 + 8 + 4  # opcode, length, summary start, offset start, CRC
    if size < 8 + footer_len + 8:
        return
    with open(mcap_path, "rb") as f:
        f.seek(size - 8 - footer_len)
        footer = f.read(footer_len)
        if footer[0] != 0x02:
            return
        summary_start, _, crc = struct.unpack("<QQI", footer[9:])
        if crc == 0 or summary_start == 0 or summary_start >= size - 8 - footer_len:
            return
        f.seek(summary_start)
        body = f.read(size - 8 - footer_len - summary_start)
    if zlib.crc32(body + footer[:-4]) != crc:
        raise BagError(f"{mcap_path}: MCAP summary damaged (CRC mismatch); recover the "
                       f"messages with `rail-adhesion reindex {_short(given, 120)} --out DIR`")


def _checked_messages(reader: BagReader, wanted: set[str] | None
                      ) -> Iterator[tuple[str, int, bytes]]:
    """The messages of ``reader``'s chunks in log-time order (ties: file position, as the
    mcap library orders them), each chunk checked before any of its messages is given out."""
    import heapq

    summary = reader._summary
    if not summary.chunk_indexes:
        yield from _unchunked_messages(reader, wanted)
        return
    ids = {cid for cid, c in summary.channels.items() if wanted is None or c.topic in wanted}
    heap: list = []
    for index in summary.chunk_indexes:
        if wanted is None or ids & set(index.message_index_offsets):
            heap.append((index.message_start_time, index.chunk_start_offset, -1, index))
    heapq.heapify(heap)
    with open(reader.path, "rb") as f:
        while heap:
            _t, offset, position, item = heapq.heappop(heap)
            if position >= 0:
                yield item
                continue
            for k, (topic, t_ns, data) in enumerate(_read_chunk(reader, f, item, ids)):
                heapq.heappush(heap, (t_ns, offset, k, (topic, t_ns, data)))


def _read_chunk(reader: BagReader, f, index, ids: set[int]) -> list[tuple[str, int, bytes]]:
    """The wanted messages of one chunk, or none (and a warning) if the chunk is damaged:
    a CRC that does not match, a record that does not parse, an unknown channel, a message
    outside the time span its index gives."""
    from mcap.data_stream import ReadDataStream
    from mcap.records import Chunk, Message
    from mcap.stream_reader import breakup_chunk

    channels = reader._summary.channels
    try:
        f.seek(index.chunk_start_offset + 1 + 8)
        chunk = Chunk.read(ReadDataStream(f))
        header = (chunk.message_start_time, chunk.message_end_time, chunk.compression,
                  chunk.uncompressed_size, len(chunk.data))
        if header != (index.message_start_time, index.message_end_time, index.compression,
                      index.uncompressed_size, index.compressed_size):
            raise ValueError("chunk header does not match its index")
        out, found = [], 0
        for record in breakup_chunk(chunk, validate_crc=True):
            if not isinstance(record, Message):
                continue
            if record.channel_id not in channels:
                raise ValueError(f"message on unknown channel {record.channel_id}")
            if not index.message_start_time <= record.log_time <= index.message_end_time:
                raise ValueError("message stamp outside the chunk's indexed time span")
            found += 1
            if record.channel_id in ids:
                out.append((channels[record.channel_id].topic, record.log_time, record.data))
        if index.message_index_offsets and not found:
            raise ValueError("chunk holds no message, its index lists some")
        return out
    except Exception as exc:  # the mcap library raises many types on damaged bytes
        span = (f"log time {index.message_start_time * 1e-9:.3f}–"
                f"{index.message_end_time * 1e-9:.3f} s")
        reason = _short(f"{type(exc).__name__}: {exc}", 100)
        reader._skip(f"{reader.path}: chunk at byte {index.chunk_start_offset} ({span}) is "
                     f"damaged ({reason}); its messages are skipped")
        return []


def _unchunked_messages(reader: BagReader, wanted: set[str] | None
                        ) -> Iterator[tuple[str, int, bytes]]:
    """Messages of a file without chunk indexes, read linearly with CRCs checked; reading
    stops (with a warning) at the first damaged record."""
    from mcap.reader import make_reader

    with open(reader.path, "rb") as f:
        try:
            for _s, channel, message in make_reader(f, validate_crcs=True).iter_messages(
                    topics=None if wanted is None else sorted(wanted), log_time_order=True):
                yield channel.topic, message.log_time, message.data
        except Exception as exc:
            reader._skip(f"{reader.path}: damaged record "
                         f"({_short(f'{type(exc).__name__}: {exc}', 100)}); the rest of the "
                         "file is skipped")


# -- the scenario travels with the bag ---------------------------------------------------------

RUN_INFO = "rail_adhesion"


def scenario_files(scenario) -> dict[str, str]:
    """The text of a scenario and of the files it names, made self-contained: the scenario's
    ``vehicle`` (and ``sensors.noise_file``) point at files stored alongside it."""
    raw = dict(scenario.raw)
    files = {"vehicle.yaml": Path(scenario.vehicle_path).read_text()}
    raw["vehicle"] = "vehicle.yaml"
    truth_path = getattr(scenario, "truth_vehicle_path", None)
    if truth_path is not None:  # the simulated vehicle travels too (replay needs it to load)
        files["truth_vehicle.yaml"] = Path(truth_path).read_text()
        raw["truth"] = {**raw["truth"], "vehicle": "truth_vehicle.yaml"}
    sensors = dict(raw.get("sensors") or {})
    if "noise_file" in sensors:
        base = Path(scenario.source_path).parent if scenario.source_path else Path.cwd()

        for candidate in (base / sensors["noise_file"], default_config_dir().parent /
                          sensors["noise_file"], default_config_dir() / sensors["noise_file"]):
            if candidate.is_file():
                files["sensors.yaml"] = candidate.read_text()
                sensors["noise_file"] = "sensors.yaml"
                raw["sensors"] = sensors
                break
    files["scenario.yaml"] = dump_yaml(raw)
    return files


def write_run_info(writer: BagWriter, scenario) -> None:
    """Store the scenario (and its vehicle) in the bag, so a replay has its track database."""
    files = scenario_files(scenario)
    writer.add_run_info({"scenario_name": scenario.name,
                         **{f"file:{name}": text for name, text in files.items()}})
    writer.commit_run_info()


def read_run_info(path: str | os.PathLike) -> dict[str, str]:
    """The run information stored by :func:`write_run_info` ({} when the bag has none)."""
    from mcap.reader import make_reader

    mcap_path = resolve_bag(path)
    with open(mcap_path, "rb") as f:
        try:
            for record in make_reader(f).iter_metadata():
                if record.name == RUN_INFO:
                    return dict(record.metadata)
        except Exception as exc:
            raise BagError(f"{mcap_path}: unreadable metadata "
                           f"({_short(f'{type(exc).__name__}: {exc}', 120)})") from None
    return {}


_STORED_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}")
MAX_STORED_FILE_CHARS = 1024 * 1024  # as any configuration file (config.reader)


def extract_scenario(path: str | os.PathLike, directory: str | os.PathLike) -> Path | None:
    """Write the bag's stored scenario files into ``directory``; the scenario's path, or None
    if the bag carries no scenario.

    What a bag stores is input from elsewhere: each file name must be a plain name (letters,
    digits, ``_.-``; no directory, no ``..``), each file text a string of bounded size, and the
    stored scenario's ``vehicle`` and ``sensors.noise_file`` must name files stored beside it
    (or be absent: the packaged ones). Anything else raises :class:`BagError`; nothing is
    written outside ``directory`` and no file outside the bag is read."""
    info = read_run_info(path)
    files = {k[5:]: v for k, v in info.items() if isinstance(k, str) and k.startswith("file:")}
    if "scenario.yaml" not in files:
        return None
    for name, text in files.items():
        if not _STORED_NAME.fullmatch(name):
            raise BagError(f"{_short(path, 120)}: stored file name {_short(repr(name), 80)} is "
                           "not a plain file name (directories and '..' are refused)")
        if not isinstance(text, str) or len(text) > MAX_STORED_FILE_CHARS:
            raise BagError(f"{_short(path, 120)}: stored file {name}: not a text of at most "
                           f"{MAX_STORED_FILE_CHARS} characters")
    _check_stored_references(path, files)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        target = confined_path(out, name, f"{_short(path, 120)}: stored file")
        target.write_text(text)
    return out / "scenario.yaml"


def _check_stored_references(path, files: dict[str, str]) -> None:
    """The stored scenario may name only files stored with it (``vehicle``,
    ``sensors.noise_file``)."""
    try:
        raw = parse_yaml(files["scenario.yaml"])
    except (yaml.YAMLError, RecursionError):
        return  # the scenario loader reports the syntax error, naming the line
    if not isinstance(raw, dict):
        return
    sensors = raw.get("sensors")
    refs = {"vehicle": raw.get("vehicle"),
            "sensors.noise_file": sensors.get("noise_file") if isinstance(sensors, dict)
            else None}
    for key, ref in refs.items():
        if ref is not None and (not isinstance(ref, str) or ref not in files
                                or not _STORED_NAME.fullmatch(ref)):
            raise BagError(f"{_short(path, 120)}: stored scenario: {key}: "
                           f"{_short(repr(ref), 80)} is not a file stored in the bag (a "
                           "replayed scenario reads no file outside its bag)")


# -- recovery of a bag whose writer did not finish ----------------------------------------------

@dataclass
class Recovery:
    """What :func:`recover_bag` read back from a damaged or unfinished MCAP file."""

    source: Path
    output: Path
    messages: dict[str, int]
    first_ns: int | None
    last_ns: int | None
    size_bytes: int
    read_bytes: int  # the file up to the end of the last intact record
    stopped_by: str  # why reading stopped ("" at a proper end of file)
    had_summary: bool
    skipped: list = field(default_factory=list)  # damaged chunks or records read past
    ends_complete: bool = False  # the file ends with the MCAP magic: damage, not a cut

    @property
    def message_count(self) -> int:
        return sum(self.messages.values())

    @property
    def lost_bytes(self) -> int:
        return self.size_bytes - self.read_bytes

    def describe(self) -> str:
        """What was recovered and what was lost, and why (one line)."""
        span = ((self.last_ns - self.first_ns) * 1e-9 if self.first_ns is not None else 0.0)
        text = (f"recovered {self.message_count} messages ({span:.3f} s of log time) on "
                f"{len(self.messages)} topics from {self.source}")
        if self.skipped:
            text += (f"; skipped {len(self.skipped)} damaged record(s) (first: "
                     f"{self.skipped[0]})")
        if not self.had_summary and not self.stopped_by:
            text += ("; the file ends without its summary (its writer did not finish): what "
                     "it had not flushed yet is lost, at most the writer's flush period")
        if self.stopped_by:
            cause = ("the file is damaged there (it ends as a finished file would), so "
                     "everything after that point is lost" if self.ends_complete else
                     "the unfinished end of a recording cut short, at most the writer's flush "
                     "period of log time")
            text += (f"; the last {self.lost_bytes} of {self.size_bytes} bytes are unreadable "
                     f"({self.stopped_by}): {cause}")
        return text


def recover_bag(source: str | os.PathLike, out_dir: str | os.PathLike) -> Recovery:
    """Read an MCAP file record by record (mcap's StreamReader, CRCs checked) up to the first
    damaged or missing record, and write what was intact as a complete bag in ``out_dir``
    (summary, metadata.yaml; schemas, channel metadata and run information copied).

    Messages of a chunk are kept only if the whole chunk is intact (its CRC matches). Raises
    :class:`BagError` if the file is not MCAP or holds nothing recoverable.
    """
    src = resolve_bag(source)
    size = src.stat().st_size
    if size < 8:
        raise BagError(f"{src}: empty or too short to be an MCAP file")
    with open(src, "rb") as f:
        if f.read(8) != b"\x89MCAP0\r\n":
            raise BagError(f"{src}: not an MCAP file (nothing to recover)")
    intact = _read_intact(src, size)
    if not intact.channels:
        raise BagError(f"{src}: no intact channel record — nothing recoverable")
    out = Path(out_dir)
    counts, first, last = _write_recovered(out, intact)
    with open(src, "rb") as f:
        f.seek(max(size - 8, 0))
        ends_complete = f.read(8) == b"\x89MCAP0\r\n"
    return Recovery(src, out, counts, first, last, size, intact.read_bytes, intact.stopped_by,
                    intact.had_summary, intact.skipped, ends_complete)


@dataclass
class _IntactRecords:
    """What an MCAP file holds up to its first damaged record."""

    schemas: dict = field(default_factory=dict)
    channels: dict = field(default_factory=dict)
    metadata: list = field(default_factory=list)
    messages: list = field(default_factory=list)
    read_bytes: int = 8
    stopped_by: str = ""
    had_summary: bool = False
    skipped: list = field(default_factory=list)  # damaged records read past


def _read_intact(src: Path, size: int) -> _IntactRecords:
    """Walk the file record by record on its own framing (opcode, length): a chunk whose CRC
    or content is bad is skipped (named in ``skipped``) and reading goes on after it; reading
    stops only where the framing itself is lost (a length past the end of the file, a
    truncated record) or at the footer."""
    import struct

    from mcap.opcode import Opcode

    got = _IntactRecords()
    with open(src, "rb") as f:
        pos = 8
        while pos < size:
            f.seek(pos)
            head = f.read(9)
            if len(head) < 9:
                got.stopped_by = f"record header cut short at byte {pos}"
                break
            opcode, length = head[0], struct.unpack("<Q", head[1:])[0]
            if pos + 9 + length > size:
                got.stopped_by = (f"record at byte {pos} (opcode {opcode:#04x}) runs "
                                  f"{pos + 9 + length - size} bytes past the end of the file")
                break
            body = f.read(length)
            problem = _take_record(got, opcode, body)
            if problem:
                got.skipped.append(f"{'chunk' if opcode == Opcode.CHUNK else 'record'} at "
                                   f"byte {pos}: {problem}")
            pos += 9 + length
            got.read_bytes = pos
            if opcode == Opcode.FOOTER:
                got.had_summary = True
                got.read_bytes = size
                break
    return got


def _take_record(got: _IntactRecords, opcode: int, body: bytes) -> str:
    """Keep one record's schemas, channels, messages and metadata; the reason it was
    refused ("" if kept or not needed)."""
    from io import BytesIO

    from mcap.data_stream import ReadDataStream
    from mcap.opcode import Opcode
    from mcap.records import Channel, Chunk, Message, Metadata, Schema
    from mcap.stream_reader import breakup_chunk

    readers = {Opcode.SCHEMA: Schema.read, Opcode.CHANNEL: Channel.read,
               Opcode.METADATA: Metadata.read, Opcode.CHUNK: Chunk.read,
               Opcode.MESSAGE: lambda s: Message.read(s, len(body))}
    if opcode not in readers:
        return ""
    try:
        record = readers[opcode](ReadDataStream(BytesIO(body)))
        inner = breakup_chunk(record, validate_crc=True) if opcode == Opcode.CHUNK else [record]
    except Exception as exc:  # the mcap library raises many types on damaged bytes
        return _short(f"{type(exc).__name__}: {exc}", 100)
    for r in inner:
        if isinstance(r, Schema):
            got.schemas[r.id] = r
        elif isinstance(r, Channel):
            got.channels[r.id] = r
        elif isinstance(r, Message):
            got.messages.append(r)
        elif isinstance(r, Metadata):
            got.metadata.append(r)
    return ""


def _write_recovered(out: Path, intact: _IntactRecords
                     ) -> tuple[dict[str, int], int | None, int | None]:
    """Write the intact channels (those with their schema), the run information and their
    messages in log-time order; returns the messages per topic and the first/last stamps."""
    schemas, channels = intact.schemas, intact.channels
    usable = [m for m in intact.messages if m.channel_id in channels
              and channels[m.channel_id].schema_id in schemas]
    counts: dict[str, int] = {}
    with BagWriter(out) as writer:
        for channel in channels.values():
            schema = schemas.get(channel.schema_id)
            if schema is None:
                continue
            writer.add_channel(channel.topic, schema.name, schema.data, dict(channel.metadata))
            counts[channel.topic] = 0
        for record in intact.metadata:
            if record.name == RUN_INFO:
                writer.add_run_info(dict(record.metadata))
        for m in sorted(usable, key=lambda m: (m.log_time, m.sequence)):
            topic = channels[m.channel_id].topic
            writer.write(topic, m.log_time, m.data)
            counts[topic] += 1
        first, last = writer._first_ns, writer._last_ns
    return counts, first, last


def bag_is_complete(path: str | os.PathLike) -> bool:
    """True if the bag has metadata.yaml (directories) and a readable MCAP summary."""
    p = Path(path)
    if p.is_dir() and not (p / "metadata.yaml").is_file():
        return False
    try:
        BagReader(p)
    except BagError:
        return False
    return True
