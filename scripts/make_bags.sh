#!/usr/bin/env bash
# Re-record the example bags in bags/ with the ROS engine (run after a change to the physics,
# the estimator or the detector; the bags carry their scenario, so `rail-adhesion replay` works).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup.sh
for name in dry_curve low_patch; do
  rm -rf "bags/$name"
  bin/rail-adhesion run "config/scenarios/bags/$name.yaml" --out "bags/$name"
done
