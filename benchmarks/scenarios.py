"""The benchmark scenarios: a route of repeated 2 km blocks and a short run (written as
scenario files, so that every benchmark runs what a user would)."""

from __future__ import annotations

import textwrap
from pathlib import Path

__all__ = ["route_scenario", "short_scenario"]

_ROUTE_SECTIONS = """\
    - {kind: straight, length_m: 600}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 500, radius_m: 800, cant_mm: 120, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 400}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 200, radius_m: 1200, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 80}
"""  # 2000 m, repeated


def route_scenario(length_km: float, rate_hz: float, path: Path) -> Path:
    """A route of ``length_km`` rounded to whole 2 km blocks, at least one (each block
    straights, transitions and both-hand curves), low-level irregularity, one Low and one Wet
    patch per block, at 30 m/s."""
    blocks = max(1, round(length_km / 2.0))
    patches = "".join(
        f"    - {{start_m: {2000 * b + 900}, end_m: {2000 * b + 1000}, condition: low}}\n"
        f"    - {{start_m: {2000 * b + 1750}, end_m: {2000 * b + 1850}, condition: wet}}\n"
        for b in range(blocks))
    text = textwrap.dedent(f"""\
        name: bench_route_{blocks * 2}km
        seed: 11
        speed_mps: 30.0
        track:
          geo_origin: {{lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}}
          sections:
        """) + "".join("  " + line + "\n"
                       for _ in range(blocks) for line in _ROUTE_SECTIONS.splitlines()) + \
        textwrap.dedent("""\
          irregularity: {kind: psd, level: low}
        adhesion:
          default: dry
          patches:
        """) + patches + f"sensors: {{rate_hz: {rate_hz:g}, noise_scale: 1.0}}\n"
    path.write_text(text)
    return path


def short_scenario(duration_s: float, rate_hz: float, path: Path) -> Path:
    """The first ``duration_s`` of the route at 30 m/s (for the ROS runs)."""
    length = 30.0 * duration_s
    text = textwrap.dedent(f"""\
        name: bench_short
        seed: 5
        speed_mps: 30.0
        track:
          geo_origin: {{lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}}
          sections:
            - {{kind: straight, length_m: {0.3 * length:.1f}}}
            - {{kind: transition, length_m: {0.2 * length:.1f}}}
            - {{kind: curve, length_m: {0.5 * length:.1f}, radius_m: 800, cant_mm: 120,
                direction: right}}
          irregularity: {{kind: psd, level: low}}
        adhesion:
          default: dry
          patches:
            - {{start_m: {0.6 * length:.1f}, end_m: {0.8 * length:.1f}, condition: low}}
        sensors: {{rate_hz: {rate_hz:g}, noise_scale: 1.0}}
        """)
    path.write_text(text)
    return path
