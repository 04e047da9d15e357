# Planner node (treadgait_ros.nodes.planner): predicted gait for the commanded belt speed.
/**/planner:   # any namespace: `-r __ns:=/lab1` keeps these settings
  ros__parameters:
    gait_config: ""                # gait settings YAML (node treadgait_gait) laid over config/gait.yaml (only what it
                                   # changes, e.g. paper_gait.yaml); empty: config/gait.yaml
    model_file: ""                 # .osim, a path or under treadgait_ros/data; empty: gait.yaml's
    # model_edits: model edits YAMLs (a path or under config/; see model_edits_example.yaml), a list applied in
    # order or one; default: the gait settings' model_edits (gait.yaml: [model_edits_compliant_tendons.yaml,
    # model_edits_heel_pads.yaml]); "": the model file unedited
    # intervals, tolerance and speed_limits ([lo, hi] m/s; commands outside are rejected) default to
    # the gait settings' and may be set at run time (checked, then applied from the next solve)
    cache_folder: ~/.cache/treadgait_ros/planner   # solutions on disk, keyed by model, settings, speed
    settle_time: 0.5               # s an uncached command must hold (and be seen again after; sent once: 3x) before its solve
    playback_rate: 50.0            # Hz of joint_states, tf, grf/left, grf/right
    status_rate: 2.0               # Hz of diagnostics (solver progress)
    service_timeout: 600.0         # s a gait/solve call waits for its solve
    warmup_speed: 0.0              # m/s solved (or read from the cache) and played at startup; 0: none
    live_view: false               # serve the suite's topics to Foxglove over WebSocket (nodes/live.py)
    live_host: 127.0.0.1           # its address: loopback unless live_allow_remote
    live_port: 8765                # its port (0: any free one)
    live_allow_remote: false       # true: let the live view listen on a non-loopback address
