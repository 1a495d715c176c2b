"""Random realistic scenarios (``rail-adhesion generate-suite``, docs/interface.md "Commands").

Every scenario is drawn from published ranges (docs/detection.md "Generated suites" gives
them with their sources):

* a straight lead-in of 650–800 m (the straight-track auto-zero needs ≈ 550 m), one to three
  curves — half of the successive ones reversed, with 40–80 m of straight between them —
  each with clothoid transitions of max(40 m, 1.5–3 s of running), a body of 150–400 m, a
  radius of 300–5000 m (log-uniform) and the cant a designer would give it: 40–100 % of the
  equilibrium cant h_eq = 2b_r V²/(gR) for the run's speed, at most 150 mm, so that the cant
  deficiency stays ≤ 1.0 m/s² (a curve too tight for the speed is redrawn);
* a speed of 15–55 m/s, a Dry (60 %) or Wet background, alignment irregularity low (60 %) or
  high, sensor noise 0.5–2 × the packaged noise;
* zero to three Low / Very Low patches of 20–200 m anywhere after 600 m (straights,
  transitions and curve bodies alike), at least 50 m apart;
* with ``mismatch="realistic"``: a truth vehicle (axle load × 0.90–1.25, primary stiffness
  × 0.85–1.30, damping × 0.80–1.20, conicity 0.08–0.30, contact semi-axes × 0.80–1.20),
  the real contact's Kalker coefficients × 0.8–1.2, a track database with radii × 0.92–1.08,
  cant ± 12 mm and chainage ± 25 m off, positioning with 0.5–1.5 % odometry scale error
  (either sign) and 2–5 m GNSS noise.

* with ``profile="braking"``: a ``speed_profile`` instead of the constant speed (physics.md
  §5.4): the run's speed through the lead-in, then one service brake at 0.6–1.2 m/s² (the
  published service range) from 20–80 m before the first patch (or, without a patch, from a
  point 700 m to 300 m before the end) down to 30–60 % of the speed, at least 8 m/s; in a
  quarter of the runs it brakes to a stop instead, stands 10–30 s and leaves at 0.5–1.0 m/s²
  back to min(speed, 25 m/s). These draws come from their own stream
  (``SeedSequence([seed, i, 1])``), so route, patches and sensors are those of the constant
  speed suite.

Scenario i is drawn from ``SeedSequence([seed, i])`` only, so a suite is reproducible and its
first k files do not depend on ``count``.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from rail_adhesion.config import default_config_dir, load_yaml
from rail_adhesion.scenario.loader import scenario_from_dict

__all__ = ["MISMATCH_MODES", "PROFILES", "GeneratedScenario", "braking_profile",
           "draw_scenario", "generate_suite"]

MISMATCH_MODES = ("none", "realistic")
PROFILES = ("constant", "braking")
BRAKE_RANGE_MPS2 = (0.6, 1.2)
MIN_BRAKED_SPEED_MPS = 8.0
GRAVITY_MPS2 = 9.81
RAIL_SPACING_M = 1.5
MAX_CANT_MM = 150.0
MAX_CANT_DEFICIENCY_MPS2 = 1.0
SPEED_RANGE_MPS = (15.0, 55.0)
RADIUS_RANGE_M = (300.0, 5000.0)
PATCH_LENGTH_RANGE_M = (20.0, 200.0)
FIRST_PATCH_START_M = 600.0
PATCH_GAP_M = 50.0


@dataclass
class GeneratedScenario:
    """One drawn scenario: its file contents, its truth vehicle file (or None), the index row."""

    name: str
    scenario: dict
    truth_vehicle: dict | None
    row: dict


def _designer_cant_mm(rng: np.random.Generator, radius_m: float, speed_mps: float) -> float:
    """40–100 % of the equilibrium cant at this speed, ≤ 150 mm, in 5 mm steps."""
    h_eq_mm = 1000.0 * RAIL_SPACING_M * speed_mps**2 / (GRAVITY_MPS2 * radius_m)
    return float(min(MAX_CANT_MM, 5.0 * round(h_eq_mm * rng.uniform(0.4, 1.0) / 5.0)))


def _cant_deficiency(radius_m: float, cant_mm: float, speed_mps: float) -> float:
    return speed_mps**2 / radius_m - GRAVITY_MPS2 * math.asin(cant_mm / 1000.0 / RAIL_SPACING_M)


def _curve(rng: np.random.Generator, speed_mps: float, direction: str) -> dict:
    lo, hi = RADIUS_RANGE_M
    for _ in range(100):
        radius = float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        cant = _designer_cant_mm(rng, radius, speed_mps)
        if abs(_cant_deficiency(radius, cant, speed_mps)) <= MAX_CANT_DEFICIENCY_MPS2:
            break
    else:  # only reachable for speeds far beyond the range: take the widest curve
        radius, cant = hi, MAX_CANT_MM
    return {"kind": "curve", "length_m": round(float(rng.uniform(150.0, 400.0)), 1),
            "radius_m": round(radius, 1), "cant_mm": cant, "direction": direction}


def _sections(rng: np.random.Generator, speed_mps: float) -> list[dict]:
    """Lead-in, 1–3 curves with transitions (reverse curves among them), run-out."""
    sections: list[dict] = [{"kind": "straight",
                             "length_m": round(float(rng.uniform(650.0, 800.0)), 1)}]
    direction = str(rng.choice(["right", "left"]))
    for k in range(int(rng.integers(1, 4))):
        if k > 0:
            if rng.random() < 0.5:
                direction = "left" if direction == "right" else "right"
            sections.append({"kind": "straight",
                             "length_m": round(float(rng.uniform(40.0, 80.0)), 1)})
        transition = round(max(40.0, speed_mps * float(rng.uniform(1.5, 3.0))), 1)
        sections += [{"kind": "transition", "length_m": transition},
                     _curve(rng, speed_mps, direction),
                     {"kind": "transition", "length_m": transition}]
    sections.append({"kind": "straight", "length_m": round(float(rng.uniform(150.0, 300.0)), 1)})
    return sections


def _patches(rng: np.random.Generator, length_m: float) -> list[dict]:
    """0–3 Low / Very Low patches after the lead-in's calibration stretch, apart."""
    patches: list[dict] = []
    for _ in range(int(rng.choice([0, 1, 2, 3], p=[0.15, 0.35, 0.3, 0.2]))):
        for _attempt in range(50):
            size = float(rng.uniform(*PATCH_LENGTH_RANGE_M))
            start = float(rng.uniform(FIRST_PATCH_START_M, length_m - size - 20.0))
            end = start + size
            if all(end + PATCH_GAP_M <= p["start_m"] or start >= p["end_m"] + PATCH_GAP_M
                   for p in patches):
                patches.append({"start_m": round(start, 1), "end_m": round(end, 1),
                                "condition": str(rng.choice(["low", "very_low"]))})
                break
    return sorted(patches, key=lambda p: p["start_m"])


