"""Fault injection: hostile input in five families (docs/reliability.md "Hostile input").

1. configuration and scenario files (every loader, every hostile content or file kind);
2. command-line options;
3. bags: damaged (flipped bits, zeroed blocks, truncated) and crafted (hostile paths);
4. live sensor faults through the estimator stage (NaN/inf bursts, huge and backward stamps,
   all sensors stopping, a NaN gyro stream);
5. crashes: SIGINT/SIGTERM/SIGKILL of a run (tests/test_hostile_signals.py, subprocesses).

Each case is bounded in time (a hang fails it), must not end in a traceback, must not write
outside its output directory, and a refused input is named in one line of at most 300
characters. Most cases run in this process through the loaders or the CLI's ``main()``.
"""

from __future__ import annotations

import contextlib
import math
import os
import random
import shutil
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml

from rail_adhesion.cli.main import main
from rail_adhesion.config import ConfigError, default_config_dir
from rail_adhesion.detection.settings import load_detector_config
from rail_adhesion.estimation.faults import load_fault_config
from rail_adhesion.estimation.settings import load_estimator_config
from rail_adhesion.io.bag import BagError, BagReader, BagWriter, extract_scenario, resolve_bag
from rail_adhesion.physics.vehicle import load_sensor_noise, load_vehicle
from rail_adhesion.scenario.loader import load_scenario

CONFIG = default_config_dir()
REPO = Path(__file__).resolve().parents[1]
SOURCE_BAG = REPO / "bags" / "dry_curve"
CASE_LIMIT_S = 30  # any case taking longer counts as a hang
MAX_LINE = 300


class Hang(Exception):
    """A case that did not end within its time bound."""


