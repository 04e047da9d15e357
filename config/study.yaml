# `treadgait study`: the paper's runs (Methods, Results). ROS parameter format. Speeds m/s, times s.
# The gait problems themselves come from config/gait.yaml; these values replace or add to it.
treadgait_study:
  ros__parameters:
    belt_speeds: [0.7, 1.2, 1.8]        # slow, comfortable and fast belts of the paper
    comfortable_speed: 1.2              # one of belt_speeds: solved first (the others continue
                                        # from it), tracked vs predicted, and overground (Fig. 5)
    step_time_bounds: [0.4, 0.6]        # half-cycle bounds of Moco's 2D walking example, which the
                                        # paper used (its 0.59 s and 0.40 s sit on them)
