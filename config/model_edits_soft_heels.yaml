# Model edits (treadgait_ros.models.ModelEdits.from_yaml): the heel contacts half as stiff, as
# a shod heel is (heel pad and shoe midsole in series). ROS parameter format.
# Standing on one heel (608 N), the Hertz contact of the bundled model's 35 mm heel sphere
# sinks 8.6 mm at its stiffness (3.07e6 N/m^2) and 13.7 mm at half of it.
model_edits:
  ros__parameters:
    contact_stiffness_scale:     # SmoothSphereHalfSpaceForce stiffness x factor, by force name
      contactHeel_r: 0.5
      contactHeel_l: 0.5
