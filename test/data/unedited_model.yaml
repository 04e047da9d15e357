# Gait settings for the tests of the solver's strategy and of the nodes (test/conftest.py
# coarse_gait): config/gait.yaml on the bundled model unedited. The default model's compliant
# tendons about double a solve's time, and these tests are of the solver and the plumbing, not
# of the model; the default model is tested by test_gait, test_validation, test_heel_pads and
# test_tendon_compliance. ROS parameter format, laid over config/gait.yaml (--config, gait_config).
treadgait_gait:
  ros__parameters:
    model_edits: []