@contextlib.contextmanager
def bounded(seconds: float = CASE_LIMIT_S):
    """Fail (raise Hang) if the body runs longer than ``seconds``."""
    def on_alarm(signum, frame):
        raise Hang(f"no result within {seconds} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def assert_one_line(text: str, limit: int = MAX_LINE) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text[:2000]
    assert len(lines[0]) <= limit, lines[0][:400]
    assert "Traceback" not in text
    return lines[0]


def assert_refusal(exc: BaseException) -> str:
    """A loader's error: one line, what the CLI prints of it at most 300 characters, and the
    error itself bounded (a value from the file is quoted cut, never whole)."""
    from rail_adhesion.cli.common import one_line

    assert_one_line(f"rail-adhesion run: {one_line(exc)}")
    return assert_one_line(str(exc), limit=1200)


def cli(capsys, *argv: str) -> tuple[int, str, str]:
    """``rail-adhesion ARGV`` in this process: (exit code, stdout, stderr)."""
    with bounded():
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse's own usage errors
            code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def files_below(directory: Path) -> set[Path]:
    return {p for p in directory.rglob("*")}


# =============================================================================================
# Family 1: files. Every loader × every hostile content or file kind.

def _bomb(levels: int) -> bytes:
    lines = ['l0: &l0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for k in range(1, levels):
        lines.append(f"l{k}: &l{k} [" + ",".join([f"*l{k - 1}"] * 9) + "]")
    return ("\n".join(lines) + "\n").encode()


HOSTILE_TEXTS: dict[str, bytes] = {
    "empty": b"",
    "comment_only": b"# nothing here\n",
    "scalar_top": b"42\n",
    "list_top": b"- 1\n- 2\n",
    "duplicate_keys": b"a: 1\na: 2\n",
    "tab_indent": b"a:\n\tb: 1\n",
    "unclosed_flow": b"a: [1, 2\n",
    "bad_tag_python": b"a: !!python/object/apply:os.system ['true']\n",
    "binary_tag": b"a: !!binary AAAA\n",
    "bomb_small": _bomb(4),
    "bomb_big": _bomb(9),
    "merge_bomb": _bomb(3) + b"m: &m {<<: {x: *l2}}\nn: [*m, *m, *m, *m, *m, *m, *m]\n",
    "recursive_alias": b"a: &a [*a]\n",
    "deep_flow_list": b"[" * 10000 + b"]" * 10000 + b"\n",
    "deep_flow_map": b"{a: " * 5000 + b"1" + b"}" * 5000 + b"\n",
    "deep_block": "".join(f"{' ' * k}k{k}:\n" for k in range(200)).encode() + b" " * 200 + b"1\n",
    "utf16_le_bom": "name: x\nspeed_mps: 10\n".encode("utf-16"),
    "utf16_be_bom": b"\xfe\xff" + "name: x\n".encode("utf-16-be"),
    "utf16_no_bom": "name: x\n".encode("utf-16-le"),
    "utf32": "name: x\n".encode("utf-32"),
    "latin1": "name: caf\xe9\n".encode("latin-1"),
    "random_binary": random.Random(7).randbytes(4096),
    "nul_inside": b"name: a\x00b\n",
    "control_chars": b"name: a\x07\x1bb\n",
    "int_350_digits": b"speed_mps: 1" + b"0" * 350 + b"\n",
    "int_5000_digits": b"speed_mps: 1" + b"0" * 5000 + b"\n",
    "float_overflow": b"speed_mps: 1e400\n",
    "nan_value": b"speed_mps: .nan\n",
    "huge_key": b"k" * 1_000_000 + b": 1\n",
    "huge_name": b"name: " + b"n" * 5_000_000 + b"\n",
    "huge_list": b"a: [" + b"1," * 300_000 + b"1]\n",
}
SPECIAL_FILES = ("fifo", "directory", "char_device", "missing", "symlink_to_fifo", "oversize",
                 "symlink_loop")


def hostile_file(tmp_path: Path, kind: str, name: str = "input.yaml") -> Path:
    """A file of the given hostile kind (content or special file) under ``tmp_path``."""
    path = tmp_path / name
    if kind in HOSTILE_TEXTS:
        path.write_bytes(HOSTILE_TEXTS[kind])
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "directory":
        path.mkdir()
    elif kind == "char_device":
        path.symlink_to("/dev/zero")
    elif kind == "symlink_to_fifo":
        os.mkfifo(tmp_path / "a_fifo")
        path.symlink_to(tmp_path / "a_fifo")
    elif kind == "oversize":
        with open(path, "wb") as f:
            f.write(b"# " + b"x" * (1024 * 1024 + 100) + b"\n")
    elif kind == "symlink_loop":
        path.symlink_to(path)
    # "missing": nothing there
    return path


LOADERS = {
    "scenario": load_scenario,
    "vehicle": load_vehicle,
    "sensor_noise": load_sensor_noise,
    "estimator": load_estimator_config,
    "detector": load_detector_config,
    "faults": load_fault_config,
}
FILE_KINDS = [*HOSTILE_TEXTS, *SPECIAL_FILES]


@pytest.mark.parametrize("kind", FILE_KINDS)
@pytest.mark.parametrize("loader", sorted(LOADERS))
def test_hostile_config_file_is_refused_in_one_line(tmp_path, loader, kind):
    path = hostile_file(tmp_path, kind)
    with bounded(), pytest.raises(ConfigError) as info:
        LOADERS[loader](path)
    assert_refusal(info.value)
    assert path.name in str(info.value)  # the file is named


@pytest.mark.parametrize("kind", FILE_KINDS)
def test_hostile_bag_metadata_is_refused_in_one_line(tmp_path, kind):
    bag = tmp_path / "bag"
    bag.mkdir()
    shutil.copy(SOURCE_BAG / "dry_curve_0.mcap", bag / "dry_curve_0.mcap")
    hostile_file(bag, kind, "metadata.yaml")
    with bounded():
        try:
            got = resolve_bag(bag)
        except BagError as exc:
            assert_one_line(str(exc))
            return
    # only a missing metadata.yaml leaves the lone MCAP file as the bag
    assert kind == "missing" and got == bag / "dry_curve_0.mcap"


def _scenario_text(**changes) -> str:
    raw = yaml.safe_load((CONFIG / "scenarios" / "straight_dry.yaml").read_text())
    for dotted, value in changes.items():
        keys = dotted.split("__")
        node = raw
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        node[int(keys[-1]) if isinstance(node, list) else keys[-1]] = value
    return yaml.safe_dump(raw)


HOSTILE_VALUES = {
    "speed_nan": {"speed_mps": float("nan")},
    "speed_inf": {"speed_mps": float("inf")},
    "speed_negative": {"speed_mps": -1.0},
    "speed_zero": {"speed_mps": 0},
    "speed_string": {"speed_mps": "fast"},
    "speed_bool": {"speed_mps": True},
    "speed_list": {"speed_mps": [1, 2]},
    "speed_130": {"speed_mps": 130.0},
    "speed_400": {"speed_mps": 400.0},
    "speed_tiny": {"speed_mps": 1e-9},
    "speed_big_int": {"speed_mps": 10**350},
    "seed_negative": {"seed": -1},
    "seed_huge": {"seed": 10**30},
    "seed_float": {"seed": 1.5},
    "name_huge": {"name": "n" * 1_000_000},
    "name_bad_chars": {"name": "a b/../c"},
    "name_newline": {"name": "a\nb"},
    "name_int": {"name": 5},
    "route_1cm": {"track__sections": [{"kind": "straight", "length_m": 0.01}]},
    "route_1e9m": {"track__sections": [{"kind": "straight", "length_m": 1e9}]},
    "route_nan": {"track__sections": [{"kind": "straight", "length_m": float("nan")}]},
    "route_empty": {"track__sections": []},
    "route_not_list": {"track__sections": "straight"},
    "rate_zero": {"sensors__rate_hz": 0},
    "rate_huge": {"sensors__rate_hz": 1e9},
    "noise_scale_inf": {"sensors__noise_scale": float("inf")},
    "vehicle_device": {"vehicle": "/dev/zero"},
    "vehicle_missing": {"vehicle": "/nonexistent/vehicle.yaml"},
    "vehicle_directory": {"vehicle": "/tmp"},
    "noise_file_device": {"sensors__noise_file": "/dev/urandom"},
    "unknown_key": {"surprise": 1},
}


@pytest.mark.parametrize("case", sorted(HOSTILE_VALUES))
def test_hostile_scenario_value_exit_2_one_line(tmp_path, capsys, case):
    path = tmp_path / "scenario.yaml"
    path.write_text(_scenario_text(**HOSTILE_VALUES[case]))
    out = tmp_path / "out"
    before = files_below(tmp_path)
    code, _, err = cli(capsys, "run", path, "--out", out, "--engine", "offline")
    assert code == 2, err[-600:]
    assert_one_line(err)
    assert files_below(tmp_path) - before <= {out}  # nothing written (--out may exist)


# =============================================================================================
# Family 2: command-line options.

def _bag_options():
    bag = str(SOURCE_BAG)
    sensors = ["/train/position", "/wheelset/imu", "/bogie/imu", "/suspension/deflection"]
    return {
        "rate_nan": ["replay", bag, "--rate", "nan"],
        "rate_inf": ["replay", bag, "--rate", "inf"],
        "rate_negative": ["replay", bag, "--rate", "-1"],
        "rate_huge": ["replay", bag, "--rate", "1e12"],
        "rate_text": ["replay", bag, "--rate", "fast"],
        "offset_nan": ["replay", bag, "--start-offset-s", "nan"],
        "offset_inf": ["replay", bag, "--start-offset-s", "inf"],
        "offset_negative": ["replay", bag, "--start-offset-s", "-3"],
        "offset_beyond_bag": ["replay", bag, "--start-offset-s", "1e6"],
        "topic_unknown": ["replay", bag, "--topics", "/unknown"],
        "topic_huge": ["replay", bag, "--topics", "/" + "x" * 100_000],
        "topic_one_sensor": ["replay", bag, "--topics", "/wheelset/imu"],
        "topic_no_position": ["replay", bag, "--topics", *sensors[1:]],
        "topic_estimate": ["replay", bag, "--topics", *sensors, "/adhesion/state"],
        "bag_missing": ["replay", "/nonexistent/bag"],
        "bag_device": ["replay", "/dev/null"],
        "bag_is_config": ["replay", str(CONFIG / "vehicle.yaml")],
        "scenario_missing": ["replay", bag, "--scenario", "/nonexistent.yaml"],
        "scenario_fifo_dir": ["replay", bag, "--scenario", "/tmp"],
    }


CLI_CASES = {
    **{f"replay_{k}": v for k, v in _bag_options().items()},
    "run_out_sys": ["run", "--out", "/sys/rail_adhesion_out", "--engine", "offline"],
    "run_out_proc": ["run", "--out", "/proc/rail_adhesion_out", "--engine", "offline"],
    "run_out_dev_null": ["run", "--out", "/dev/null", "--engine", "offline"],
    "run_scenario_missing": ["run", "/nonexistent.yaml", "--engine", "offline"],
    "run_scenario_dev_zero": ["run", "/dev/zero", "--engine", "offline"],
    "run_processes_offline": ["run", "--engine", "offline", "--processes"],
    "evaluate_scheduler_refused": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                                   "--scheduler", "tcp://127.0.0.1:1"],
    "evaluate_scheduler_no_port": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                                   "--scheduler", "tcp://127.0.0.1"],
    "evaluate_scheduler_bad_port": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                                    "--scheduler", "tcp://127.0.0.1:99999"],
    "evaluate_scheduler_text": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                                "--scheduler", "nowhere"],
    "evaluate_seeds_zero": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                            "--seeds", "0"],
    "evaluate_workers_zero": ["evaluate", str(CONFIG / "scenarios" / "straight_dry.yaml"),
                              "--workers", "0"],
    "evaluate_missing": ["evaluate", "/nonexistent.yaml"],
    "curves_load_nan": ["curves", "--load-n", "nan"],
    "curves_load_inf": ["curves", "--load-n", "inf"],
    "curves_speed_nan": ["curves", "--speed-mps", "nan"],
    "curves_speed_negative": ["curves", "--speed-mps", "-4"],
    "curves_poisson_nan": ["curves", "--poisson", "nan"],
    "curves_shear_inf": ["curves", "--shear-modulus-pa", "inf"],
    "curves_semi_axes_nan": ["curves", "--semi-axes-mm", "nan", "5"],
    "curves_creepages_nan": ["curves", "--creepages", "nan,1e-3"],
    "curves_creepages_text": ["curves", "--creepages", "a,b"],
    "curves_condition_unknown": ["curves", "--condition", "x" * 10_000],
    "curves_vehicle_fifo": ["curves", "--vehicle", "/dev/zero"],
    "report_missing": ["report", "/nonexistent/bag"],
    "report_device": ["report", "/dev/null"],
    "reindex_missing": ["reindex", "/nonexistent/bag", "--out", "{out}"],
    "reindex_device": ["reindex", "/dev/null", "--out", "{out}"],
    "reindex_config_file": ["reindex", str(CONFIG / "vehicle.yaml"), "--out", "{out}"],
}
_HAS_OUT = ("replay", "run", "evaluate", "curves")


