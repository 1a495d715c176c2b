"""Topic names relative to the node's namespace (docs/interface.md "Topics").

The pipeline's topics are named as in the root namespace (``/wheelset/imu``); the nodes create
their publishers and subscriptions with the relative form (``wheelset/imu``), so that
``--ros-args -r __ns:=/car1/ws2`` moves a whole pipeline to ``/car1/ws2/wheelset/imu`` and in
the root namespace the names stay as they were. Everything else (stream status counts, the
recorder's bag) keeps the root-namespace names.
"""

from __future__ import annotations

#: topics that stay absolute in any namespace: sim time is one for the whole graph
GLOBAL_TOPICS = ("/clock",)


def relative(name: str) -> str:
    """The name a node creates its endpoint with: relative, unless the topic is global."""
    return name if name in GLOBAL_TOPICS else name.lstrip("/")


def local(node, resolved: str) -> str:
    """A resolved endpoint name (``/car1/ws2/wheelset/imu``) as the root-namespace name
    (``/wheelset/imu``) of the node's namespace; other names unchanged."""
    namespace = node.get_namespace().rstrip("/")
    if namespace and resolved.startswith(namespace + "/"):
        return resolved[len(namespace):]
    return resolved