def _truth_vehicle(rng: np.random.Generator, nominal: dict) -> tuple[dict, dict]:
    """The real vehicle: the nominal file with load, suspension, wear and patch drawn."""
    v = yaml.safe_load(yaml.safe_dump(nominal))  # a deep copy of plain data
    draws = {
        "axle_load_scale": float(rng.uniform(0.90, 1.25)),
        "stiffness_scale": float(rng.uniform(0.85, 1.30)),
        "damping_scale": float(rng.uniform(0.80, 1.20)),
        "conicity": float(rng.uniform(0.08, 0.30)),
        "semi_axes_scale": float(rng.uniform(0.80, 1.20)),
    }
    v["wheelset"]["axle_load_n"] = float(v["wheelset"]["axle_load_n"]) * draws["axle_load_scale"]
    sus = v["suspension"]
    for key in ("lateral_stiffness_npm", "longitudinal_stiffness_npm"):
        sus[key] = float(sus[key]) * draws["stiffness_scale"]
    for key in ("lateral_damping_nspm", "longitudinal_damping_nspm"):
        sus[key] = float(sus[key]) * draws["damping_scale"]
    v["profile"]["conicity"] = round(draws["conicity"], 4)
    v["profile"]["contact_angle_rad"] = None   # δ0 = λ for the cone, as in the nominal file
    for key in ("semi_axis_x_m", "semi_axis_y_m"):
        v["contact"][key] = float(v["contact"][key]) * draws["semi_axes_scale"]
    return v, {k: round(x, 4) for k, x in draws.items()}