@pytest.mark.parametrize("case", sorted(CLI_CASES))
def test_hostile_option_exit_2_one_line(tmp_path, capsys, case):
    argv = [a.replace("{out}", str(tmp_path / "out")) for a in CLI_CASES[case]]
    if argv[0] in _HAS_OUT and "--out" not in argv:
        argv += ["--out", str(tmp_path / "out")]
    code, _, err = cli(capsys, *argv)
    assert code == 2, err[-600:]
    if "usage:" not in err:  # argparse's own message is its usage plus one line
        assert_one_line(err)
    else:
        assert "Traceback" not in err


# =============================================================================================
# Family 3: bags, damaged and crafted.

@pytest.fixture(scope="module")
def small_bag(tmp_path_factory) -> Path:
    """The first 1.5 s of a recorded run (every topic, its stored scenario), in small chunks,
    so that damage hits a chunk among many and a case reads the whole bag quickly."""
    from rail_adhesion.io.bag import read_run_info

    src = BagReader(SOURCE_BAG)
    out = tmp_path_factory.mktemp("bags") / "small"
    first = None
    with BagWriter(out, chunk_size=16 * 1024) as writer:
        writer.add_run_info(read_run_info(SOURCE_BAG))
        for topic, t_ns, data in src.raw():
            first = t_ns if first is None else first
            if t_ns - first > 1.5e9:
                break
            writer.write(topic, t_ns, data)
    return out


