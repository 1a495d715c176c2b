"""Detector tuning on cached estimates: each run of a scenario set is simulated and estimated
once (``cache``), then only the detector runs again for each candidate setting (``score``).

    python scripts/tune_detector.py cache DIR --seeds 5 config/scenarios/suite/*.yaml
    python scripts/tune_detector.py score DIR [--set key=value ...]
    python scripts/tune_detector.py cache DIR --known vehicle,track FILES...   (an oracle)

For the tuning sets only (config/scenarios/suite, tuning_mismatch, tuning_mismatch_b,
tuning_braking): the validation set is measured once with ``rail-adhesion evaluate``, never
tuned on."""

from __future__ import annotations

import argparse
import ast
import dataclasses
import json
import pickle
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rail_adhesion.config import Reader
from rail_adhesion.detection.settings import load_detector_config
from rail_adhesion.estimation.track_matching import SOURCES
from rail_adhesion.evaluation.batch import scenario_with_seed
from rail_adhesion.evaluation.braking import aggregate_braking, braking_scores_of_run
from rail_adhesion.evaluation.detection import aggregate, score_run
from rail_adhesion.pipeline.engine import PipelineRun, detect, estimate, simulate
from rail_adhesion.scenario.mismatch import TrackDatabase, database_track, read_track_database

#: the vehicle's fields that a scenario's truth draws apart from the model, by group
VEHICLE_GROUPS = {
    "conicity": ("conicity", "contact_angle_rad", "profile"),
    "stiffness": ("lateral_stiffness_npm", "longitudinal_stiffness_npm"),
    "damping": ("lateral_damping_nspm", "longitudinal_damping_nspm"),
    "load": ("axle_load_n", "suspended_mass_kg"),  # the load-weigh reading moves both
    "patch": ("patch",),
}
#: the track database's errors (scenario key ``track_database``) by group, with their values
#: when known
DATABASE_GROUPS = {"radius": ("radius_scale", 1.0), "cant": ("cant_offset_mm", 0.0),
                   "chainage": ("chainage_offset_m", 0.0)}
#: what ``cache --known`` can hand the train from the simulator's truth (an oracle, to measure
#: what an identification could give at most): a group of the vehicle's fields, the whole
#: vehicle, one of the database's errors, the true track
KNOWABLE = {**VEHICLE_GROUPS,
            "vehicle": tuple(f for fields in VEHICLE_GROUPS.values() for f in fields),
            **{group: () for group in DATABASE_GROUPS}, "track": ()}


def with_known(scenario, known: Sequence[str]):
    """``scenario`` whose vehicle model has the truth vehicle's fields of the groups
    ``known`` (:data:`KNOWABLE`) and whose track database is the true track if "track" is
    among them, else the database without the errors named: what the estimator and detector
    would have with a perfect identification."""
    fields = {f for group in known for f in KNOWABLE[group]}
    changes = {}
    if fields:
        truth = scenario.truth_vehicle
        changes["vehicle"] = dataclasses.replace(
            scenario.vehicle, **{f: getattr(truth, f) for f in sorted(fields)})
    if "track" in known:
        changes["database_track"] = scenario.track
    elif any(group in DATABASE_GROUPS for group in known):
        raw = scenario.raw.get("track_database")
        db = (TrackDatabase() if raw is None
              else read_track_database(Reader(scenario.name), raw))  # the loader's own reading
        db = dataclasses.replace(db, **dict(DATABASE_GROUPS[g] for g in known
                                            if g in DATABASE_GROUPS))
        changes["database_track"] = database_track(scenario.track, db)
    return dataclasses.replace(scenario, **changes) if changes else scenario


def _known_groups(text: str) -> tuple[str, ...]:
    groups = tuple(g for g in text.split(",") if g)
    bad = [g for g in groups if g not in KNOWABLE]
    if bad:
        raise argparse.ArgumentTypeError(
            f"unknown group {bad[0]!r} (one of {', '.join(KNOWABLE)})")
    return groups


