"""Node health on /diagnostics: one DiagnosticStatus per node, with its rate and delay."""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from rail_adhesion.io.messages import stamp
from rail_adhesion.io.topics import DIAGNOSTICS
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.qos import qos_profile


class Diagnostics:
    """One DiagnosticStatus per node on /diagnostics, about once a second.

    Every status carries the node's processing rate (``rate_hz``: messages handled per second
    since the last status) and delay (``delay_ms_mean`` / ``delay_ms_max``: from the arrival of
    the input to the end of its processing), fed by :meth:`tick`.
    """

    def __init__(self, node, name: str, period_s: float = 1.0) -> None:
        self.node = node
        self.name = name
        self.publisher = node.create_publisher(DiagnosticArray, relative(DIAGNOSTICS.name),
                                               qos_profile("stream"))
        self.period_s = period_s
        self._last = 0.0
        self._start = time.monotonic()
        self._window_start = self._start
        self._count = 0
        self._delay_sum = 0.0
        self._delay_n = 0
        self._delay_max = 0.0

    def tick(self, delay_s: float | None = None, n: int = 1) -> None:
        """Count ``n`` handled messages; ``delay_s`` = arrival-to-done time of this one."""
        self._count += n
        if delay_s is not None:
            self._delay_sum += delay_s
            self._delay_n += 1
            self._delay_max = max(self._delay_max, delay_s)

    def _rate_and_delay(self) -> dict:
        now = time.monotonic()
        elapsed = max(now - self._window_start, 1e-9)
        out = {"rate_hz": f"{self._count / elapsed:.1f}"}
        if self._delay_n:
            out["delay_ms_mean"] = f"{1e3 * self._delay_sum / self._delay_n:.3f}"
            out["delay_ms_max"] = f"{1e3 * self._delay_max:.3f}"
        self._window_start = now
        self._count = self._delay_n = 0
        self._delay_sum = self._delay_max = 0.0
        return out

    def due(self) -> bool:
        """Whether a status is due (one per ``period_s``): build it only then."""
        return time.monotonic() - self._last >= self.period_s

    def maybe_publish(self, stamp_ns: int, level: int, message: str, values: dict) -> None:
        if self.due():
            self.publish(stamp_ns, level, message, values)

    def publish(self, stamp_ns: int, level: int, message: str, values: dict) -> DiagnosticArray:
        """Publish a status now; returns the message."""
        self._last = time.monotonic()
        array = DiagnosticArray()
        array.header.stamp = stamp(stamp_ns)
        status = DiagnosticStatus(level=bytes([level]), name=f"rail_adhesion/{self.name}",
                                  message=message, hardware_id=self.name)
        values = {**self._rate_and_delay(), **values}
        # keys are identifiers (no spaces): tools that index by key (aggregators, plots) need it
        status.values = [KeyValue(key=str(k).replace(" ", "_"), value=str(v))
                         for k, v in values.items()]
        array.status = [status]
        self.publisher.publish(array)
        return array
