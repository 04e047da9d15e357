# Three constant belt speeds [m/s] (the README demo). The first stage's gait is solved before the
# belt starts (the planner's warm-up), so it is short; each later stage (its 2 s ramp included)
# outlasts the warm solve of its speed at 50 intervals on 2 cores, so its gait is published while
# the belt still runs at it: with the defaults of 2026-12-22, 1.2 m/s from 0.7 in 178 iterations
# (64 s, compiled, a busy machine), 1.8 m/s from 1.2 in about 360 (the stall hand-over of
# config/gait.yaml strategy.warm_stall_iterations; 321 s on CasADi's virtual machine).
name: speeds_0.7_1.2_1.8
start_speed: 0.7      # m/s: the belt starts at the first stage's speed
repeats: 1
stages:
  - {speed: 0.7, duration: 20.0, ramp: 0.0}
  - {speed: 1.2, duration: 100.0, ramp: 2.0}
  - {speed: 1.8, duration: 240.0, ramp: 2.0}
