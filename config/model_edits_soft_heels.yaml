# Model edits (treadgait_ros.models.ModelEdits.from_yaml): the heel contacts half as stiff
# (README, known limits: the heel-strike contact study). ROS parameter format.
# Standing on one heel (608 N), the Hertz contact of the bundled model's 35 mm heel sphere
# sinks 17.2 mm at its stiffness (3.07e6 N/m^2) and 27.2 mm at half of it.
model_edits:
  ros__parameters:
    contact_stiffness_scale:     # SmoothSphereHalfSpaceForce stiffness x factor, by force name
      contactHeel_r: 0.5
      contactHeel_l: 0.5
