#!/usr/bin/env bash
# The main job: sets everything up, then runs the ROS demo on the bundled model (planner,
# protocol 0.7 -> 1.2 -> 1.8 m/s and recorder on loopback-only DDS), leaving an MCAP bag to
# open in Foxglove, the validation of the bag and plots in ${1:-out/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/demo} exec bash scripts/demo_ros.sh
