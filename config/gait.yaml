# Predictive gait on a treadmill and overground (paper, Fig. 2b; ../shared notes on the formulation).
# The defaults are the settings and the model that bring predictions closest to human walking, as
# measured (README, "Human walking data"): the bundled model with compliant tendons and heel-pad
# contacts (model_edits), anatomical coordinate ranges, effort + metabolic energy + trunk stability +
# joint accelerations per distance. config/paper_gait.yaml, laid over this file, is the paper's own
# problem (the bundled model unedited, Moco's 2D example's bounds and effort alone; `treadgait study`
# lays it). `treadgait validate`, 50 intervals, treadmill, cold (2026-12-24, with these model_edits):
# 44 of 52 measures within the bundled human ranges, 10 of 13 speed trends the human way (the five
# the realism issue names all), RMSE to the reference motion hip / knee / ankle 6.1 / 5.1 / 3.8 deg
# (the paper 5.5 / 6.5 / 8.5), first vertical GRF peak 1.27 BW at 1.2 m/s, step 0.631 -> 0.770 m from
# 1.2 to 1.8 m/s (+22 %) at 140 steps a minute at 1.8 m/s. Without model_edits (2026-12-21): 44 of
# 52, 11 of 13, 5.0 / 2.9 / 2.3 deg, 0.613 -> 0.710 m at 152 a minute; paper_gait.yaml: 38, 6.
# ROS parameter format. Angles deg, lengths m, times s, speeds m/s.
treadgait_gait:
  ros__parameters:
    model_file: moco2d/2D_gait.osim                    # in treadgait_ros/data unless a path is given
    model_edits:                                       # model edits YAMLs applied to it in order (in config/ unless a path
      - model_edits_compliant_tendons.yaml             # is given; `--edits` adds more, `model_edits: []` in a --config file
      - model_edits_heel_pads.yaml                     # leaves the bundled model as it is): compliant tendons, the Achilles
                                                       # tendon's strain 0.1 (a longer step at speed); foot contacts that
                                                       # dissipate what heel pads do (the second vertical GRF peak rises with
                                                       # speed as people's). README, "Human walking data"
    reference_file: moco2d/referenceCoordinates.sto    # half a gait cycle, from Falisse et al. 2019
    scheme: radau                                      # Radau IIA, 3 points an interval: damps contact chatter
    intervals: 50
    tolerance: 1.0e-4
    constraint_tolerance: 1.0e-4
    acceptable_tolerance: 2.0e-3                       # IPOPT's acceptable level (0: off): stop once the NLP error has
    acceptable_iterations: 15                          # stayed under it this many iterations in a row (constraints and
                                                       # complementarity as tight as a full solve's): ends the cycles in
                                                       # which these costs' solves stalled. Before joint_acceleration,
                                                       # `validate` cold 0.7 / 1.2 / 1.326 / 1.8 m/s in 705 / 429 / 494 /
                                                       # 572 iterations, 1017 s (off: 660 / 721 / 477 / 1848 and 2636 s),
                                                       # objectives within 0.06 % (2026-12-21)
    max_iterations: 1500
    speed_limits: [0.5, 2.0]                           # admissible walking / belt speeds (each belt of split belts)
    grade_limits: [-15.0, 15.0]                        # admissible treadmill grades, deg, uphill positive
    step_time_bounds: [0.25, 0.8]                      # half-cycle duration of a prediction (s); config/study.yaml has the paper's
    effort_exponent: 3
    cost:                                              # predictive objective: weight x integral over the half cycle / distance (m)
      effort: 1.0                                      # sum |excitation|^3 + |lumbar control|^3 (Moco's 2D example, the paper)
      joint_acceleration: 2.0e-5                       # sum of squared accelerations, (rad/s^2)^2: Falisse et al. 2019 weigh
                                                       # one; steps and cadence within people's at every speed, RMSE to the
                                                       # reference 4.3 / 3.3 / 2.2 deg (without: 11.4 / 8.6 / 6.6); 5e-5 moved
                                                       # the step < 0.5 %
      activation_rate: 0.0                             # sum of squared activation rates, 1/s^2
      metabolic_energy: 0.1                            # muscles' metabolic rate per body mass, W/kg: Bhargava et al. 2004
                                                       # (J Biomech 37:81), smoothed as OpenSim's (models/metabolics.py);
                                                       # beside effort 1: longer, slower steps
      passive_torque: 0.0                              # sum of squared passive joint torques, (N m)^2 (Falisse et al. 2019
                                                       # weigh them); needs passive_torques.enabled
      trunk_stability: 1.0                             # squared excess of the trunk's acceleration over trunk_stability.limits,
                                                       # (m/s^2)^2: Ong et al. 2019 (PLoS Comput Biol 15:e1006993) weigh head
                                                       # accelerations beyond 0.25 g / 0.5 g (here the head rides the trunk):
                                                       # a softer landing
    trunk_stability:
      body: torso                                      # its centre of mass (from the model file)
      limits: [2.4516625, 2.4516625]                   # m/s^2, horizontal / vertical (ground; on a grade the belt's): 0.25 g
                                                       # both ways; Ong et al.'s vertical 0.5 g left the first vGRF peak at
                                                       # 1.52 BW at 1.2 m/s (0.25 g: 1.27 BW)
      reference_speed: 1.2                             # m/s: the limits hold as given at this speed, and scale as (speed /
      speed_exponent: 2.0                              # reference_speed)^speed_exponent elsewhere (0: at every speed; 2: as
                                                       # v^2 / leg length, the accelerations of geometrically similar gaits:
                                                       # 0.085 g at 0.7, 0.56 g at 1.8 m/s). `validate` cold (2026-12-21): 44
                                                       # of 52 within, 11 of 13 trends, step 0.613 -> 0.710 m (+16 %), 152 steps
                                                       # a minute at 1.8 m/s (0: 41, 9, 0.613 -> 0.689 m, 157)
    passive_torques:                                   # ligament-like torques at the ends of joint ranges plus damping, added to the
                                                       # dynamics of every gait problem (models/passive_torques.py): Anderson 1999
                                                       # (PhD thesis, table G.2) as used by Falisse et al. 2019 (J R Soc Interface
                                                       # 16:20190402). k: [k1 N m, k2 1/rad, k3 N m, k4 1/rad], range: [lower, upper] rad
      enabled: false
      damping: 0.1                                     # N m s/rad (Falisse et al. 2019)
      joints:                                          # <joint> applies to <joint>_l and <joint>_r
        hip_flexion: {k: [-2.44, 5.05, 1.51, -21.88], range: [-0.6981, 1.81]}
        knee_angle: {k: [-6.09, 33.94, 11.03, -11.33], range: [-2.4, 0.13]}
        ankle_angle: {k: [-2.03, 38.11, 0.18, -12.12], range: [-0.74, 0.52]}
    tracking:
      coordinate_weight: 10.0                          # per rad^2 (m^2) s
      activation_weight: 1.0                           # per activation^2 s
      lumbar_weight: 1.0e-4                            # per (N m)^2 s
    residual_scale:                                    # divides the dynamics residual rows
      rotational: 100.0                                # N m
      translational: 600.0                             # N
    bounds:                                            # coordinate value bounds: hip, knee, ankle the normal passive ranges of
                                                       # motion (American Academy of Orthopaedic Surgeons, Joint Motion: Method
                                                       # of Measuring and Recording, 1965); pelvis tilt the bundled walking
                                                       # data's mean +- 3 SD at every speed; pelvis translations and lumbar as
                                                       # Moco's example (config/paper_gait.yaml has its others)
      pelvis_tilt: [-35.0, 5.0]
      pelvis_tx: [-5.0, 5.0]
      pelvis_ty: [0.75, 1.25]
      hip_flexion_l: [-30.0, 120.0]
      hip_flexion_r: [-30.0, 120.0]
      knee_angle_l: [-135.0, 0.0]
      knee_angle_r: [-135.0, 0.0]
      ankle_angle_l: [-50.0, 20.0]
      ankle_angle_r: [-50.0, 20.0]
      lumbar: [0.0, 20.0]
    speed_bound: 20.0                                  # |coordinate speed| in rad/s or m/s
    strategy:                                          # how a prediction looks for its optimum (problems/gait_strategy.py)
      starts: [reference_limited_memory]               # cold: each a prediction; the lowest converged objective is kept.
                                                       # Origins reference / tracking / perturbed, descent exact or
                                                       # <origin>_limited_memory (problems/gait_strategy.py)
      seed: 0                                          # the k-th perturbed start of a list draws from seed + k
      perturbation_deg: 3.0                            # rms of a perturbed start's offset of each joint angle from the reference
      limited_memory_iterations: 150                   # cap of a limited-memory descent; the exact polish starts from its last point
      polish_mu_init: 1.0e-7                           # IPOPT's first barrier parameter of that polish (and of an exact descent
                                                       # from a neighbour's optimum with its multipliers): small keeps it in the basin
                                                       # (1.2 m/s: 1e-4 -> 0.0363, 1e-6 -> 0.0162, 1e-7 -> 0.0137)
      coarse_intervals: 20                             # cold starts (tracking and every start) are solved on this mesh, and each
                                                       # optimum is interpolated onto `intervals` and refined there with the exact
                                                       # Hessian (0, or not below `intervals`: solved on `intervals` itself).
                                                       # config/paper_gait.yaml, 50 intervals, 2026-12-18: 0.7 / 1.2 / 1.8 m/s reach 0.003973 / 0.013460 /
                                                       # 0.032019 (directly on 50: 0.004169 / 0.013700 / 0.032173) in 11 / 25 / 15
                                                       # refining iterations; from 15 or 12 intervals up to 1.6 % costlier
      coarse_stall_iterations: 100                     # > 0: a cold start's exact descent on that mesh stops once its lowest
                                                       # feasible objective has not fallen by 1e-4 of itself for this many
                                                       # iterations (status Stopped_Stalled), and is refined from there
                                                       # (gait_strategy.StallWatch; 0: off). The 20-interval searches at 1.326
                                                       # and 1.8 m/s cycled to their 1500-iteration limit within 0.1 % of their
                                                       # objective; `validate` cold (2026-12-21, before the exact finish): 535 /
                                                       # 287 / 499 / 937 iterations at 0.7 / 1.2 / 1.326 / 1.8 m/s (off: 535 /
                                                       # 287 / 1807 / 1742), objectives the same / the same / 0.9 % / 0.6 % lower
      warm_stall_iterations: 100                       # > 0: a warm start's descent with convexified cost Hessians that has
                                                       # not lowered its feasible objective by 1e-4 of itself for this many
                                                       # iterations hands over to the exact finish (exact_finish_tolerance)
                                                       # as if it had reached that NLP error (its IPOPT run's status then
                                                       # Stopped_Stalled; 0: off). The planner's 1.2 -> 1.8 m/s step cycled
                                                       # feasible past 525 iterations (2026-12-22), its NLP error above 2e-3.
                                                       # Its iterates count as feasible up to exact_finish_tolerance
      warm_stall_fall: 1.0e-3                          # progress of that descent: a fall by this fraction of its lowest objective
                                                       # (1e-4 at first: the demo's 1.2 -> 1.8 m/s step took 358 iterations, 1e-3
                                                       # 266, the same optimum; README, "warm_stall_fall")
      refine_mu_init: 1.0e-8                           # IPOPT's first barrier parameter of that refinement (no multipliers carry
                                                       # over a mesh change). 1.2 m/s from 20 intervals: 1e-7 -> 0.013715,
                                                       # 3e-8 -> 0.013515, 1e-8 -> 0.013460, 1e-9 -> 0.013437 (56 iterations);
                                                       # 0.7 m/s: 1e-6 -> 0.00664, 1e-8 -> 0.003973
      warm_coarse_intervals: 0                         # > 0: a warm start (a guess with the multipliers of its optimum and of
                                                       # that optimum on this mesh, as every prediction's result carries) is first
                                                       # solved on this mesh; the change from the guess's coarse optimum is
                                                       # added to the full-mesh start, which then converges in fewer iterations
                                                       # (problems/gait_strategy.two_level_descend). 0 (off) here: on 10
                                                       # intervals these costs' optima do not converge (1.8 m/s: 1500 iterations
                                                       # at infeasibility 6e-4). config/paper_gait.yaml has 10: 1.2 -> 1.3 m/s,
                                                       # 50 intervals (2026-12-21): 23 coarse + 12 full-mesh iterations, 2.9 s,
                                                       # against 25 full-mesh ones, 3.6 s, the same optimum; with 20 intervals
                                                       # 27 + 11 (no faster), with 6, 138 + 72
      transition_mu_init: 1.0e-7                       # IPOPT's first barrier parameter of a transition's descent from its guess
                                                       # (0.7 -> 1.2 m/s over 2 s, 50 intervals, 2026-12-18): IPOPT's default 0.1
                                                       # -> 0.093512 in 249 iterations, 1e-4 -> 0.093435 in 247, 1e-6 -> 0.021231
                                                       # in 182, 1e-7 -> 0.010603 in 112, 1e-8 -> 0.009401 in 163
      warm_starts: [guess]                             # from a given guess (--guess, the planner's neighbour): the exact descent
                                                       # from the neighbour's optimum, time-scaled to the new speed, with its
                                                       # multipliers and polish_mu_init. paper_gait.yaml, from 1.2 m/s (50 intervals, 2026-12-17):
                                                       # 1.3 in 30 iterations, 0.7 in 119, 1.8 in 147, each at the cold optimum
                                                       # (+0.002 %, 0.000 %, +0.15 %); guess_limited_memory took 150 + 31 at 1.3
                                                       # A guess whose multipliers do not fit (another mesh, edit or layout) is
                                                       # kept where it is, also at polish_mu_init (gait_strategy.near_start): 1.3 /
                                                       # 1.8 / 0.7 m/s in 34 / 100 / 53 iterations to 0.015564 / 0.033836 / 0.004365,
                                                       # where IPOPT's defaults reached 0.0413 / 0.0584 / 0.0251 (2026-12-21)
      split_start: guess                               # split belts: descent from the full stride of the tied gait at the belts'
                                                       # mean speed (guess: exact; guess_limited_memory: limited memory first)
      split_steps: 2                                   # ... in this many solves, the belts moved apart in equal steps (0.5 / 1.0 m/s,
                                                       # 50 intervals: one step 0.0091, the fast foot barely landing; two 0.0039)
      solve_frame: overground                          # tracking and starts are solved in this frame, the optimum moved into the
                                                       # requested one and polished there (one frame for both surfaces: one optimum)
      convexified_costs: [metabolic_energy, trunk_stability]   # terms whose second derivative enters IPOPT's Hessian
                                                       # projected onto the PSD matrices at each point (first-order optimality
                                                       # unchanged). 50 intervals, 2026-12-21 (fixed trunk limits, before
                                                       # joint_acceleration), cold at 0.7 / 1.2 / 1.326 / 1.8 m/s: 0.1795 / 0.2071 /
                                                       # 0.2243 / 0.3099 in 660 / 721 / 477 / 1848 iterations (exact: 0.1915 /
                                                       # 0.2297 / 0.2475 / 0.3571 in 1057 / 437 / 452 / 577). No effect at weight 0
      exact_finish_tolerance: 2.0e-3                   # a descent with those convexified Hessians stops once IPOPT's NLP error is
                                                       # under this, and finishes with the exact Hessian from its primal-dual point
                                                       # at polish_mu_init (if that fails, the convexified descent resumes there):
                                                       # near the optimum the projected Hessian is no Newton step, and descents
                                                       # cycled there (collocation/solver.SolverOptions; 0: off). `validate` cold
                                                       # (2026-12-21, fixed trunk limits): 546 / 295 / 297 / 444 iterations at
                                                       # 0.7 / 1.2 / 1.326 / 1.8 m/s, 645 s (off: 535 / 287 / 499 / 937, 1275 s),
                                                       # objectives +0.14 / +0.13 / -0.02 / +0.01 %; warm from 1.2 m/s to 1.3 / 1.8 /
                                                       # 0.7 in 52 / 248 / 207 (off: 79 / 420 / 212). No effect on paper_gait.yaml's
                                                       # problems: their convexified terms have weight 0
    grf_threshold: 20.0                                # N, vertical GRF above which a foot is on the ground
    conditional_switch_width: 0.1                      # rad (m): tanh ramp over which a conditional path point switches (models/
                                                       # paths.py): muscle forces within 0.7 % of OpenSim in 200 random states at
                                                       # 0.05 (the models' own default, config/paper_gait.yaml's), 1.1 % at 0.1.
                                                       # With anatomical bounds (hip to 47 deg, past the psoas switch at 45) the
                                                       # warm 1.2 -> 1.3 m/s descent cycled at 0.05 (1653 iterations; 26 at 0.1,
                                                       # 2026-12-21). With these settings and the exact finish (2026-12-22, one
                                                       # thread): `validate` cold at 0.05 reaches the same optima (within 0.03 %,
                                                       # the same 44 of 52 within) in 470 / 290 / 298 / 469 iterations at 0.7 /
                                                       # 1.2 / 1.326 / 1.8 m/s (0.1: 494 / 281 / 281 / 252); warm from 1.2 m/s
                                                       # to 1.3 / 1.8 m/s in 54 / 478 (0.1: 33 / 318). The tracking problem on 8
                                                       # intervals converges at 0.05 (110), not at 0.1 (1500); on 20, 89