def _messages(bag: Path) -> tuple[list, list[str]]:
    reader = BagReader(bag)
    reader.on_skip = None
    return list(reader.raw()), reader.skipped


def _damaged_copy(small_bag: Path, tmp_path: Path, damage) -> Path:
    bag = tmp_path / "bag"
    shutil.copytree(small_bag, bag)
    mcap = bag / "small_0.mcap"
    data = bytearray(mcap.read_bytes())
    mcap.write_bytes(bytes(damage(data)))
    return bag


def _flip(seed):
    def damage(data):
        rnd = random.Random(seed)
        pos = rnd.randrange(8, len(data) - 8)
        data[pos] ^= 1 << rnd.randrange(8)
        return data
    return damage


def _zero_block(fraction):
    def damage(data):
        pos = int(8 + fraction * (len(data) - 1100))
        data[pos:pos + 1024] = bytes(1024)
        return data
    return damage


def _truncate(fraction):
    return lambda data: data[:int(fraction * len(data))]


DAMAGE = {**{f"flip_{k}": _flip(k) for k in range(60)},
          **{f"zero_1kb_at_{k}": _zero_block(k / 20) for k in range(20)},
          **{f"truncate_{k}": _truncate(k / 20) for k in range(20)}}


@pytest.mark.parametrize("case", sorted(DAMAGE))
def test_damaged_bag_refused_or_read_with_what_was_skipped(small_bag, tmp_path, case):
    good, _ = _messages(small_bag)
    bag = _damaged_copy(small_bag, tmp_path, DAMAGE[case])
    with bounded():
        try:
            got, skipped = _messages(bag)
        except BagError as exc:
            assert_one_line(str(exc))
            return
    for line in skipped:
        assert len(line) <= MAX_LINE and "\n" not in line
    if not skipped:  # nothing reported skipped: then nothing may differ
        assert got == good
    else:  # what was read is good messages only (a damaged chunk never half-read)
        good_set = set(good)
        assert all(m in good_set for m in got) and len(got) < len(good)


