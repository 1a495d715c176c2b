"""The one configuration reader: YAML loading, typed and bounded fields, one-line errors.

Every configuration file of the project (vehicle, sensor noise, scenario, estimator, detector,
fault detection) is read through :func:`load_yaml` and :class:`Reader`. A bad value raises
:class:`ConfigError`, whose one-line message names the file, the dotted key and the problem.
A section whose keys are fixed is described as a table of :class:`Field` (built with
:func:`number`, :func:`numbers`, :func:`integer`, :func:`boolean`, :func:`string`,
:func:`mapping`) and read by :meth:`Reader.section`; checks between fields stay with the caller.
"""

from __future__ import annotations

import copy
import math
import os
import re
import stat
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml


class ConfigError(ValueError):
    """Bad configuration input; ``str()`` is one line: ``"<source>: <key>: <problem>"``."""

    def __init__(self, source: str, key: str, problem: str) -> None:
        # cut so that the line stays readable whatever a file holds (a 10 MB key or name); the
        # CLI cuts its line further (cli/common.py one_line)
        source, key = _clip_text(str(source), 100), _clip_text(str(key), 100)
        self.source, self.key, self.problem = source, key, _clip_text(str(problem), 1000)
        problem = self.problem
        super().__init__(f"{source}: {key}: {problem}" if key else f"{source}: {problem}")

    def __reduce__(self):  # keep it picklable (errors cross process boundaries in batch runs)
        return (type(self), (self.source, self.key, self.problem))


# ---------------------------------------------------------------------------------------------
# Config directory and YAML


def default_config_dir() -> Path:
    """The packaged ``config`` directory.

    Looked up in order: ``$RAIL_ADHESION_CONFIG_DIR``; the source tree (``<repo>/config``);
    an ament/colcon install (``<prefix>/share/rail_adhesion/config`` above the module);
    ``sys.prefix/share/rail_adhesion/config``.
    """
    env = os.environ.get("RAIL_ADHESION_CONFIG_DIR")
    candidates = [Path(env)] if env else []
    here = Path(__file__).resolve().parent
    source_tree = here.parents[1]  # rail_adhesion/config/reader.py -> the repository
    candidates.append(source_tree / "config")
    candidates += [p / "share" / "rail_adhesion" / "config" for p in here.parents]
    candidates.append(Path(sys.prefix) / "share" / "rail_adhesion" / "config")
    for c in candidates:
        if (c / "vehicle.yaml").is_file():
            return c
    return source_tree / "config"


# Bounds of what a configuration file may hold: far above any real file (the largest
# packaged one is a few kB, a scenario a few hundred nodes), far below what would stall a run.
MAX_FILE_BYTES = 1024 * 1024
MAX_YAML_NODES = 50_000  # composed, and after alias expansion ("billion laughs" stop here)
MAX_YAML_DEPTH = 64
MAX_VALUE_CHARS = 200  # of an offending value quoted in an error message


def clip(value: Any, limit: int = MAX_VALUE_CHARS) -> str:
    """``repr(value)`` cut to ``limit`` characters (an error message quotes at most that much
    of an offending value; a 10 MB name must not become a 10 MB line)."""
    try:
        text = repr(value)
    except RecursionError:  # a self-referencing alias
        text = f"<recursive {type(value).__name__}>"
    if len(text) <= limit:
        return text
    return f"{text[:limit]}… ({len(text)} chars)"


