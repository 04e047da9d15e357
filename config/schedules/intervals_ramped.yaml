# Interval walking: ramp up from standstill, alternate 1.0 and 1.6 m/s three times.
# Each later pass ramps down from where the previous one ended (1.6 m/s); only the first starts at 0.
name: intervals_ramped
start_speed: 0.0      # m/s
repeats: 3
stages:
  - {speed: 1.0, duration: 15.0, ramp: 5.0}
  - {speed: 1.6, duration: 10.0, ramp: 3.0}