@pytest.mark.parametrize("case", sorted(DAMAGE)[::4])
def test_reindex_of_a_damaged_bag_says_what_it_recovered(small_bag, tmp_path, capsys, case):
    bag = _damaged_copy(small_bag, tmp_path, DAMAGE[case])
    out = tmp_path / "recovered"
    before = files_below(tmp_path)
    code, stdout, err = cli(capsys, "reindex", bag, "--out", out)
    assert "Traceback" not in err
    if code == 2:
        assert_one_line(err)
        return
    assert code == 0, err
    assert "recovered" in stdout
    assert files_below(tmp_path) - before <= files_below(out) | {out}
    BagReader(out)  # a complete bag


def _metadata(files) -> str:
    return yaml.safe_dump({"rosbag2_bagfile_information": {"relative_file_paths": files}})


CRAFTED_METADATA = {
    "path_parent": ["../outside/x.mcap"],
    "path_absolute": ["/etc/passwd"],
    "path_absolute_mcap": [str(SOURCE_BAG / "dry_curve_0.mcap")],
    "path_int": [5],
    "path_null": [None],
    "paths_null": None,
    "paths_empty": [],
    "paths_string": "x.mcap",
    "paths_mapping": {"a": 1},
    "path_nul": ["a\x00b.mcap"],
    "path_nested_parent": ["sub/../../x.mcap"],
    "path_symlink_out": ["link.mcap"],
    "path_missing": ["nothing.mcap"],
}


