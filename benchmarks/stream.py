"""Benchmarks of the streamed offline engine (docs/performance.md, "Streaming offline engine"):
the whole ``run --engine offline`` command, the engine alone with a profile of its stages,
peak RSS on a route and on one ten times as long, ``evaluate``'s peak RSS on a route and on one
five times as long, the offline replay, a fleet batch on one and two workers. Sections of
:mod:`benchmarks.run` (each in a fresh interpreter)."""

from __future__ import annotations

import cProfile
import os
import pstats
import shutil
import subprocess
import sys
import time
from pathlib import Path

from benchmarks.scenarios import route_scenario

ROOT = Path(__file__).resolve().parent.parent
CLI = ROOT / "bin" / "rail-adhesion"

#: what the profile groups the engine's time by: (label, function's file suffix, its name)
STAGES = (
    ("simulator", "sim/dynamics.py", "take"),
    ("sensors", "sim/sensors.py", "measure"),
    ("estimator", "pipeline/stream.py", "_estimate_part"),
    ("detector", "detection/detector.py", "add"),
    ("recording", "pipeline/stream.py", "_write_part"),
    ("summary tally", "pipeline/stream.py", "add_errors"),
)


def _timed(argv: list[str], label: str, output: str = "stdout") -> dict:
    """One command in a process of its own: wall time, peak RSS [MB], CPU time; ``output``
    (its stdout or stderr) is kept for the error of a failed run."""
    t0 = time.perf_counter()
    pipes = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, output: subprocess.PIPE}
    proc = subprocess.Popen(argv, **pipes)
    _pid, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        stream = getattr(proc, output)
        text = stream.read().decode(errors="replace") if stream else ""
        raise RuntimeError(f"{label}: status {status}: {text[-300:]}")
    return {"seconds": wall, "peak_rss_mb": usage.ru_maxrss / 1024.0,
            "cpu_seconds": usage.ru_utime + usage.ru_stime}


def _run_command(route: Path, out: Path) -> dict:
    """``rail-adhesion run ROUTE --engine offline --out OUT``: wall time, peak RSS [MB]."""
    return _timed([str(CLI), "run", str(route), "--engine", "offline", "--out", str(out)],
                  f"run {route.name}")


def bench_stream(args, work: Path) -> dict:
    """The whole command on the route, then in this process the engine alone (after a short
    warm-up run that loads the compiled loops), its profile, and the offline replay of the
    engine's bag."""
    from rail_adhesion.pipeline.replay import replay_bag
    from rail_adhesion.pipeline.stream import run_stream
    from rail_adhesion.scenario.loader import load_scenario

    km = 2.0 if args.quick else 12.0
    route = route_scenario(km, 500.0, work / "route.yaml")
    scenario = load_scenario(route)
    sim_s = scenario.duration_s
    command = _run_command(route, work / "bag_command")
    shutil.rmtree(work / "bag_command", ignore_errors=True)
    run_stream(load_scenario(route_scenario(1.0, 500.0, work / "warm.yaml")), None)
    c0, t0 = time.process_time(), time.perf_counter()
    result = run_stream(load_scenario(route), work / "bag_engine")
    engine_s, engine_cpu = time.perf_counter() - t0, time.process_time() - c0
    c0, t0 = time.process_time(), time.perf_counter()
    replay_bag(work / "bag_engine", work / "bag_replayed", load_scenario(route))
    replay_s, replay_cpu = time.perf_counter() - t0, time.process_time() - c0
    profile = _profile(load_scenario(route_scenario(min(km, 4.0), 500.0, work / "prof.yaml")),
                       work)
    return {"route_km": km, "samples": result.samples, "sim_seconds": sim_s,
            "command": command, "command_rtf": sim_s / command["seconds"],
            "engine_seconds": engine_s, "engine_cpu_seconds": engine_cpu,
            "engine_rtf": sim_s / engine_s, "replay_seconds": replay_s,
            "replay_cpu_seconds": replay_cpu, "replay_rtf": sim_s / replay_s,
            "profile": profile}


