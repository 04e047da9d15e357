#!/usr/bin/env bash
# Sets up everything from the repository's own pinned files:
#   .venv          solver library, CLI, ROS 2 wheels, bag tools, test tools (requirements.txt)
#   .venv-opensim  OpenSim 4.6 oracle, kept apart from the casadi wheel (requirements-opensim.txt)
# Idempotent: re-running only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
PIP_FLAGS=(-q --disable-pip-version-check)

echo "[setup] main venv .venv"
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/pip install "${PIP_FLAGS[@]}" -r requirements.txt
.venv/bin/pip install "${PIP_FLAGS[@]}" --no-deps --no-build-isolation -e .
# setup.cfg puts executables where `ros2 run` looks (lib/treadgait_ros); link them onto the venv's PATH.
for exe in .venv/lib/treadgait_ros/*; do ln -sf "../lib/treadgait_ros/$(basename "$exe")" .venv/bin/; done
bash scripts/build_ros.sh  # colcon: treadgait_msgs interfaces and this package into build/, install/

echo "[setup] OpenSim oracle venv .venv-opensim"
[ -x .venv-opensim/bin/python ] || "$PYTHON" -m venv .venv-opensim
.venv-opensim/bin/pip install "${PIP_FLAGS[@]}" -r requirements-opensim.txt
echo "[setup] done"