@pytest.mark.parametrize("case", sorted(CRAFTED_METADATA))
@pytest.mark.parametrize("verb", ["replay", "reindex", "report"])
def test_crafted_metadata_is_confined_to_the_bag(tmp_path, capsys, case, verb):
    bag = tmp_path / "bag"
    bag.mkdir()
    outside = tmp_path / "outside"
    outside.mkdir()
    shutil.copy(SOURCE_BAG / "dry_curve_0.mcap", outside / "x.mcap")
    (bag / "link.mcap").symlink_to(outside / "x.mcap")
    (bag / "metadata.yaml").write_text(_metadata(CRAFTED_METADATA[case]))
    argv = [verb, bag] + (["--out", tmp_path / "out"] if verb != "report" else [])
    code, _, err = cli(capsys, *argv)
    assert code == 2, err[-600:]
    line = assert_one_line(err)
    assert "metadata.yaml" in line or "relative_file_paths" in line or "bag" in line


STORED_FILES = {
    "name_parent": {"file:../../../../escaped.txt": "x"},
    "name_absolute": {"file:{tmp}/escaped.txt": "x"},
    "name_subdir": {"file:sub/escaped.txt": "x"},
    "name_dot": {"file:.": "x"},
    "name_dotdot": {"file:..": "x"},
    "name_empty": {"file:": "x"},
    "name_hidden": {"file:.bashrc": "x"},
    "vehicle_absolute": {"vehicle": "{tmp}/outside_vehicle.yaml"},
    "vehicle_parent": {"vehicle": "../outside_vehicle.yaml"},
    "vehicle_not_stored": {"vehicle": "other.yaml"},
    "vehicle_int": {"vehicle": 7},
    "noise_absolute": {"noise_file": "{tmp}/outside_vehicle.yaml"},
    "noise_parent": {"noise_file": "../../outside_vehicle.yaml"},
    "noise_device": {"noise_file": "/dev/zero"},
}


def _crafted_run_info(small_bag: Path, tmp_path: Path, change: dict) -> dict:
    from rail_adhesion.io.bag import read_run_info

    info = read_run_info(small_bag)
    scenario = yaml.safe_load(info["file:scenario.yaml"])
    for key, value in change.items():
        value = value.replace("{tmp}", str(tmp_path)) if isinstance(value, str) else value
        if key == "vehicle":
            scenario["vehicle"] = value
        elif key == "noise_file":
            scenario.setdefault("sensors", {})["noise_file"] = value
        else:
            info[key.replace("{tmp}", str(tmp_path))] = value
    info["file:scenario.yaml"] = yaml.safe_dump(scenario)
    return info


@pytest.mark.parametrize("case", sorted(STORED_FILES))
def test_crafted_stored_scenario_writes_and_reads_nothing_outside(small_bag, tmp_path, capsys,
                                                                  case):
    work = tmp_path / "work"
    work.mkdir()
    (tmp_path / "outside_vehicle.yaml").write_text((CONFIG / "vehicle.yaml").read_text())
    bag = work / "crafted"
    info = _crafted_run_info(small_bag, tmp_path, STORED_FILES[case])
    with BagWriter(bag) as writer:
        writer.add_run_info(info)
        for topic, t_ns, data in BagReader(small_bag).raw():
            writer.write(topic, t_ns, data)
    before = files_below(tmp_path)
    extract_to = work / "extract"
    with bounded(), pytest.raises(BagError) as exc:
        extract_scenario(bag, extract_to)
    assert_one_line(str(exc.value))
    code, _, err = cli(capsys, "replay", bag, "--out", work / "out")
    assert code == 2, err[-600:]
    assert_one_line(err)
    assert not any("escaped" in p.name for p in files_below(tmp_path))
    assert files_below(tmp_path) - before <= {extract_to, work / "out"}


# =============================================================================================
# Family 4: live sensor faults. The estimator stage (the code both engines run) fed hostile
# streams: no exception, no non-finite number out, bounded time; then a few through the ROS
# graph (replay of a hostile bag), which must end.

