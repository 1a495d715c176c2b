# Source this file (bash) to use the project's environment in a shell:
#   . scripts/env.sh
# It activates .venv, puts the colcon install tree on the path and keeps DDS on loopback.
_ra_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export VIRTUAL_ENV="$_ra_root/.venv"
export PATH="$_ra_root/bin:$VIRTUAL_ENV/bin:$PATH"
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
# DDS discovery stays on this machine (ROS_LOCALHOST_ONLY is ignored since Kilted).
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
# A domain of this shell's own, so that parallel runs on one machine do not see each other.
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( $$ % 90 + 10 ))}"
# rcl writes its log files below ROS_HOME (default ~/.ros): keep them in the checkout.
export ROS_HOME="${ROS_HOME:-$_ra_root/.ros}"
export MPLCONFIGDIR="$_ra_root/.cache/matplotlib"
export MPLBACKEND=Agg
# One BLAS thread (rail_adhesion/__init__.py says why).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
if [[ -f "$_ra_root/install/setup.bash" ]]; then
  _ra_u=$-; set +u
  # shellcheck disable=SC1091
  . "$_ra_root/install/setup.bash"
  [[ $_ra_u == *u* ]] && set -u
fi
unset _ra_root _ra_u