def _mismatch(rng: np.random.Generator) -> tuple[dict, dict]:
    """The scenario keys truth (scale only), track_database, positioning, and their draws."""
    draws = {
        "creep_coefficient_scale": round(float(rng.uniform(0.8, 1.2)), 3),
        "radius_scale": round(float(rng.uniform(0.92, 1.08)), 3),
        "cant_offset_mm": round(float(rng.uniform(-12.0, 12.0)), 1),
        "chainage_offset_m": round(float(rng.uniform(-25.0, 25.0)), 1),
        "odometry_scale_error": round(float(rng.choice([-1.0, 1.0]) * rng.uniform(0.005, 0.015)),
                                      4),
        "gnss_noise_m": round(float(rng.uniform(2.0, 5.0)), 2),
    }
    keys = {
        "track_database": {k: draws[k] for k in ("radius_scale", "cant_offset_mm",
                                                 "chainage_offset_m")},
        "positioning": {k: draws[k] for k in ("odometry_scale_error", "gnss_noise_m")},
    }
    return keys, draws


def braking_profile(rng: np.random.Generator, speed_mps: float, length_m: float,
                    patches: list[dict]) -> list[dict]:
    """The braking ``speed_profile`` of the module docstring."""
    decel = float(rng.uniform(*BRAKE_RANGE_MPS2))
    lead = float(rng.uniform(20.0, 80.0))
    stop = bool(rng.random() < 0.25)
    end_fraction = float(rng.uniform(0.3, 0.6))
    target = next((p for p in patches if p["start_m"] - lead >= 650.0), None)
    start = (target["start_m"] - lead if target is not None
             else float(rng.uniform(700.0, max(700.0, length_m - 300.0))))
    start = round(max(650.0, start), 1)
    room = length_m - 20.0 - start  # the brake ends on the route
    points = [{"chainage_m": 0, "speed_mps": speed_mps},
              {"chainage_m": start, "speed_mps": speed_mps}]
    to_stop = speed_mps**2 / (2.0 * decel)
    if stop and to_stop + 100.0 <= room:
        at = round(start + to_stop, 1)
        accel = float(rng.uniform(0.5, 1.0))
        v_dep = min(speed_mps, 25.0)
        dep = min(v_dep**2 / (2.0 * accel), length_m - 10.0 - at)
        points += [{"chainage_m": at, "speed_mps": 0, "dwell_s": round(float(
            rng.uniform(10.0, 30.0)), 1)},
                   {"chainage_m": round(at + dep, 1),
                    "speed_mps": round(math.sqrt(2.0 * accel * dep), 2)}]
        return points
    v_end = max(MIN_BRAKED_SPEED_MPS, end_fraction * speed_mps)
    dist = (speed_mps**2 - v_end**2) / (2.0 * decel)
    if dist > room:  # the route ends first: brake as far as it goes
        dist = room
        v_end = math.sqrt(speed_mps**2 - 2.0 * decel * dist)
    points.append({"chainage_m": round(start + dist, 1), "speed_mps": round(v_end, 2)})
    return points


