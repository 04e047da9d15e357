# A 2 s ramp from 0.7 to 1.2 m/s (scripts/demo_transition.sh). With the 1.2 m/s gait and the
# transition between the two cached, the planner plays the solved transition through the ramp;
# without them the gaits swap once the commands settle, and the planner solves the 1.2 m/s gait
# in the stage, then the transition for the next time.
name: ramp_0.7_1.2
start_speed: 0.7      # m/s
repeats: 1
stages:
  - {speed: 0.7, duration: 10.0, ramp: 0.0}
  - {speed: 1.2, duration: 60.0, ramp: 2.0}