def _clip_text(text: str, limit: int) -> str:
    return text if len(text) <= limit else f"{text[:limit]}… ({len(text)} chars)"


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads 1e5 / 7.5e6 as floats (YAML 1.1 wants a dot and a signed
    exponent, so PyYAML would otherwise return the string "7.5e6"), rejects duplicate keys
    (PyYAML silently keeps the last one) and bounds the nesting depth and the node count after
    alias expansion (both checked while composing, before anything is built)."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0
        self._composed = 0
        self._expanded: dict[int, int] = {}

    def compose_node(self, parent, index):
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nesting deeper than {MAX_YAML_DEPTH} levels",
                    self.peek_event().start_mark)
            self._composed += 1
            if self._composed > MAX_YAML_NODES:  # stop parsing early, not after the whole file
                raise yaml.composer.ComposerError(
                    None, None, f"more than {MAX_YAML_NODES} values",
                    self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def compose_document(self):
        node = super().compose_document()
        if _expanded_size(node, self._expanded, set()) > MAX_YAML_NODES:
            raise yaml.composer.ComposerError(
                None, None, f"more than {MAX_YAML_NODES} values once aliases are expanded "
                "(an alias bomb?)", node.start_mark)
        return node

    def construct_yaml_int(self, node):
        if len(node.value) > 400:  # int() of 4300+ digits raises outside the YAML errors
            raise yaml.constructor.ConstructorError(
                None, None, f"integer of {len(node.value)} digits is too large",
                node.start_mark)
        return yaml.constructor.SafeConstructor.construct_yaml_int(self, node)  # both loaders

    def construct_mapping(self, node, deep=False):
        return _unique_keys_mapping(self, node, deep)


def _unique_keys_mapping(loader, node, deep: bool) -> dict:
    """A mapping node's value; a key given twice is an error (both loaders)."""
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if isinstance(key, str) and key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {clip(key)}", key_node.start_mark)
        seen.add(key)
    return yaml.constructor.SafeConstructor.construct_mapping(loader, node, deep=deep)


_Loader.add_constructor("tag:yaml.org,2002:int", _Loader.construct_yaml_int)


def _expanded_size(node, memo: dict[int, int], active: set[int]) -> int:
    """Values of ``node`` counting every alias as a copy of its anchor (memoised per node, so
    the walk itself is linear in the composed graph; stops at the first cycle)."""
    key = id(node)
    if key in memo:
        return memo[key]
    if key in active:  # a recursive alias: infinitely large once expanded
        return MAX_YAML_NODES + 1
    if isinstance(node, yaml.ScalarNode):
        return 1
    active.add(key)
    total = 1
    for item in node.value:
        parts = item if isinstance(item, tuple) else (item,)
        for part in parts:
            total += _expanded_size(part, memo, active)
            if total > MAX_YAML_NODES:
                break
    active.discard(key)
    memo[key] = total
    return total


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.VERBOSE,
    ),
    list("-+0123456789."),
)


