# Three constant belt speeds [m/s] (the README demo). The first stage's gait is solved before the
# belt starts (the planner's warm-up), so it is short; each later stage (its 2 s ramp included)
# outlasts the warm solve of its speed at 50 intervals on 2 cores, so its gait is published while
# the belt still runs at it: with the defaults of 2026-12-22 (fresh clone, compiled), 1.2 m/s from
# 0.7 in 178 iterations (64-100 s; in a 100 s stage it came too late once), 1.8 m/s from 1.2 in
# 358 (187 s), since strategy.warm_stall_fall in 266 (83 s; config/gait.yaml).
name: speeds_0.7_1.2_1.8
start_speed: 0.7      # m/s: the belt starts at the first stage's speed
repeats: 1
stages:
  - {speed: 0.7, duration: 20.0, ramp: 0.0}
  - {speed: 1.2, duration: 150.0, ramp: 2.0}
  - {speed: 1.8, duration: 240.0, ramp: 2.0}
