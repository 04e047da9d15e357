# Planner node (treadgait_ros.nodes.planner): predicted gait for the commanded belt speed.
planner:
  ros__parameters:
    gait_config: ""                # gait settings YAML (node treadgait_gait); empty: config/gait.yaml
    model_file: ""                 # .osim, a path or under treadgait_ros/data; empty: gait.yaml's
    model_edits: ""                # model edits YAML (see model_edits_example.yaml); empty: none
    intervals: 0                   # mesh intervals of a half cycle; 0: gait.yaml's
    tolerance: 0.0                 # IPOPT tolerance; 0: gait.yaml's
    min_speed: 0.5                 # m/s: slower (and negative, NaN) commands are rejected
    max_speed: 2.0                 # m/s: faster commands are rejected
    cache_folder: ~/.cache/treadgait_ros/planner   # solutions on disk, keyed by model, settings, speed
    settle_time: 0.5               # s an uncached command must hold before its solve starts
    playback_rate: 50.0            # Hz of /joint_states, /tf, /grf/left, /grf/right
    status_rate: 2.0               # Hz of /diagnostics (solver progress)
    service_timeout: 600.0         # s a /gait/solve call waits for its solve
    warmup_speed: 0.0              # m/s solved (or read from the cache) and played at startup; 0: none
