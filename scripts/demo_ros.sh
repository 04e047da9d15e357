#!/usr/bin/env bash
# The ROS demo: recorder, planner and protocol (0.7 -> 1.2 -> 1.8 m/s) on loopback-only DDS.
# The planner first warms up at the first stage's speed (builds its solver, solves or reads that
# gait), then the schedule runs to its end; the later speeds are solved while the belt runs, warm-
# started from the cache. The script waits until the planner has published a gait for each of the
# three speeds, stops the nodes with SIGINT, validates the bag (treadgait bag-validate) and plots.
# Results in ${OUT:-out/demo}: bag/ (open bag/*.mcap in Foxglove: 3D panel, /robot_description,
# frame "treadmill"), gait.png, timeline.png, validation.txt and the nodes' logs.
#   INTERVALS   planner mesh intervals (default 50, the validated mesh: about 4 minutes on 2 cores)
#   GAIT_CONFIG gait settings laid over config/gait.yaml for the planner, its compile and the bag's
#               validation (default config/unedited_model.yaml: the bundled model unedited, whose cold
#               gait fits the demo's time; empty: config/gait.yaml's default model, whose does not: README)
#   CACHE       planner solution cache (default $OUT/cache; delete it to solve everything again)
#   LIVE_VIEW   set to 1 to serve the topics to Foxglove while it runs (ws://127.0.0.1:${LIVE_PORT:-8765})
#   SKIP_SETUP  set to 1 to skip scripts/setup.sh (the compile of the planner's problems still runs)
#   SCHEDULE    schedule under config/schedules (default speeds_0.7_1.2_1.8.yaml), GAITS the planner's
#               labels of its stages' gaits separated by ';' (default "0.700 m/s;1.200 m/s;1.800 m/s"),
#               the first one the warm-up speed; COMPILE_FLAGS for `treadgait compile` (scripts/demo_split.sh)
#   WAIT_FOR    a line of the planner's log to wait for (SOLVE_TIMEOUT) before the nodes stop (scripts/demo_transition.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out/demo}
INTERVALS=${INTERVALS:-50}
CACHE=${CACHE:-$OUT/cache}
GAIT_CONFIG=${GAIT_CONFIG-config/unedited_model.yaml}
SCHEDULE=${SCHEDULE:-speeds_0.7_1.2_1.8.yaml}
IFS=';' read -r -a SPEEDS <<< "${GAITS:-0.700 m/s;1.200 m/s;1.800 m/s}"   # the gaits of the schedule's stages
SOLVE_TIMEOUT=${SOLVE_TIMEOUT:-600}   # s after the schedule's end to wait for the last gait
[ "${SKIP_SETUP:-0}" = 1 ] || bash scripts/setup.sh
source scripts/ros_env.sh
export MPLBACKEND=Agg
mkdir -p "$OUT"
# the planner's problems compiled to C once per machine (about 70 s on 2 cores; instant when done)
.venv/bin/treadgait compile ${GAIT_CONFIG:+--config "$GAIT_CONFIG"} ${COMPILE_FLAGS:-} | tee "$OUT/compile.log"
rm -rf "$OUT/bag"
cat > "$OUT/planner_demo.yaml" <<EOF
/**/planner:
  ros__parameters:
    intervals: $INTERVALS
    gait_config: "$GAIT_CONFIG"
    cache_folder: $CACHE
    warmup_speed: ${SPEEDS[0]%% m/s}   # the first stage's gait is ready (and the solver built) before the belt starts
    live_view: $([ "${LIVE_VIEW:-0}" = 1 ] && echo true || echo false)
    live_port: ${LIVE_PORT:-8765}
EOF

PIDS=()
stop_all() {   # SIGINT to the nodes this script started, each by its process id, then wait
  for pid in "${PIDS[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  PIDS=()
}
trap stop_all EXIT

wait_for_line() {   # wait_for_line FILE TEXT TIMEOUT_S
  local deadline=$((SECONDS + $3))
  until grep -qF -- "$2" "$1"; do
    if [ $SECONDS -ge "$deadline" ]; then echo "[demo] no '$2' in $1 within $3 s" >&2; return 1; fi
    sleep 0.5
  done
}

echo "[demo] ROS_DOMAIN_ID=$ROS_DOMAIN_ID, planner mesh $INTERVALS intervals, cache $CACHE"
.venv/bin/recorder --ros-args --params-file config/recorder.yaml -p "output:=$OUT/bag" >"$OUT/recorder.log" 2>&1 &
PIDS+=($!)
.venv/bin/planner --ros-args --params-file config/planner.yaml --params-file "$OUT/planner_demo.yaml" \
  >"$OUT/planner.log" 2>&1 &
PIDS+=($!)
wait_for_line "$OUT/planner.log" "[planner]: planner for" 60
echo "[demo] planner warming up at ${SPEEDS[0]} (solver build, cold prediction; instant when cached)"
wait_for_line "$OUT/planner.log" "[planner]: playing ${SPEEDS[0]}" "$SOLVE_TIMEOUT"
.venv/bin/protocol --ros-args --params-file config/protocol.yaml -p "schedule_file:=$SCHEDULE" \
  -p exit_on_finish:=true -p start_delay:=2.0 \
  >"$OUT/protocol.log" 2>&1 &
PROTOCOL=$!
PIDS+=($PROTOCOL)
echo "[demo] running the schedule $SCHEDULE; planner progress in $OUT/planner.log"
wait "$PROTOCOL"
grep -F "finished at" "$OUT/protocol.log"
for gait in "${SPEEDS[@]}"; do
  wait_for_line "$OUT/planner.log" "[planner]: playing $gait" "$SOLVE_TIMEOUT"
  echo "[demo] planner published $gait: $(grep -F "solved $gait:" "$OUT/planner.log" | tail -1 | sed 's/.*\]: //' || true)"
done
if [ -n "${WAIT_FOR:-}" ]; then
  echo "[demo] waiting for '$WAIT_FOR' in $OUT/planner.log"
  wait_for_line "$OUT/planner.log" "$WAIT_FOR" "$SOLVE_TIMEOUT"
fi
sleep 2   # a few seconds of the last gait's playback
stop_all
tail -1 "$OUT/recorder.log"
.venv/bin/treadgait bag-validate "$OUT/bag" ${GAIT_CONFIG:+--config "$GAIT_CONFIG"} --plots "$OUT" | tee "$OUT/validation.txt"
echo "[demo] results in $OUT: bag/ (Foxglove, layout config/foxglove/treadgait.json), gait.png, timeline.png, frames.png, validation.txt"
