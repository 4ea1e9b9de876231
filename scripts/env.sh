# Source this file (bash): the venv, the ROS prefix, the colcon install tree and the DDS settings.
#   source scripts/env.sh                    # loopback-only Fast DDS (tests, the demo, one machine)
#   AVAR_DDS=network source scripts/env.sh   # on a robot: the machine's own DDS settings, untouched
case "${AVAR_DDS:-loopback}" in
  loopback|network) ;;
  *) echo "scripts/env.sh: AVAR_DDS must be 'loopback' (default) or 'network', got '${AVAR_DDS}'" >&2
     return 2 2>/dev/null || exit 2 ;;
esac
_avar_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export AVAR_ROOT="$_avar_root"
export AVAR_VENV="${AVAR_VENV:-$_avar_root/.venv}"
# shellcheck disable=SC1091
source "$AVAR_VENV/bin/activate"
# The ros-jazzy-* wheels install a ROS prefix into the venv root.
export AMENT_PREFIX_PATH="$AVAR_VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$AVAR_VENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
export LD_LIBRARY_PATH="$AVAR_VENV/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
if [ -f "$_avar_root/install/setup.bash" ]; then
  # colcon's setup scripts read unset variables: relax `set -u` while sourcing them.
  case $- in *u*) _avar_nounset=1; set +u ;; *) _avar_nounset= ;; esac
  # shellcheck disable=SC1091
  source "$_avar_root/install/setup.bash"
  [ -n "$_avar_nounset" ] && set -u
  unset _avar_nounset
fi
# `ros2 run avar_ros <exe>` needs ros2cli, which is not on PyPI: put the executables on PATH instead.
export PATH="$_avar_root/install/avar_ros/lib/avar_ros:$PATH"
_avar_profile="$_avar_root/config/fastdds_localhost.xml"
if [ "${AVAR_DDS:-loopback}" = network ]; then
  # Across machines: ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_STATIC_PEERS and any Fast DDS
  # profile stay as the user set them; only our loopback profile (from an earlier loopback source
  # in this shell) is taken away. Fast DDS is the one RMW the venv holds.
  export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
  for _avar_var in FASTRTPS_DEFAULT_PROFILES_FILE FASTDDS_DEFAULT_PROFILES_FILE; do
    if [ "${!_avar_var:-}" = "$_avar_profile" ]; then unset "$_avar_var"; fi
  done
  unset _avar_var
else
  export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
  # Loopback only: the profile pins every locator to 127.0.0.1 + shared memory. The discovery-range
  # variable must stay unset, or Fast DDS opens a socket on the external interface again.
  unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_STATIC_PEERS
  export FASTRTPS_DEFAULT_PROFILES_FILE="$_avar_profile"
  export FASTDDS_DEFAULT_PROFILES_FILE="$_avar_profile"
fi
unset _avar_profile
export AVAR_CACHE="${AVAR_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/avar_ros}"
export AVAR_FASTTEXT_MODEL="${AVAR_FASTTEXT_MODEL:-$AVAR_CACHE/fasttext/avar_en_100d.bin}"
unset _avar_root
