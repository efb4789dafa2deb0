# Source me (bash): the FGNP environment, the venv plus the colcon workspace once built.
# Usage: . scripts/env.sh
_fgnp_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
. "$_fgnp_repo/.venv/bin/activate"
if [ "${ROS_DISTRO:-}" != jazzy ]; then
  # No ROS install is sourced: the venv, with the ROS wheels, is the ROS install prefix.
  case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;;
  esac
fi
if [ -f "$_fgnp_repo/install/local_setup.bash" ]; then
  . "$_fgnp_repo/install/local_setup.bash"
fi
# The workspace's tf2_msgs (src/tf2_msgs_fallback) only where no installed prefix has one.
FGNP_COLCON_ARGS=
for _fgnp_prefix in ${AMENT_PREFIX_PATH//:/ }; do
  case "$_fgnp_prefix" in "$_fgnp_repo/install"*) continue ;; esac
  if [ -f "$_fgnp_prefix/share/tf2_msgs/package.xml" ]; then
    FGNP_COLCON_ARGS="--packages-ignore tf2_msgs"
  fi
done
export FGNP_COLCON_ARGS
unset _fgnp_repo _fgnp_prefix
