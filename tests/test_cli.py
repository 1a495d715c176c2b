"""The rail-adhesion command as a user runs it: installed console script, exit codes, outputs."""

from __future__ import annotations

import csv
import subprocess

import pytest
from conftest import INSTALL_LIB

CLI = str(INSTALL_LIB / "rail-adhesion")


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)


def test_curves_writes_csv_and_png(tmp_path):
    result = run_cli("curves", "--out", str(tmp_path), "--condition", "dry", "low",
                     "--creepages", "1e-4,1e-3,1e-2", "--load-n", "50000")
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "creep_curves.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["condition", "creepage", "force_n", "force_over_load"]
    assert [(r["condition"], float(r["creepage"])) for r in rows] == [
        ("dry", 1e-4), ("dry", 1e-3), ("dry", 1e-2), ("low", 1e-4), ("low", 1e-3), ("low", 1e-2)]
    for r in rows:
        assert float(r["force_over_load"]) == pytest.approx(float(r["force_n"]) / 50000.0)
    # saturation is bounded by the limiting friction of each condition (Table 2: mu0 0.55, 0.06)
    assert max(float(r["force_over_load"]) for r in rows if r["condition"] == "dry") < 0.55
    assert max(float(r["force_over_load"]) for r in rows if r["condition"] == "low") < 0.06
    assert (tmp_path / "creep_curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_curves_small_creepage_matches_linear_kalker(tmp_path):
    # Independent value: with a_e = b_e = 5 mm, G = 8e10 Pa, nu = 0.25 (C11 = 4.12, table),
    # Q = 50 kN, the Dry slope is Kalker's f11 = G a b C11 = 8.24e6 N (docs/physics.md §10).
    result = run_cli("curves", "--out", str(tmp_path), "--condition", "dry", "--creepages",
                     "1e-6", "--load-n", "50000", "--semi-axes-mm", "5", "5",
                     "--shear-modulus-pa", "8e10", "--poisson", "0.25")
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "creep_curves.csv") as f:
        (row,) = list(csv.DictReader(f))
    assert float(row["force_n"]) == pytest.approx(8.24e6 * 1e-6, rel=2e-3)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["curves", "--condition", "sticky"], "--condition sticky"),
        (["curves", "--load-n", "-5"], "--load-n"),
        (["curves", "--semi-axes-mm", "6", "0.1"], "--semi-axes-mm"),
        (["curves", "--poisson", "0.7"], "--poisson"),
        (["curves", "--creepages", "1e-3,-1"], "--creepages"),
        (["curves", "--vehicle", "/nonexistent/vehicle.yaml"], "vehicle.yaml"),
    ],
)
def test_bad_input_exit_2_one_line(tmp_path, args, needle):
    result = run_cli(*args, "--out", str(tmp_path / "out"))
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr
    assert "Traceback" not in result.stderr


def test_help_lists_every_verb_of_the_contract():
    result = run_cli("--help")
    assert result.returncode == 0
    for verb in ("run", "replay", "report", "evaluate", "curves"):
        assert verb in result.stdout


_START_UP_PROBE = """
import sys
import rail_adhesion.cli.main
import rail_adhesion.estimation.kalman_kernel  # numba
from numba.misc import coverage_support
print(sorted(m for m in ('coverage', 'rail_adhesion.evaluation.batch', 'rail_adhesion.network.runs',
                         'rail_adhesion.reporting.report') if m in sys.modules))
print(coverage_support.coverage_available)
try:
    import coverage  # noqa: F401
    print('later import ok')
except ImportError:
    print('no coverage installed')
"""


def test_start_up_loads_neither_other_verbs_nor_coverage():
    """The command's parser and numba load no verb's own modules and no coverage (which numba
    would import only for a running coverage session); a later ``import coverage`` still
    works where it is installed."""
    import os
    import sys

    env = {k: v for k, v in os.environ.items() if not k.startswith("COV_CORE")}
    result = subprocess.run([sys.executable, "-c", _START_UP_PROBE], capture_output=True,
                            text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    loaded, available, later = result.stdout.strip().splitlines()
    assert loaded == "[]" and available == "False"
    assert later in ("later import ok", "no coverage installed")


_SHORT_RUN = """\
name: short_run
speed_mps: 25.0
track:
  sections:
    - {kind: straight, length_m: 120}
"""


def _summary_without_timings(text: str) -> list[str]:
    """The printed summary less the line that carries the run's speed."""
    return [line for line in text.splitlines() if "real time" not in line]


def test_offline_run_as_console_script_matches_in_process(tmp_path, capsys):
    """``run --engine offline`` ends the console script without the interpreter's teardown:
    its exit code, its printed summary (the pipe flushed) and its bag are those of
    :func:`main` run in process, byte for byte under the same output name."""
    from rail_adhesion.cli.main import main

    scenario = tmp_path / "short.yaml"
    scenario.write_text(_SHORT_RUN)
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    result = run_cli("run", "--engine", "offline", "--out", str(tmp_path / "a" / "bag"),
                     str(scenario))
    assert result.returncode == 0, result.stderr
    assert main(["run", "--engine", "offline", "--out", str(tmp_path / "b" / "bag"),
                 str(scenario)]) == 0
    printed = capsys.readouterr().out
    assert _summary_without_timings(result.stdout) == _summary_without_timings(
        printed.replace(str(tmp_path / "b"), str(tmp_path / "a")))
    for name in ("bag/bag_0.mcap", "bag/metadata.yaml"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