def draw_scenario(seed: int, index: int, mismatch: str = "none",
                  nominal_vehicle: dict | None = None, profile: str = "constant"
                  ) -> GeneratedScenario:
    """Scenario ``index`` of the suite with ``seed`` (module docstring)."""
    if profile not in PROFILES:
        raise ValueError(f"profile must be one of {', '.join(PROFILES)} (got {profile!r})")
    if mismatch not in MISMATCH_MODES:
        raise ValueError(f"mismatch must be one of {', '.join(MISMATCH_MODES)} (got {mismatch!r})")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    speed = round(float(rng.uniform(*SPEED_RANGE_MPS)), 2)
    sections = _sections(rng, speed)
    length = sum(s["length_m"] for s in sections)
    name = f"g{seed}_{index:03d}"
    scenario = {
        "name": name,
        "seed": int(rng.integers(1, 2**31 - 1)),
        "speed_mps": speed,
        "track": {
            "geo_origin": {"lat_deg": round(float(rng.uniform(50.0, 56.0)), 5),
                           "lon_deg": round(float(rng.uniform(-4.0, 1.0)), 5),
                           "heading_deg": round(float(rng.uniform(0.0, 360.0)), 1) % 360.0},
            "sections": sections,
            "irregularity": {"kind": "psd", "level": str(rng.choice(["low", "high"],
                                                                    p=[0.6, 0.4]))},
        },
        "adhesion": {"default": str(rng.choice(["dry", "wet"], p=[0.6, 0.4])),
                     "patches": _patches(rng, length)},
        "sensors": {"rate_hz": 500, "noise_scale": round(float(rng.uniform(0.5, 2.0)), 2)},
    }
    truth_vehicle, draws = None, {}
    if mismatch == "realistic":
        keys, draws = _mismatch(rng)
        nominal = nominal_vehicle or load_yaml(default_config_dir() / "vehicle.yaml")
        truth_vehicle, vehicle_draws = _truth_vehicle(rng, nominal)
        draws.update(vehicle_draws)
        scenario["truth"] = {"vehicle": f"vehicles/{name}.yaml",
                             "creep_coefficient_scale": draws["creep_coefficient_scale"]}
        scenario.update(keys)
    row = _index_row(scenario, draws)
    if profile == "braking":
        prng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index), 1]))
        points = braking_profile(prng, speed, length, scenario["adhesion"]["patches"])
        scenario = {("speed_profile" if k == "speed_mps" else k): (points if k == "speed_mps"
                                                                   else v)
                    for k, v in scenario.items()}
        row["speed_profile"] = ";".join(
            f"{p['chainage_m']:g}:{p['speed_mps']:g}" + (f"/{p['dwell_s']:g}s" if "dwell_s" in p
                                                         else "") for p in points)
    return GeneratedScenario(name, scenario, truth_vehicle, row)


def _index_row(sc: dict, draws: dict) -> dict:
    curves = [s for s in sc["track"]["sections"] if s["kind"] == "curve"]
    v = sc["speed_mps"]
    a_nc = [_cant_deficiency(c["radius_m"], c["cant_mm"], v) for c in curves]
    patches = sc["adhesion"]["patches"]
    return {
        "name": sc["name"], "seed": sc["seed"], "speed_mps": v,
        "length_m": round(sum(s["length_m"] for s in sc["track"]["sections"]), 1),
        "curves": ";".join(f"R{c['radius_m']:g}{c['direction'][0]}h{c['cant_mm']:g}"
                           for c in curves),
        "cant_deficiency_mps2": ";".join(f"{a:.2f}" for a in a_nc),
        "default": sc["adhesion"]["default"],
        "patches": ";".join(f"{p['start_m']:g}-{p['end_m']:g}:{p['condition']}"
                            for p in patches),
        "irregularity": sc["track"]["irregularity"]["level"],
        "noise_scale": sc["sensors"]["noise_scale"],
        **draws,
    }


def generate_suite(out_dir: str | Path, count: int, seed: int = 0, mismatch: str = "none",
                   progress: Callable[[float], None] | None = None,
                   profile: str = "constant") -> list[Path]:
    """Write ``count`` scenarios (and their truth vehicles) into ``out_dir`` plus index.csv;
    every file is loaded back through the scenario loader before the next is drawn."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    nominal = load_yaml(default_config_dir() / "vehicle.yaml")
    paths, rows = [], []
    for i in range(count):
        g = draw_scenario(seed, i, mismatch, nominal, profile)
        if g.truth_vehicle is not None:
            (out / "vehicles").mkdir(exist_ok=True)
            (out / "vehicles" / f"{g.name}.yaml").write_text(
                yaml.safe_dump(g.truth_vehicle, sort_keys=False))
        path = out / f"{g.name}.yaml"
        option = f" --profile {profile}" if profile != "constant" else ""
        path.write_text(f"# rail-adhesion generate-suite --seed {seed} --mismatch {mismatch}"
                        f"{option}: scenario {i}\n" + yaml.safe_dump(g.scenario, sort_keys=False))
        scenario_from_dict(load_yaml(path), base_dir=out, source=path.name)  # valid, or raise
        paths.append(path)
        rows.append(g.row)
        if progress is not None:
            progress((i + 1) / count)
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(out / "index.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    return paths
