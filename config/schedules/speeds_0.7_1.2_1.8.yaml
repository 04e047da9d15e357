# Three constant belt speeds [m/s], 60 s each (a 2 s ramp into the next speed included) (the README demo: a
# stage outlasts a cold or warm solve at 50 intervals on 2 cores, 34-45 s, so each speed's gait
# is published while the belt still runs at it).
name: speeds_0.7_1.2_1.8
start_speed: 0.7      # m/s: the belt starts at the first stage's speed
repeats: 1
stages:
  - {speed: 0.7, duration: 60.0, ramp: 0.0}
  - {speed: 1.2, duration: 60.0, ramp: 2.0}
  - {speed: 1.8, duration: 60.0, ramp: 2.0}