@pytest.fixture(scope="module")
def clean_groups():
    from rail_adhesion.pipeline import engine
    from rail_adhesion.scenario.loader import scenario_from_dict

    scenario = scenario_from_dict({
        "name": "hostile", "speed_mps": 20.0, "seed": 3,
        "track": {"sections": [{"kind": "straight", "length_m": 30},
                               {"kind": "transition", "length_m": 20},
                               {"kind": "curve", "length_m": 40, "radius_m": 500,
                                "cant_mm": 60, "direction": "left"}]},
        "sensors": {"rate_hz": 200}}, ".")
    run = engine.simulate(scenario)
    return scenario, [list(g) for g in engine.sensor_messages(run)]


NAN, INF = math.nan, math.inf
BIG_NS = 2**62


def _burst(value, kinds, start, length, field="a"):
    def fault(k, m):
        if m.kind in kinds and start <= k < start + length:
            return m._replace(**{field: value})
        return m
    return fault


def _shift(offset_ns, start):
    return lambda k, m: m._replace(t_ns=m.t_ns + offset_ns) if k >= start else m


STREAM_FAULTS = {
    **{f"nan_burst_kind{kind}_{field}": _burst(NAN, {kind}, 100, 50, field)
       for kind in range(4) for field in ("a", "b")},
    **{f"inf_burst_kind{kind}_{field}": _burst(INF, {kind}, 100, 50, field)
       for kind in range(4) for field in ("a", "b")},
    **{f"neg_inf_burst_kind{kind}": _burst(-INF, {kind}, 60, 400) for kind in range(4)},
    **{f"huge_kind{kind}": _burst(1e300, {kind}, 80, 30) for kind in range(4)},
    "nan_gyro_stream": _burst(NAN, {1}, 0, 10**9),
    "nan_everything": _burst(NAN, {0, 1, 2, 3}, 0, 10**9),
    "nan_every_b": _burst(NAN, {0, 1, 2, 3}, 0, 10**9, "b"),
    "speed_zero": _burst(0.0, {0}, 50, 200, "b"),
    "speed_negative": _burst(-30.0, {0}, 50, 200, "b"),
    "speed_huge": _burst(1e6, {0}, 50, 200, "b"),
    "chainage_beyond_track": _burst(1e7, {0}, 50, 200),
    "chainage_negative": _burst(-1e5, {0}, 50, 200),
    "stamp_far_future": _shift(BIG_NS, 150),
    "stamp_jump_back": _shift(-10**9, 150),
    "stamp_jump_back_far": _shift(-BIG_NS, 150),
    "stamp_jump_ahead_1h": _shift(3600 * 10**9, 150),
    "stamp_negative": _shift(-10**12, 0),
}


def _drop(kind_set, start):
    return lambda k, group: [m for m in group if not (m.kind in kind_set and k >= start)]


GROUP_FAULTS = {
    "all_sensors_stop": lambda k, group: group if k < 120 else [],
    "position_stops": _drop({0}, 100),
    "imus_stop": _drop({1, 2}, 100),
    "only_position": _drop({1, 2, 3}, 0),
    "no_position": _drop({0}, 0),
    "reversed_order": lambda k, group: group[::-1],
    "duplicated": lambda k, group: group + group,
    "every_other_stamp": lambda k, group: group if k % 2 else [],
}


def _assert_finite_estimate(e) -> None:
    for name in ("chainage_m", "lateral_force_n", "yaw_moment_nm", "creepage_lateral",
                 "creepage_longitudinal_left"):
        assert math.isfinite(getattr(e, name)), name
    assert np.isfinite(e.force_covariance).all()


@pytest.mark.parametrize("case", sorted(STREAM_FAULTS) + sorted(GROUP_FAULTS))
def test_hostile_sensor_stream_gives_only_finite_estimates(clean_groups, case):
    from rail_adhesion.pipeline.stages import EstimatorStage

    scenario, groups = clean_groups
    stage = EstimatorStage(scenario.vehicle, scenario.track, None, scenario.sensors.rate_hz)
    out = 0
    with bounded():
        for k, group in enumerate(groups):
            if case in STREAM_FAULTS:
                group = [STREAM_FAULTS[case](k, m) for m in group]
            else:
                group = GROUP_FAULTS[case](k, group)
            if not group:
                continue
            e = stage.feed_group(group)
            if e is not None:
                _assert_finite_estimate(e)
                out += 1
    assert out <= len(groups) * 2


