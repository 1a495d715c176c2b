#!/usr/bin/env bash
# Set up the project on a fresh clone: a project-local virtual environment with the pinned
# requirements, then a colcon build of rail_adhesion_msgs and rail_adhesion into build/ and
# install/. Idempotent: each step runs again only when its inputs changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
VENV="$ROOT/.venv"
STAMPS="$ROOT/.stamps"
mkdir -p "$STAMPS"
PYTHON="${PYTHON:-python3}"

say() { printf '[setup] %s\n' "$*"; }

# 1. virtual environment with the pinned requirements
REQ_HASH="$(cat requirements/*.txt | sha256sum | cut -d' ' -f1)"
if [[ ! -x "$VENV/bin/python" ]] || [[ "$(cat "$STAMPS/venv" 2>/dev/null)" != "$REQ_HASH" ]]; then
  start=$SECONDS
  if [[ ! -x "$VENV/bin/python" ]]; then
    say "creating the virtual environment .venv ($("$PYTHON" --version))"
    "$PYTHON" -m venv "$VENV"
  fi
  say "installing pinned requirements (about a minute on a fresh machine)"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r requirements/ros-runtime.txt -r requirements/ros-build.txt \
    -r requirements/runtime.txt -r requirements/tools.txt \
    2> >(grep -v "is ignored: it is neither a file nor a directory" >&2)
  echo "$REQ_HASH" > "$STAMPS/venv"
  rm -f "$STAMPS/build"
  say "requirements installed in $((SECONDS - start)) s"
fi

# 2. colcon build of both packages (only when a source file is newer than the last build)
needs_build=0
if [[ ! -f "$STAMPS/build" ]] || [[ ! -f install/setup.bash ]]; then
  needs_build=1
elif [[ -n "$(find msg_defs rail_adhesion config bags resource setup.py setup.cfg package.xml \
               -newer "$STAMPS/build" -not -path '*/__pycache__/*' -print -quit)" ]]; then
  needs_build=1
fi
if [[ $needs_build == 1 ]]; then
  start=$SECONDS
  say "building rail_adhesion_msgs and rail_adhesion with colcon"
  # the stamp takes the time the build starts: a source edited during the build or the
  # warm-up below is newer than it, so the next set-up builds again
  touch "$STAMPS/build.next"
  export VIRTUAL_ENV="$VENV"
  export PATH="$VENV/bin:$PATH"
  export AMENT_PREFIX_PATH="$VENV"
  export COLCON_HOME="$ROOT/.colcon"
  export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  if ! colcon --log-base log build --paths "$ROOT" "$ROOT/msg_defs" \
        --build-base build --install-base install \
        > "$STAMPS/colcon.log" 2>&1; then
    cat "$STAMPS/colcon.log" >&2
    say "colcon build failed (log above)" >&2
    exit 1
  fi
  rm -rf "$ROOT"/rail_adhesion.egg-info
  # Compile the numba hot loops (rk4_kernel, recursion, kalman_kernel: the per-stamp step, the
  # batch run and the health rules the reference filter calls; stamp_kernel: the node path's
  # whole stamp, fed whole and faulty stamps below; window_kernel: the detector's windows, on a
  # run long enough to complete some) into their caches, in the install tree and
  # the source tree, so that no node or test pays the first-use compile.
  warm='import numpy as np
from rail_adhesion.pipeline import engine
from rail_adhesion.sim.dynamics import Simulator
from rail_adhesion.estimation.recursion import linear_recursion
from rail_adhesion.scenario.loader import load_scenario, scenario_from_dict
Simulator.from_scenario(load_scenario(None)).prepare()
linear_recursion(np.eye(2), np.zeros((1, 2)), np.zeros(2))
short = scenario_from_dict({"name": "warm_up", "speed_mps": 25.0,
                            "track": {"sections": [{"kind": "straight", "length_m": 20}]}}, ".")
run = engine.simulate(short)
engine.estimate(run)
engine.estimate(run, batch=False)
from rail_adhesion.pipeline.stages import EstimatorStage
stage = EstimatorStage(short.vehicle, short.track, None, short.sensors.rate_hz)
stage.prepare(short.speed_mps)
for k, group in enumerate(engine.sensor_messages(run)):  # whole stamps, then a faulty one
    if k == 5:
        group = [group[0], group[1]._replace(a=float("nan")), *group[2:]]
    stage.feed_group(group)
from rail_adhesion.estimation.estimator import CreepForceEstimator, load_estimator_config
reference = CreepForceEstimator(short.vehicle, load_estimator_config().with_changes(
    backend="filterpy"), short.track)
for k in range(3):
    reference.process_many({"wheelset_gyro": 0.0, "wheelset_accelerometer": 1e3 * k}, 2e-3 * k,
                           0.05 * k, 25.0)
longer = scenario_from_dict({"name": "warm_up_windows", "speed_mps": 25.0, "track": {
    "sections": [{"kind": "straight", "length_m": 120}]}}, ".")
longer_run = engine.simulate(longer)
engine.detect(longer_run, engine.estimate(longer_run))'
  site="$(ls -d "$ROOT"/install/rail_adhesion/lib/python3*/site-packages | head -1)"
  for dir in "$site" "$ROOT"; do
    (cd "$dir" && PYTHONPATH="$dir:${PYTHONPATH:-}" "$VENV/bin/python" -c "$warm") \
      || { say "compiling the numba hot loops failed" >&2; exit 1; }
  done
  # Byte-compile the install tree: a shell with PYTHONDONTWRITEBYTECODE set never writes the
  # .pyc files, and every command would compile ≈ 90 modules from source at start-up (≈ 0.3 s)
  "$VENV/bin/python" -m compileall -q "$site/rail_adhesion" >/dev/null \
    || { say "byte-compiling the install tree failed" >&2; exit 1; }
  mv "$STAMPS/build.next" "$STAMPS/build"
  say "built in $((SECONDS - start)) s"
fi

# 3. a headless browser for the map page's test (Debian's chromium), when we may install it
if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then
  if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null 2>&1; then
    say "installing chromium (the map page is tested in a headless browser)"
    # a fresh machine may have no package lists yet: update them and try once more
    { DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium \
        || { apt-get update && DEBIAN_FRONTEND=noninteractive \
               apt-get install -y --no-install-recommends chromium; }; } \
      > "$STAMPS/chromium.log" 2>&1 \
      || say "could not install chromium (see $STAMPS/chromium.log): its test is skipped" >&2
  else
    say "chromium missing and not root: the map page's browser test is skipped" >&2
  fi
fi
