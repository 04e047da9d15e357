#!/usr/bin/env bash
# Builds the colcon workspace from the main venv: the interface package msg_defs/ (treadgait_msgs),
# the tf2_msgs stand-in msg_defs/tf2_msgs/ (only where no tf2_msgs exists) and this ament_python
# package (treadgait_ros), into build/ and install/ (log/ for colcon's logs).
# Usage: scripts/build_ros.sh [WORKSPACE_OUT]   (default: the repository root)
# Afterwards: source scripts/ros_env.sh, then treadgait_msgs imports and
# install/treadgait_ros/lib/treadgait_ros/<executable> runs.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
OUT=${1:-$REPO}
VENV="$REPO/.venv"
# The wheels install every ROS package's share/ into the venv: that is the only underlay
# (not whatever the calling shell had sourced, e.g. an earlier install/).
export VIRTUAL_ENV="$VENV"
export PATH="$VENV/bin:$PATH"
export AMENT_PREFIX_PATH="$VENV"
unset PYTHONPATH CMAKE_PREFIX_PATH
PACKAGES=(msg_defs .)
# tf2_msgs has no wheel: build the stand-in (TFMessage only) unless the underlay has the real one.
[ -d "$VENV/share/tf2_msgs" ] || PACKAGES+=(msg_defs/tf2_msgs)
# One build at a time per workspace (engineers and CI may run setup.sh at once).
mkdir -p "$OUT/build"
exec 9>"$OUT/build/.build_ros.lock"
flock 9
"$VENV/bin/colcon" --log-base "$OUT/log" build \
  --base-paths "${PACKAGES[@]}" \
  --build-base "$OUT/build" --install-base "$OUT/install" \
  --event-handlers console_cohesion- summary+ \
  --cmake-args -DBUILD_TESTING=OFF -DPython3_EXECUTABLE="$VENV/bin/python"