def _cache_one(job) -> str:
    path, k, out, source, known = job
    scenario = with_known(scenario_with_seed(path, k), known)
    target = Path(out) / f"{scenario.name}__seed{scenario.seed}.pkl"
    if target.exists():
        return target.name
    sim = simulate(scenario)
    sim.track_source = source
    est = estimate(sim)
    est._build, est._estimates = None, None
    sim._track = None
    with open(target, "wb") as fh:
        pickle.dump((sim, est), fh, protocol=pickle.HIGHEST_PROTOCOL)
    return target.name


def _score_one(job) -> dict:
    path, overrides = job
    with open(path, "rb") as fh:
        sim, est = pickle.load(fh)
    cfg = dataclasses.replace(load_detector_config(), **overrides)
    run = PipelineRun(sim, est, detect(sim, est, cfg))
    scores = score_run(run)
    if sim.scenario.varying_speed:
        scores["braking"] = braking_scores_of_run(run, scores["scored_from_m"])
    return scores


def _overrides(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        out[key] = ast.literal_eval(value)
    return out


def summary(m: dict) -> dict:
    """The issue's targets of one aggregate."""
    conf = m["window_confusion"]["counts"]
    return {"found": f"{m['detected_ge_min']}/{m['patches_ge_min']}",
            "found_rate": m["detection_rate"], "start_med": m["start_error_abs_m"]["median"],
            "start_true_med": m["detector_start_error_abs_m"]["median"],
            "position_err_med": m["position_error_abs_m"]["median"],
            "fa_km_all": m["false_alarms_per_km"], "fa_all": m["false_alarms"],
            "fa_km_clean": m["false_alarms_per_km_clean_runs"],
            "low_vs_vlow": m["condition_accuracy"],
            "normal_not_low": m["normal_running_not_low"],
            "normal_share": m["normal_fraction"], "unknown": m["unknown_fraction"],
            "conf_low_vlow": [row[2:4] for row in conf[2:4]],
            "braking": None if m.get("braking") is None else {
                k: m["braking"][k] for k in ("found", "braked_patches", "start_error_median_m",
                                             "start_error_p90_m", "condition_right",
                                             "false_alarms_braking", "braked_dry_wet_km")}}


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="verb", required=True)
    c = sub.add_parser("cache")
    c.add_argument("dir")
    c.add_argument("scenarios", nargs="+")
    c.add_argument("--seeds", type=int, default=1)
    c.add_argument("--workers", type=int, default=2)
    c.add_argument("--track-source", default="database", choices=SOURCES,
                   help="where the estimator and detector read the track (on_board: "
                        "evaluate --no-track-database)")
    c.add_argument("--known", type=_known_groups, default=(),
                   help="an oracle: hand the estimator and detector these truths, "
                        f"comma-separated ({', '.join(KNOWABLE)})")
    s = sub.add_parser("score")
    s.add_argument("dir", nargs="+")
    s.add_argument("--set", nargs="*", default=[])
    s.add_argument("--workers", type=int, default=2)
    s.add_argument("--json", default=None)
    s.add_argument("--only", default=None, help="globs of cached runs, comma-separated")
    a = p.parse_args(argv)
    if a.verb == "cache":
        Path(a.dir).mkdir(parents=True, exist_ok=True)
        jobs = [(str(Path(f).resolve()), k, a.dir, a.track_source, a.known)
                for f in a.scenarios
                for k in range(a.seeds)]
        with ProcessPoolExecutor(a.workers) as pool:
            for i, name in enumerate(pool.map(_cache_one, jobs), 1):
                print(f"[{i}/{len(jobs)}] {name}", file=sys.stderr, flush=True)
        return 0
    ov = _overrides(a.set)
    globs = (a.only or "*.pkl").split(",")
    files = sorted({f for d in a.dir for g in globs for f in Path(d).glob(g)})
    with ProcessPoolExecutor(a.workers) as pool:
        runs = list(pool.map(_score_one, [(str(f), ov) for f in files]))
    m = aggregate(runs)
    m["braking"] = aggregate_braking(runs)
    out = summary(m)
    print(json.dumps({"set": ov, "runs": len(runs), **out}))
    if a.json:
        Path(a.json).write_text(json.dumps({"set": ov, "metrics": m}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
