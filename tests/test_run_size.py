"""`check_run_size` (rail_adhesion/cli/checks.py, docs/reliability.md "Numbers at the
boundary"): the sample count of a run is its sensor time × the sensor rate, the time taken
over the speed profile with its stops (∫ds/v plus the dwell times), not length / top speed.

The expected times are worked out by hand from the profile points: at constant acceleration
a segment of length L from v₀ to v₁ takes 2L/(v₀ + v₁).
"""

from __future__ import annotations

import pytest

from rail_adhesion.cli.checks import MAX_SAMPLES, check_run_size, run_time_s
from rail_adhesion.cli.common import InputError
from rail_adhesion.cli.main import main
from rail_adhesion.scenario.loader import scenario_from_dict

RATE_HZ = 500.0


def _scenario(dwell_s: float | None, length_m: float = 1200.0):
    """30 m/s, braking to a stop at 500 m (dwell ``dwell_s``), back to 30 m/s at 1000 m;
    ``dwell_s`` None: the same route at a constant 30 m/s."""
    doc = {"name": "long_stop", "seed": 3, "sensors": {"rate_hz": RATE_HZ},
           "track": {"sections": [{"kind": "straight", "length_m": length_m}]}}
    if dwell_s is None:
        doc["speed_mps"] = 30.0
    else:
        doc["speed_profile"] = [{"chainage_m": 0, "speed_mps": 30},
                                {"chainage_m": 500, "speed_mps": 0, "dwell_s": dwell_s},
                                {"chainage_m": 1000, "speed_mps": 30}]
    return scenario_from_dict(doc, ".")


def test_the_run_time_is_the_profiles_with_its_stops():
    # 0–500 m: 30 → 0 m/s, 2·500/30 s; the dwell; 500–1000 m: 0 → 30 m/s, 2·500/30 s;
    # 1000–1200 m at 30 m/s, 200/30 s
    moving_s = 2 * 500 / 30 + 2 * 500 / 30 + 200 / 30
    seconds, dwell_s = run_time_s(_scenario(dwell_s=600.0))
    assert seconds == pytest.approx(moving_s + 600.0, rel=1e-12)
    assert dwell_s == 600.0
    assert run_time_s(_scenario(None)) == (pytest.approx(1200 / 30, rel=1e-12), 0.0)


def test_a_long_stop_is_counted_and_refused_with_its_reason():
    # the dwell alone is 1.2·MAX_SAMPLES samples: refused, though length / top speed is 40 s
    dwell_s = 1.2 * MAX_SAMPLES / RATE_HZ
    scenario = _scenario(dwell_s=dwell_s)
    with pytest.raises(InputError) as refused:
        check_run_size(scenario)
    text = str(refused.value)
    moving_s = 2 * 500 / 30 + 2 * 500 / 30 + 200 / 30
    assert f"{(moving_s + dwell_s) * RATE_HZ:.3g} samples" in text
    assert f"{dwell_s:.6g} s of it at stops" in text and "speed profile" in text
    assert len(text) <= 300
    check_run_size(_scenario(dwell_s=60.0))  # a minute's stop: well inside the limit
    check_run_size(_scenario(None))


def test_the_cli_refuses_a_long_stop_before_any_work(tmp_path, capsys):
    import yaml

    path = tmp_path / "long_stop.yaml"
    path.write_text(yaml.safe_dump({
        "name": "long_stop", "seed": 3, "sensors": {"rate_hz": RATE_HZ},
        "track": {"sections": [{"kind": "straight", "length_m": 1200.0}]},
        "speed_profile": [{"chainage_m": 0, "speed_mps": 30},
                          {"chainage_m": 500, "speed_mps": 0, "dwell_s": 86400},
                          {"chainage_m": 1000, "speed_mps": 30}]}))
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--engine", "offline"])
    err = capsys.readouterr().err
    assert code == 2, err[-600:]
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "86400 s of it at stops" in lines[0]
    assert not out.exists()
