"""Node parameters: the packaged ``<node>: ros__parameters:`` files, their comments as the
parameters' descriptions, declaration with descriptors, and the parameters several nodes share."""

from __future__ import annotations

import math
import re
from pathlib import Path

import yaml
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.parameter import Parameter

from rail_adhesion.config import default_config_dir


def flatten(tree: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def unflatten(flat: dict) -> dict:
    tree: dict = {}
    for name, value in flat.items():
        node = tree
        *parents, leaf = name.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return tree


def read_ros_parameters(path: Path, node_name: str) -> dict:
    """The ``<node>: ros__parameters:`` mapping of a parameter file (nested, as written)."""
    data = yaml.safe_load(Path(path).read_text()) or {}
    try:
        return dict(data[node_name]["ros__parameters"])
    except (KeyError, TypeError):
        raise ValueError(f"{path}: no '{node_name}: ros__parameters:' section") from None


_KEY_LINE = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z0-9_]+):(?P<value>[^#]*)(#\s?(?P<doc>.*))?$")
_COMMENT_LINE = re.compile(r"^ +#\s?(?P<doc>.*)$")


def parameter_descriptions(path: Path, node_name: str) -> dict[str, str]:
    """The comment written next to each key of a ``<node>: ros__parameters:`` file (and its
    continuation lines), by dotted parameter name: the parameter's description."""
    docs: dict[str, str] = {}
    section_docs: dict[str, str] = {}
    stack: list[tuple[int, str]] = []
    last = None
    for line in Path(path).read_text().splitlines():
        match = _KEY_LINE.match(line)
        if match:
            indent = len(match["indent"])
            while stack and stack[-1][0] >= indent:
                stack.pop()
            stack.append((indent, match["key"]))
            keys = [k for _, k in stack]
            last = None
            if keys[:2] == [node_name, "ros__parameters"] and len(keys) > 2:
                last = ".".join(keys[2:])
                docs[last] = (match["doc"] or "").strip()
                if not match["value"].strip():
                    section_docs[last] = docs[last]  # a mapping: its doc describes its keys
            continue
        comment = _COMMENT_LINE.match(line)
        if comment and last is not None:
            docs[last] = (docs[last] + " " + comment["doc"].strip()).strip()
        elif line.strip() and not line.lstrip().startswith("-"):
            last = None
    for name in list(docs):
        if name in section_docs and any(k.startswith(name + ".") for k in docs):
            del docs[name]
        elif not docs[name]:
            parts = name.split(".")
            context = [section_docs.get(".".join(parts[:i]), "") for i in range(1, len(parts))]
            docs[name] = " | ".join(c for c in context if c) + f" ({parts[-1]})"
    return docs


def declare_tree(node, defaults: dict, descriptions: dict | None = None) -> dict:
    """Declare every (flattened) key of ``defaults`` as a parameter and return the values in
    force (defaults overridden by --params-file / -p), as a nested dict.

    The types come from the defaults; rclpy refuses an override of another type.
    """
    descriptions = descriptions or {}
    values = {}
    for name, default in flatten(defaults).items():
        descriptor = ParameterDescriptor(description=descriptions.get(name, ""))
        nullable = default is None
        if nullable:
            default = ""  # YAML null ("use the built-in choice") is the empty string here
        elif isinstance(default, list) and not default:
            default = [""]  # an empty list has no type; string list by convention
        value = node.declare_parameter(name, default, descriptor).value
        # rcl's parameter-file parser reads YAML null (and ~) as the string "null" ("~")
        values[name] = None if nullable and value in ("", "null", "~") else value
    return unflatten(values)


def declare_from_file(node, file_name: str, node_name: str,
                      extra: dict[str, tuple] | None = None) -> dict:
    """Declare the parameters of ``config/<file_name>`` (``<node_name>: ros__parameters:``),
    described by the file's comments, plus ``extra`` = {name: (default, description)}."""
    path = share_config(file_name)
    defaults = read_ros_parameters(path, node_name)
    docs = parameter_descriptions(path, node_name)
    for name, (default, doc) in (extra or {}).items():
        defaults[name] = default
        docs[name] = doc
    return declare_tree(node, defaults, docs)


def share_config(name: str) -> Path:
    """A packaged parameter file (``config/<name>``)."""
    return default_config_dir() / name


def parameter_overrides(overrides: dict | None) -> list[Parameter]:
    """``{name: value}`` as the ``parameter_overrides`` of a Node (they win over the file's
    defaults, as ``-p`` does)."""
    return [Parameter(k, value=v) for k, v in (overrides or {}).items()]


#: The ``end_idle_s`` parameter of every node that ends with its producers' stream.
END_IDLE_PARAMETER = (10.0, "[s] once every producer has finished, end when nothing has arrived "
                            "for this long even if announced messages are missing (lost in "
                            "transport), and log the shortfall per topic; 0 = wait for every "
                            "announced message")


#: The ``niceness`` parameter of the nodes off the sensor-to-estimate path (recorder, detector).
NICENESS_PARAMETER = (10, "[-] added to the nice value of this node's process when it runs as "
                          "its own executable (a node sharing a process leaves the process "
                          "alone): off the sensor-to-estimate path, it yields the CPU to the "
                          "simulator and the estimator under contention (live 1 kHz on two "
                          "cores: p99 latency ≈ 2 ms instead of ≈ 5 ms, docs/performance.md); "
                          "0..19, 0 = unchanged")


def end_idle_s(value) -> float:
    """The validated ``end_idle_s`` parameter (finite, >= 0)."""
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise ValueError(f"parameter end_idle_s: must be >= 0 (got {value})")
    return v
