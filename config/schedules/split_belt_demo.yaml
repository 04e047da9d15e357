# The split-belt demo (scripts/demo_split.sh): split_belt_adaptation.yaml shortened, the split
# stage long enough for the planner to solve its first split gait while the belts run (from the
# cache at once). With the defaults of 2026-12-22 that solve took 374 s on 2 cores, compiled (a
# fresh clone; the tied start at 0.75 m/s, then 247 split iterations), after a 240 s stage.
name: split_belt_demo
start_speed: 0.5      # m/s: the belts start at walking speed (the planner refuses slower commands)
stages:
  - {speed: 0.5, duration: 20.0, ramp: 3.0}                     # tied baseline
  - {speed: 0.5, right_speed: 1.0, duration: 480.0, ramp: 1.0}  # split 2:1, the right belt fast
  - {speed: 0.5, duration: 20.0, ramp: 1.0}                     # tied post-adaptation