def read_text_file(path: str | Path, max_bytes: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes``; anything else raises
    ``ValueError`` with a one-line reason. A FIFO or a device is refused from its ``stat``
    before it is opened (opening a FIFO blocks until a writer comes), and the file is opened
    non-blocking in case it changed in between."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise ValueError(f"cannot read file ({exc.strerror or exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"not a regular file ({_file_kind(st.st_mode)})")
    if st.st_size > max_bytes:
        raise ValueError(f"file too large ({st.st_size} bytes, limit {max_bytes})")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise ValueError(f"cannot read file ({exc.strerror or exc})") from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
            raise ValueError("not a regular file")
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise ValueError(f"file too large (more than {max_bytes} bytes)")
    return decode_text(data)


def decode_text(data: bytes) -> str:
    """``data`` as UTF-8 text; UTF-16/32 and binary data raise ``ValueError`` (one line)."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise ValueError("UTF-16/32 text (byte-order mark); save the file as UTF-8")
    if b"\x00" in data:
        raise ValueError(f"binary data (NUL byte at offset {data.index(0)}), not UTF-8 text")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"not UTF-8 text (invalid byte at offset {exc.start})") from None
    return text.removeprefix("\ufeff")


def _file_kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a plain file"


def parse_yaml(text: str) -> Any:
    """Parse YAML text with the bounded loader; errors are ``yaml.YAMLError``. The compiled
    parser (libyaml, ≈ 10× faster) reads a text within the bounds (checked on its events
    before anything is composed); a text it refuses or finds out of bounds is parsed again by
    the Python loader, whose value or error is the answer."""
    data = _fast_parse(text) if _FastLoader is not None else _NOT_PARSED
    if data is not _NOT_PARSED:
        return data
    loader = _Loader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


_NOT_PARSED = object()
_CSafeLoader = getattr(yaml, "CSafeLoader", None)
if _CSafeLoader is not None:
    class _FastLoader(_CSafeLoader):  # the resolvers and constructors of _Loader
        yaml_implicit_resolvers = _Loader.yaml_implicit_resolvers
        yaml_constructors = _Loader.yaml_constructors
        def construct_mapping(self, node, deep=False):
            return _unique_keys_mapping(self, node, deep)
else:
    _FastLoader = None


def _fast_parse(text: str) -> Any:
    """``text``'s value by the compiled parser, or :data:`_NOT_PARSED` (an error, too deep,
    too many values, with aliases or not)."""
    depth, nodes = 0, 0
    loader = _FastLoader(text)
    try:
        while loader.check_event():  # the bounds, from the events (no recursion)
            event = loader.get_event()
            if isinstance(event, yaml.AliasEvent):
                return _NOT_PARSED  # alias expansion: the Python loader counts it
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
            nodes += isinstance(event, (yaml.ScalarEvent, yaml.CollectionStartEvent))
            if depth + 1 > MAX_YAML_DEPTH or nodes > MAX_YAML_NODES:
                return _NOT_PARSED
        loader.dispose()
        loader = _FastLoader(text)
        return loader.get_single_data()
    except (yaml.YAMLError, ValueError, TypeError, RecursionError):
        return _NOT_PARSED
    finally:
        loader.dispose()


#: parsed files by their text: a run reads the same configuration files several times (the
#: estimator's on every model switch), and the pure-Python parser costs ≈ 30 ms a file
_PARSED: dict[str, Any] = {}
_PARSED_MAX = 64


def _parsed(text: str) -> Any:
    """:func:`parse_yaml` of ``text``, from the cache when read before (a deep copy: callers
    may change what they get)."""
    if text not in _PARSED:
        data = parse_yaml(text)
        if len(_PARSED) >= _PARSED_MAX:
            _PARSED.pop(next(iter(_PARSED)))
        _PARSED[text] = data
    return copy.deepcopy(_PARSED[text])


def load_yaml(path: str | Path, error: type[ConfigError] = ConfigError) -> Any:
    """Parse a YAML file; a missing, special, oversized, non-UTF-8 or malformed file, an
    alias bomb or too deep a nesting becomes ``error`` (one line)."""
    path = Path(path)
    name = _clip_text(path.name, 100)
    try:
        text = read_text_file(path)
    except ValueError as exc:
        raise error(name, "", str(exc)) from None
    try:
        return _parsed(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "?"
        problem = getattr(exc, "problem", None) or (str(exc).splitlines() or ["?"])[0]
        raise error(name, "", f"invalid YAML at {where}: {_clip_text(problem, 200)}") from None
    except RecursionError:  # a last guard: the depth bound above should come first
        raise error(name, "", "invalid YAML: nested too deeply") from None


# ---------------------------------------------------------------------------------------------
# Typed field readers


class Reader:
    """Pulls typed, checked values out of nested mappings, naming the dotted key on error."""

    def __init__(self, source: str, error: type[ConfigError] = ConfigError) -> None:
        self.source, self.error = source, error

    def fail(self, key: str, problem: str) -> ConfigError:
        return self.error(self.source, key, problem)

    def mapping(self, value: Any, key: str, required: set[str], optional: set[str]) -> dict:
        if not isinstance(value, Mapping):
            raise self.fail(key or "<top level>", f"must be a mapping (got {_kind(value)})")
        prefix = f"{key}." if key else ""
        for k in value:
            if not isinstance(k, str) or k not in required | optional:
                allowed = ", ".join(sorted(required | optional))
                raise self.fail(f"{prefix}{k}", f"unknown key (allowed: {allowed})")
        for k in sorted(required):
            if k not in value:
                raise self.fail(f"{prefix}{k}", "missing required key")
        return dict(value)

    def number(self, value: Any, key: str, *, gt: float | None = None, ge: float | None = None,
               le: float | None = None, lt: float | None = None, unit: str = "",
               finite: bool = True) -> float:
        """A number (not a bool) within the bounds given; finite unless ``finite`` is false
        (then ±inf passes, NaN never does)."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"must be a number (got {_kind(value)} {clip(value)})")
        try:
            v = float(value)
        except OverflowError:
            raise self.fail(key, f"must be a finite number (got an integer of "
                                 f"{len(str(value))} digits, too large for a float)") from None
        u = f" {unit}" if unit else ""
        if math.isnan(v) or (finite and not math.isfinite(v)):
            raise self.fail(key, f"must be finite (got {value})" if finite
                            else f"must be a number (got {value})")
        if gt is not None and not v > gt:
            raise self.fail(key, f"must be > {gt:g}{u} (got {v:g})")
        if ge is not None and not v >= ge:
            raise self.fail(key, f"must be >= {ge:g}{u} (got {v:g})")
        if le is not None and not v <= le:
            raise self.fail(key, f"must be <= {le:g}{u} (got {v:g})")
        if lt is not None and not v < lt:
            raise self.fail(key, f"must be < {lt:g}{u} (got {v:g})")
        return v

    def integer(self, value: Any, key: str, *, ge: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key, f"must be an integer (got {_kind(value)} {clip(value)})")
        if abs(value) >= 2**63:
            raise self.fail(key, f"must be an integer below 2**63 (got {clip(value, 40)})")
        if ge is not None and value < ge:
            raise self.fail(key, f"must be >= {ge} (got {value})")
        return int(value)

    def string(self, value: Any, key: str, choices: tuple[str, ...] | None = None) -> str:
        if not isinstance(value, str):
            raise self.fail(key, f"must be a string (got {_kind(value)} {clip(value)})")
        if choices is not None and value not in choices:
            raise self.fail(key, f"must be one of {', '.join(choices)} (got {clip(value)})")
        return value

    def boolean(self, value: Any, key: str) -> bool:
        if not isinstance(value, bool):
            raise self.fail(key, f"must be true or false (got {clip(value)})")
        return value

    def choice(self, value: Any, key: str, choices: tuple[str, ...]) -> str:
        """A string out of ``choices``."""
        return self.string(value, key, choices)

    def numbers(self, value: Any, key: str, *, length: int | None = None,
                ge: float | None = None, unit: str = "", finite: bool = True
                ) -> tuple[float, ...]:
        """A list of numbers (any sequence but a string: a ROS double-array parameter arrives
        as ``array.array``), of ``length`` items when given, each ``>= ge`` and finite unless
        ``finite`` is false."""
        if isinstance(value, str | bytes) or not isinstance(value, Sequence):
            raise self.fail(key, f"must be a list of numbers (got {_kind(value)} {clip(value)})")
        if length is not None and len(value) != length:
            raise self.fail(key, f"must hold {length} numbers (got {len(value)}: {clip(value)})")
        return tuple(self.number(v, f"{key}[{i}]", ge=ge, unit=unit, finite=finite)
                     for i, v in enumerate(value))

    def section(self, value: Any, key: str, fields: Mapping[str, Field]) -> dict[str, Any]:
        """A mapping read field by field from a table: every key of ``fields`` without a
        default is required, no other key is allowed; values are checked in table order and
        returned (defaults filled in) under the same names."""
        required = {k for k, f in fields.items() if f.default is _REQUIRED}
        raw = self.mapping(value, key, required, set(fields) - required)
        prefix = f"{key}." if key else ""
        return {k: f.read(self, raw.get(k, f.default), prefix + k) for k, f in fields.items()}


class _Required:
    def __repr__(self) -> str:
        return "<required>"


_REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Field:
    """How one key of a section is read (:meth:`Reader.section`): its kind ("number",
    "integer", "boolean", "string", "numbers": a list of ``length`` numbers, "mapping": any
    mapping, left to the caller), bounds, unit,
    choices, a default (absent: required) and whether null is allowed (read as None)."""

    kind: str = "number"
    gt: float | None = None
    ge: float | None = None
    le: float | None = None
    lt: float | None = None
    unit: str = ""
    choices: tuple[str, ...] | None = None
    default: Any = _REQUIRED
    nullable: bool = False
    length: int | None = None

    @property
    def required(self) -> bool:
        """True when the key has no default."""
        return self.default is _REQUIRED

    def read(self, rd: Reader, value: Any, key: str) -> Any:
        if value is None and self.nullable:
            return None
        if self.kind == "number":
            return rd.number(value, key, gt=self.gt, ge=self.ge, le=self.le, lt=self.lt,
                             unit=self.unit)
        if self.kind == "integer":
            return rd.integer(value, key, ge=None if self.ge is None else int(self.ge))
        if self.kind == "boolean":
            return rd.boolean(value, key)
        if self.kind == "string":
            return rd.string(value, key, self.choices)
        if self.kind == "numbers":
            return rd.numbers(value, key, length=self.length, ge=self.ge, unit=self.unit)
        if self.kind == "mapping":  # its keys and values are the caller's to check
            if not isinstance(value, Mapping):
                raise rd.fail(key, f"must be a mapping (got {_kind(value)})")
            return dict(value)
        raise ValueError(f"unknown field kind {self.kind!r}")


def number(*, gt: float | None = None, ge: float | None = None, le: float | None = None,
           lt: float | None = None, unit: str = "", default: Any = _REQUIRED,
           nullable: bool = False) -> Field:
    """A finite number within the bounds given (None too when ``nullable``)."""
    return Field("number", gt=gt, ge=ge, le=le, lt=lt, unit=unit, default=default,
                 nullable=nullable)


def integer(*, ge: int | None = None, default: Any = _REQUIRED) -> Field:
    """An integer (not a bool), ``>= ge`` when given."""
    return Field("integer", ge=ge, default=default)


def boolean(*, default: Any = _REQUIRED) -> Field:
    """true or false."""
    return Field("boolean", default=default)


def numbers(*, length: int | None = None, ge: float | None = None, unit: str = "",
            default: Any = _REQUIRED) -> Field:
    """A list of finite numbers (``length`` of them when given), each ``>= ge``."""
    return Field("numbers", ge=ge, unit=unit, default=default, length=length)


def mapping(*, default: Any = _REQUIRED) -> Field:
    """A mapping whose keys and values the caller checks."""
    return Field("mapping", default=default)


def string(choices: tuple[str, ...] | None = None, *, default: Any = _REQUIRED,
           nullable: bool = False) -> Field:
    """A string (out of ``choices`` when given; None too when ``nullable``)."""
    return Field("string", choices=choices, default=default, nullable=nullable)


def _kind(value: Any) -> str:
    return {dict: "mapping", list: "list", str: "string", type(None): "null"}.get(
        type(value), type(value).__name__)
