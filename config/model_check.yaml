# `treadgait model-check` and test/test_model_vs_opensim.py: random states compared with OpenSim.
# ROS parameter format. Coordinates in rad or m (as in the .osim); speeds per second.
model_check:
  ros__parameters:
    states: 200
    seed: 0
    # Gait ranges (the Moco 2D walking example's bounds; pelvis_tx: one metre of travel).
    # Coordinates not listed are sampled over their .osim range.
    coordinate_ranges:
      pelvis_tilt: [-0.349066, -0.174533]   # -20 .. -10 deg
      pelvis_tx: [0.0, 1.0]
      pelvis_ty: [0.75, 1.25]
      hip_flexion_l: [-0.174533, 1.047198]  # -10 .. 60 deg
      hip_flexion_r: [-0.174533, 1.047198]
      knee_angle_l: [-0.872665, 0.0]        # -50 .. 0 deg
      knee_angle_r: [-0.872665, 0.0]
      ankle_angle_l: [-0.261799, 0.436332]  # -15 .. 25 deg
      ankle_angle_r: [-0.261799, 0.436332]
      lumbar: [0.0, 0.349066]               # 0 .. 20 deg
    max_rotational_speed: 6.0          # rad/s, speeds uniform in [-max, max]
    max_translational_speed: 2.0       # m/s
    max_rotational_acceleration: 60.0  # rad/s^2
    max_translational_acceleration: 20.0  # m/s^2
    activation_range: [0.01, 1.0]      # activations and excitations
    # Compliant tendons only: normalized tendon force [max isometric forces] and its rate [1/s].
    tendon_force_range: [0.02, 1.2]
    tendon_force_rate_range: [-5.0, 5.0]
    # The vertical coordinate is shifted so that the lowest contact sphere's indentation is
    # uniform in this range [m] (negative: above the half-space), putting contacts in play.
    indentation_range: [-0.005, 0.03]
    belt_velocity_range: [-2.0, 0.0]   # m/s, half-space velocity along ground x
