# `treadgait study`: the paper's runs (Methods, Results). ROS parameter format. Speeds m/s, times s.
# The gait problems come from config/gait.yaml with the files of gait_config laid over it; these
# values replace or add to those.
treadgait_study:
  ros__parameters:
    gait_config: [paper_gait.yaml]      # gait settings files laid over config/gait.yaml in order (a path, or a
                                        # file of config/): the paper's bounds and cost, so that it reproduces the paper
    belt_speeds: [0.7, 1.2, 1.8]        # slow, comfortable and fast belts of the paper
    comfortable_speed: 1.2              # one of belt_speeds: solved first (the others continue
                                        # from it), tracked vs predicted, and overground (Fig. 5)
    step_time_bounds: [0.4, 0.6]        # half-cycle bounds of Moco's 2D walking example, which the
                                        # paper used (its 0.59 s and 0.40 s sit on them)
    warm_max_iterations: 400            # a speed warm-started from its neighbour is given up for a cold start
                                        # after this many IPOPT iterations (its phases together). From 1.2 m/s at
                                        # 50 intervals: on gait.yaml's bounds 0.7 and 1.8 converged in 119 and 147;
                                        # on these, 1.8 stopped at 1500 and was then polished to an optimum 60 %
                                        # costlier than its cold one (0.0569 against 0.0355, 2026-12-18)
