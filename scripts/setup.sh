#!/usr/bin/env bash
# Set up the workspace: a .venv with the pinned ROS 2 Jazzy wheels, MuJoCo and tools, the wheels
# mended for this interpreter, and a colcon build of the three packages. Idempotent: each stage
# is skipped while its inputs (requirements.txt, the package sources) are unchanged.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV="$ROOT/.venv"
PYTHON="${PYTHON:-python3}"

hash_of() { cat "$@" | sha256sum | cut -c1-16; }

req_hash=$(hash_of requirements.txt scripts/mend_ros_wheels.py)
if [ "$(cat "$VENV/.jump-stamp" 2>/dev/null)" != "$req_hash" ]; then
  echo "setup: creating $VENV and installing requirements.txt (about 30 s, 400 MB)" >&2
  [ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
  mkdir -p "$ROOT/log"
  if ! "$VENV/bin/python" -m pip install --disable-pip-version-check -r requirements.txt \
      > "$ROOT/log/pip-install.log" 2>&1; then
    tail -n 20 "$ROOT/log/pip-install.log" >&2
    echo "setup: pip install failed; full log in log/pip-install.log" >&2
    exit 1
  fi
  "$VENV/bin/python" scripts/mend_ros_wheels.py >&2
  echo "$req_hash" > "$VENV/.jump-stamp"
fi

src_hash=$( (echo "$req_hash"; find jump_msgs_defs jump_design_pkg jump_sim_pkg -type f \
  -not -path '*/__pycache__/*' -not -name '*.pyc' | LC_ALL=C sort | xargs sha256sum) | sha256sum | cut -c1-16)
if [ "$(cat "$ROOT/install/.jump-stamp" 2>/dev/null)" != "$src_hash" ]; then
  echo "setup: colcon build" >&2
  (
    export PATH="$VENV/bin:$PATH" VIRTUAL_ENV="$VENV"
    export AMENT_PREFIX_PATH="$VENV" CMAKE_PREFIX_PATH="$VENV"
    export Python3_EXECUTABLE="$VENV/bin/python"
    colcon --log-base "$ROOT/log" build --base-paths "$ROOT" --build-base "$ROOT/build" \
      --install-base "$ROOT/install" --symlink-install \
      --cmake-args -DPython3_EXECUTABLE="$VENV/bin/python" -DBUILD_TESTING=OFF \
      --event-handlers console_cohesion- status- summary+ >&2
  )
  echo "$src_hash" > "$ROOT/install/.jump-stamp"
fi