def _profile(scenario, work: Path) -> dict:
    """Share of the engine's time (cProfile, cumulative) per stage of :data:`STAGES`."""
    from rail_adhesion.pipeline.stream import run_stream

    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.runcall(run_stream, scenario, work / "bag_profile")
    total = time.perf_counter() - t0
    stats = pstats.Stats(prof).stats
    shares = {}
    for label, suffix, name in STAGES:
        cum = sum(v[3] for (path, _line, fn), v in stats.items()
                  if fn == name and path.endswith(suffix))
        shares[label] = cum / total
    shares["other"] = max(0.0, 1.0 - sum(shares.values()))
    shutil.rmtree(work / "bag_profile", ignore_errors=True)
    return {"route_km": scenario.track.length_m / 1000.0, "seconds_profiled": total,
            "shares": shares}


def bench_stream_rss(args, work: Path) -> dict:
    """Peak RSS and wall time of the whole command on a route and on one ten times longer."""
    return _on_routes((2.0, 20.0) if args.quick else (12.0, 120.0), work, _run_command, "bag")


def _run_evaluate(route: Path, out: Path) -> dict:
    """``rail-adhesion evaluate ROUTE --seeds 1 --no-plots --workers 1 --out OUT`` (the run in
    the command's own process): wall time, peak RSS [MB]."""
    return _timed([str(CLI), "evaluate", str(route), "--seeds", "1", "--no-plots", "--workers",
                   "1", "--out", str(out)], f"evaluate {route.name}", output="stderr")


def bench_evaluate_rss(args, work: Path) -> dict:
    """Peak RSS and wall time of ``evaluate`` (one run: simulate, estimate, detect, record
    and score on the streamed engine) on a route and on one five times longer."""
    return _on_routes((2.0, 10.0) if args.quick else (12.0, 60.0), work, _run_evaluate, "eval")


def _on_routes(routes_km: tuple[float, ...], work: Path, run, out_prefix: str) -> dict:
    """``run(route, out)`` on the benchmark route of each length (its output removed after),
    with its real-time factor at the route's 30 m/s."""
    out = {}
    for km in routes_km:
        route = route_scenario(km, 500.0, work / f"route_{km:g}.yaml")
        r = run(route, work / f"{out_prefix}_{km:g}")
        shutil.rmtree(work / f"{out_prefix}_{km:g}", ignore_errors=True)
        r["rtf"] = km * 1000.0 / 30.0 / r["seconds"]
        out[f"{km:g}"] = r
    return {"routes_km": list(routes_km), "runs": out}


def bench_fleet(args, work: Path) -> dict:
    """Offline replay of a batch of bags (one route, several recordings) on one worker (this
    process, as ``--workers 1`` runs) and on two worker processes, alternately, twice each
    (the best of each: the machine is shared): throughput ratio, wall and CPU time (this
    process's and its workers'), the load average before each."""
    import resource

    from rail_adhesion.evaluation.batch import ReplayTask, map_tasks, replay_one
    from rail_adhesion.pipeline.stream import run_stream
    from rail_adhesion.scenario.loader import load_scenario

    n_bags, km = (2, 1.0) if args.quick else (4, 2.0)
    route = route_scenario(km, 500.0, work / "route.yaml")
    bags = []
    for i in range(n_bags):
        bags.append(work / f"unit{i}")
        run_stream(load_scenario(route), bags[-1])
    out: dict = {"1": [], "2": []}
    for rep in range(2):
        for workers in (1, 2):
            target = work / f"w{workers}_{rep}"
            tasks = [ReplayTask(str(b), str(target / b.name)) for b in bags]
            load = os.getloadavg()[0]
            kids0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            c0, t0 = time.process_time(), time.perf_counter()
            results = map_tasks(replay_one, tasks, workers=workers)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            kids1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu += (kids1.ru_utime + kids1.ru_stime) - (kids0.ru_utime + kids0.ru_stime)
            shutil.rmtree(target, ignore_errors=True)
            if any("error" in r for r in results):
                raise RuntimeError(str([r["error"] for r in results if "error" in r]))
            out[str(workers)].append({
                "seconds": wall, "cpu_seconds": cpu, "bags_per_s": n_bags / wall,
                "task_cpu_seconds": [r["cpu_seconds"] for r in results], "load": load})
    best = {w: min(runs, key=lambda r: r["seconds"]) for w, runs in out.items()}
    return {"bags": n_bags, "route_km": km, "runs": best, "all_runs": out,
            "speedup_1_to_2": best["1"]["seconds"] / best["2"]["seconds"],
            "cpu_ratio_2_to_1": best["2"]["cpu_seconds"] / best["1"]["cpu_seconds"]}


