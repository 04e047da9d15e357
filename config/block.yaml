# The block on a moving belt (paper, Methods: "Development and Validation of a Block Model").
# ROS parameter format. Lengths m, angles deg, times s, speeds m/s.
# Heights are of the block's centre above the belt surface (y = 0); 'rest' is the height at
# which the contact carries the block's weight (solved from the contact law); the model is
# treadgait_ros/data/block/block_on_belt.osim (contact sphere r = 0.1 m centred on the block's
# centre of mass, its lowest point at the middle of the base). All three motions ride the belt:
# the block starts at rest in the lab (fall, rotate) or on the belt (translate) and ends at rest
# on the belt, moving with it (speeds 'belt'), as Table 1's tx range [-0.5, 0] m implies.
# Where the paper's Tables 1 and 2 contradict each other or the 2 cm drop of its text, the
# values below keep the physics consistent; README ("Block study") says which and why.
treadgait_block:
  ros__parameters:
    model_file: block_on_belt.osim      # in treadgait_ros/data/block unless a path is given
    belt_speed: 1.2                     # belt moves posteriorly: half-space velocity -1.2 m/s
    scheme: hermite-simpson
    tolerance: 1.0e-6
    max_iterations: 3000
    tracking:
      state_weight: 1000.0              # per (m or rad)^2 s
      effort_weight: 0.001              # per control^2 s
    motions:
      fall:
        duration: 0.8                   # long enough to come to rest (contact damping ratio ~0.4)
        intervals: 100
        drop_height: 0.02               # sphere's lowest point above the belt at t = 0
        tracked: block_ty
        # tx range wider than Table 1's [-0.5, 0]: the belt carries the block ~0.85 m in 0.8 s
        bounds: {block_tx: [-1.0, 0.0], block_ty: [0.0, 0.2], block_rz: [0.0, 0.0]}
        initial: {block_tx: 0.0, block_rz: 0.0}      # block_ty from drop_height
        final: {block_rz: 0.0}                       # block_ty at rest within final_rest_tolerance
        final_rest_tolerance: 0.002
        initial_speeds: {block_tx: 0.0, block_ty: 0.0, block_rz: 0.0}
        final_speeds: {block_tx: belt, block_ty: 0.0, block_rz: 0.0}
      rotate:
        duration: 0.4
        intervals: 50
        start_angle: 10.0               # rotates clockwise from 10 deg to 0 deg on the sphere
        tracked: block_rz
        bounds: {block_tx: [-0.5, 0.0], block_ty: [0.0, 0.2], block_rz: [0.0, 10.0]}
        initial: {block_tx: 0.0, block_ty: rest, block_rz: 10.0}   # resting on the belt
        final: {block_rz: 0.0}
        initial_speeds: {block_tx: belt, block_ty: 0.0, block_rz: 0.0}
        final_speeds: {block_tx: belt, block_ty: 0.0, block_rz: 0.0}
      translate:
        intervals: 50
        distance: 0.5                   # travels with the belt from tx = 0 to tx = -0.5 m
        tracked: block_tx
        bounds: {block_tx: [-0.5, 0.0], block_ty: [0.08, 0.09], block_rz: [0.0, 0.0]}
        initial: {block_tx: 0.0, block_ty: rest, block_rz: 0.0}
        final: {block_tx: -0.5, block_ty: rest, block_rz: 0.0}
        # speeds relative to the belt surface are zero at both ends (the block rides the belt)
        initial_speeds: {block_tx: belt, block_ty: 0.0, block_rz: 0.0}
        final_speeds: {block_tx: belt, block_ty: 0.0, block_rz: 0.0}
