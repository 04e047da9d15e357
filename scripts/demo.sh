#!/usr/bin/env bash
# Sets everything up, then runs the main job on the bundled model; results go to ${1:-out/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/demo}
bash scripts/setup.sh
source scripts/ros_env.sh
export MPLBACKEND=Agg
.venv/bin/treadgait block --motion all --out "$OUT/block"
echo "[demo] results in $OUT"