def stream_rows(res: dict, fmt) -> list[tuple[str, str, str]]:
    """The table rows of the three sections (those that ran)."""
    rows = []
    st = res.get("stream", {})
    if "command" in st:
        c = st["command"]
        rows.append(("run --engine offline, whole command", f"{fmt(st['command_rtf'])}x",
                     f"{st['route_km']:g} km at 500 Hz, full bag, {fmt(c['seconds'], '.2f')} s "
                     f"wall incl. start-up and summary "
                     f"({fmt(st['sim_seconds'] / c['cpu_seconds'])}x on its CPU time), "
                     f"peak RSS {c['peak_rss_mb']:.0f} MB"))
        rows.append(("  engine alone (warm, in process)", f"{fmt(st['engine_rtf'])}x",
                     f"{fmt(st['engine_seconds'], '.2f')} s wall, "
                     f"{fmt(st['engine_cpu_seconds'], '.2f')} s CPU "
                     f"({fmt(st['sim_seconds'] / st['engine_cpu_seconds'])}x on CPU time)"))
        shares = st["profile"]["shares"]
        rows.append(("  profile (cProfile, cumulative)", "",
                     ", ".join(f"{k} {100 * v:.0f} %" for k, v in shares.items())))
        rows.append(("offline replay of that bag", f"{fmt(st['replay_rtf'])}x",
                     f"{fmt(st['replay_seconds'], '.2f')} s wall, "
                     f"{fmt(st['replay_cpu_seconds'], '.2f')} s CPU "
                     f"({fmt(st['sim_seconds'] / st['replay_cpu_seconds'])}x on CPU time)"))
    rss = res.get("stream_rss", {})
    if "runs" in rss:
        for km in rss["routes_km"]:
            r = rss["runs"][f"{km:g}"]
            rows.append((f"peak RSS, {km:g} km route (whole command)",
                         f"{r['peak_rss_mb']:.0f} MB",
                         f"{fmt(r['seconds'], '.1f')} s, {fmt(r['rtf'])}x real time "
                         f"({fmt(r['cpu_seconds'], '.1f')} s CPU)"))
    ev = res.get("evaluate_rss", {})
    if "runs" in ev:
        for km in ev["routes_km"]:
            r = ev["runs"][f"{km:g}"]
            rows.append((f"peak RSS, evaluate, {km:g} km route (one run)",
                         f"{r['peak_rss_mb']:.0f} MB",
                         f"{fmt(r['seconds'], '.1f')} s, {fmt(r['rtf'])}x real time "
                         f"({fmt(r['cpu_seconds'], '.1f')} s CPU)"))
    fl = res.get("fleet", {})
    if "runs" in fl:
        rows.append(("fleet replay batch, 1 -> 2 workers", f"{fmt(fl['speedup_1_to_2'], '.2f')}x",
                     f"{fl['bags']} bags of {fl['route_km']:g} km, best of 2 each: "
                     f"{fmt(fl['runs']['1']['seconds'], '.1f')} s / "
                     f"{fmt(fl['runs']['2']['seconds'], '.1f')} s wall, "
                     f"{fmt(fl['runs']['1']['cpu_seconds'], '.1f')} s / "
                     f"{fmt(fl['runs']['2']['cpu_seconds'], '.1f')} s CPU, load average "
                     f"{fl['runs']['1']['load']:.1f} / {fl['runs']['2']['load']:.1f}"))
    return rows


if __name__ == "__main__":
    sys.exit("run through benchmarks.run (--only stream stream_rss evaluate_rss fleet)")
