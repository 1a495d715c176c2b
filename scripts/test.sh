#!/usr/bin/env bash
# The test suite: lint, then pytest on a real ROS graph (DDS on loopback, a domain of its own).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# shellcheck disable=SC1091
. scripts/env.sh
echo "[test] ruff check"
ruff check .
echo "[test] pytest (ROS_DOMAIN_ID=$ROS_DOMAIN_ID, discovery range $ROS_AUTOMATIC_DISCOVERY_RANGE)"
exec python -m pytest "$@"
