# Model edits (treadgait_ros.models.ModelEdits.from_yaml): a weak right plantarflexor
# group and a 10 % heavier body. ROS parameter format.
model_edits:
  ros__parameters:
    mass_scale: 1.1              # every body's mass and inertia x 1.1 (62 kg -> 68.2 kg)
    muscle_force_scale:          # max_isometric_force x factor, by muscle name
      soleus_r: 0.5
      gastroc_r: 0.5
