# Model edits (treadgait_ros.models.ModelEdits.from_yaml): compliant tendons for the soleus and
# gastrocnemius of both legs (the Achilles tendon), at the .osim file's tendon strain at one
# normalized force (0.049, OpenSim's default). README, known limits: the tendon-compliance study
# (no target of issue #13 met). ROS parameter format.
model_edits:
  ros__parameters:
    compliant_tendons: [soleus_r, soleus_l, gastroc_r, gastroc_l]   # or [all]
