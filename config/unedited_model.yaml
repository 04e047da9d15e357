# config/gait.yaml on the bundled model unedited (model_edits: []): the live demo's planner
# (scripts/demo_ros.sh, GAIT_CONFIG) and the tests of the solver's strategy and of the nodes
# (test/conftest.py coarse_gait). The default model's compliant tendons about double a coarse
# solve, and its cold 0.7 m/s gait at 50 intervals did not finish in the demo's 600 s (2026-12-24;
# this model's: 164.5 s on 2026-12-22). The default model is tested by
# test_gait, test_validation, test_heel_pads and test_tendon_compliance. ROS parameter format,
# laid over config/gait.yaml (--config, the nodes' gait_config).
treadgait_gait:
  ros__parameters:
    model_edits: []
