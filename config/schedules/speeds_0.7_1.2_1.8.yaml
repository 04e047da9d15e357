# Three constant belt speeds [m/s], 20 s each, with 2 s ramps between them (the README demo).
name: speeds_0.7_1.2_1.8
start_speed: 0.7      # m/s: the belt starts at the first stage's speed
repeats: 1
stages:
  - {speed: 0.7, duration: 20.0, ramp: 0.0}
  - {speed: 1.2, duration: 20.0, ramp: 2.0}
  - {speed: 1.8, duration: 20.0, ramp: 2.0}