def _rewrite(msg, topic: str, t_ns: int, change):
    """``msg`` (deserialised) changed by ``change(topic, t_s, msg)``; None drops it."""
    return change(topic, t_ns * 1e-9, msg)


def _hostile_bag(small_bag: Path, out: Path, change, shift=lambda t_ns: t_ns) -> Path:
    """A copy of ``small_bag`` with each message passed through ``change`` and its stamp
    (header and log time) through ``shift``."""
    from rclpy.serialization import serialize_message

    from rail_adhesion.io import messages as rm
    from rail_adhesion.io.bag import read_run_info

    reader = BagReader(small_bag)
    with BagWriter(out) as writer:
        writer.add_run_info(read_run_info(small_bag))
        rows = []
        for topic, t_ns, msg in reader.messages():
            msg = change(topic, t_ns * 1e-9, msg)
            if msg is None:
                continue
            new_ns = shift(t_ns)
            if hasattr(msg, "header"):
                msg.header.stamp = rm.stamp(new_ns)
            rows.append((new_ns, topic, serialize_message(msg)))
        for new_ns, topic, data in sorted(rows, key=lambda r: r[0]):
            writer.write(topic, new_ns, data)
    return out


def _nan_gyro(topic, t_s, msg):
    if topic == "/wheelset/imu":
        msg.angular_velocity.z = math.nan
    return msg


def _burst_readings(value, t0, t1):
    def change(topic, t_s, msg):
        if t0 <= t_s - _T0_S < t1:
            if topic.endswith("/imu"):
                msg.angular_velocity.z = value
                msg.linear_acceleration.y = value
            elif topic == "/train/position":
                msg.speed_mps = value
        return msg
    return change


def _cut(t0, t1=math.inf, topics=("/train/position", "/wheelset/imu", "/bogie/imu",
                                   "/suspension/deflection")):
    return lambda topic, t_s, msg: None if topic in topics and t0 <= t_s - _T0_S < t1 else msg


_T0_S = 0.0  # the source bag's first stamp (set by the fixture below)


def _after(t_s, offset_ns):
    return lambda t_ns: t_ns + offset_ns if t_ns * 1e-9 - _T0_S >= t_s else t_ns


LIVE_BAGS = {
    "nan_gyro_stream": (_nan_gyro, None),
    "nan_burst": (_burst_readings(math.nan, 0.4, 0.9), None),
    "inf_burst": (_burst_readings(math.inf, 0.4, 0.9), None),
    "all_sensors_stop": (_cut(0.5), None),
    "sensor_gap_0p6s": (_cut(0.4, 1.0), None),
    "stamps_far_future": (lambda topic, t_s, msg: msg, lambda: _after(0.7, 2**62)),
    "stamps_jump_back": (lambda topic, t_s, msg: msg, lambda: _after(0.7, -500_000_000)),
    "stamps_jump_ahead_1h": (lambda topic, t_s, msg: msg, lambda: _after(0.7, 3600 * 10**9)),
}


@pytest.fixture(scope="module")
def first_stamp(small_bag):
    global _T0_S
    _T0_S = next(BagReader(small_bag).raw())[1] * 1e-9
    return _T0_S


@pytest.mark.ros
@pytest.mark.parametrize("case", sorted(LIVE_BAGS))
def test_replay_of_a_hostile_stream_ends_with_finite_estimates(small_bag, first_stamp, tmp_path,
                                                               capsys, case):
    change, shift = LIVE_BAGS[case]
    bag = _hostile_bag(small_bag, tmp_path / "hostile", change,
                       shift() if shift else (lambda t: t))
    out = tmp_path / "out"
    with bounded(120):
        code = main(["replay", str(bag), "--out", str(out)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code == 0, err[-2000:]
    reader = BagReader(out)
    for _, _, msg in reader.messages(["/adhesion/creep_forces"]):
        assert math.isfinite(msg.lateral_force_n) and math.isfinite(msg.yaw_moment_nm)
        assert np.isfinite(np.asarray(msg.covariance)).all()
