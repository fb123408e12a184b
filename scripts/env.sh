# Source this file (bash) to use the workspace: the .venv and the colcon install overlay.
# It does not set anything up; scripts/setup.sh (or `make setup`) does.
_jump_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export VIRTUAL_ENV="$_jump_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
export COLCON_CURRENT_PREFIX="$_jump_root/install"
# install/setup.bash adds the three packages (and their Python modules) on top of the .venv.
# shellcheck disable=SC1091
. "$_jump_root/install/setup.bash"
export MUJOCO_GL="${MUJOCO_GL:-osmesa}"
# Discovery stays on this machine unless you open it on purpose: set
# ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (and a ROS_DOMAIN_ID of your own) before sourcing this.
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
unset _jump_root
