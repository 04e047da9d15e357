# The paper's gait problem, laid over config/gait.yaml (only what it changes): Moco's 2D walking
# example's coordinate bounds and its cost, effort alone (sum |excitation|^3 + |lumbar control|^3 per
# distance), as the paper solved it. These were the defaults until 2026-12-22; the README's rows
# marked "paper_gait.yaml" were measured with them. `treadgait study` lays this file (config/
# study.yaml gait_config) so that it reproduces the paper; `predict --config paper_gait.yaml` too.
# Its solves are the quickest (50 intervals, cold: 270-310 IPOPT iterations, warm steps of 23 + 12),
# its gaits the furthest from people's: 38 of 52 measures within the human ranges, 6 of 13 speed
# trends the human way, first vertical GRF peak 1.56 BW at 1.2 m/s (README, "Human walking data").
# ROS parameter format. Angles deg, accelerations m/s^2.
treadgait_gait:
  ros__parameters:
    model_edits: []                                    # the bundled model as the paper solved it (rigid tendons, its contacts)
    bounds:                                            # Moco's example
      pelvis_tilt: [-20.0, -10.0]
      hip_flexion_l: [-10.0, 60.0]
      hip_flexion_r: [-10.0, 60.0]
      knee_angle_l: [-50.0, 0.0]
      knee_angle_r: [-50.0, 0.0]
      ankle_angle_l: [-15.0, 25.0]
      ankle_angle_r: [-15.0, 25.0]
    cost:
      joint_acceleration: 0.0
      metabolic_energy: 0.0
      trunk_stability: 0.0
    trunk_stability:
      limits: [2.4516625, 4.903325]                    # Ong et al. 2019's 0.25 g / 0.5 g (unused at weight 0)
      speed_exponent: 0.0
    acceptable_tolerance: 0.0                          # off: these descents converge
    strategy:
      coarse_stall_iterations: 0                       # off: these descents end
      warm_coarse_intervals: 10                        # two-level warm starts (config/gait.yaml)
    conditional_switch_width: 0.05                     # the models' own ramp (models/paths.SWITCH_WIDTH)
