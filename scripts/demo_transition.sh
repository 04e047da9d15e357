#!/usr/bin/env bash
# The transition demo: the ROS demo (scripts/demo_ros.sh) twice on config/schedules/ramp_0.7_1.2.yaml
# (0.7 m/s, then a 2 s ramp to 1.2 m/s) with one planner cache, at the default 50 intervals.
#   first run:  neither the 1.2 m/s gait nor the transition is cached: the gaits swap once the ramp's
#               commands settle; the planner solves the 1.2 m/s gait in the stage, then the transition
#               (the nodes run until it is cached).
#   second run: the planner plays the solved transition through the ramp, from the old gait's next
#               stride start to the new gait; bag-validate measures the joint-angle jumps of
#               consecutive joint_states (a step against the one its predecessor predicts) in the
#               transition against steady walking's, and the demo fails if the transition's are larger.
# Results in ${1:-out/demo_transition}: first/ and second/ (bag/, validation.txt, plots, logs), cache/.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/demo_transition}
export SCHEDULE=ramp_0.7_1.2.yaml CACHE=${CACHE:-$OUT/cache} COMPILE_FLAGS=--transitions
OUT=$OUT/first GAITS="0.700 m/s;1.200 m/s" WAIT_FOR="solved the transition 0.700 -> 1.200 m/s" \
  SOLVE_TIMEOUT=${SOLVE_TIMEOUT:-1200} bash scripts/demo_ros.sh
OUT=$OUT/second GAITS="0.700 m/s;the transition 0.700 -> 1.200 m/s" SKIP_SETUP=1 bash scripts/demo_ros.sh
grep -F "transition 0.700 -> 1.200 m/s" "$OUT/second/validation.txt"
if grep -F "transition 0.700 -> 1.200 m/s" "$OUT/second/validation.txt" | grep -qF "LARGER"; then
  echo "[demo] the played transition has a larger joint-angle jump than steady walking" >&2
  exit 1
fi
echo "[demo] the transition played without a jump: $OUT/second/validation.txt"
