# Protocol node (treadgait_ros.nodes.protocol): belt-speed schedule player.
protocol:
  ros__parameters:
    schedule_file: speeds_0.7_1.2_1.8.yaml   # a path, or a file name under config/schedules
    publish_rate: 20.0                       # Hz, belt-speed commands and status
    max_speed: 3.0                           # m/s, stages faster than this are rejected
    autostart: true                          # false: wait for /treadmill/protocol/start
    start_delay: 0.0                         # s after launch before autostart (let others discover us)
    exit_on_finish: false                    # true: exit once the schedule has run to its end
