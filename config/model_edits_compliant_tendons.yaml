# Model edits (treadgait_ros.models.ModelEdits.from_yaml): every tendon compliant at the .osim file's
# strain at max isometric force (0.049), the Achilles tendon's (soleus and gastrocnemius) at 0.1:
# the triceps surae's series elasticity is much softer in vivo than its free tendon (Hof 1998, J
# Biomech 31:793), and modelling studies use 1-10 % (Uchida et al. 2016, PLoS ONE 11:e0150378;
# Orselli et al. 2017, J Biomech 60:227). With the default gait settings it lengthens the step at
# speed and makes peak plantarflexion rise with speed (README, "Human walking data"). ROS parameter format.
model_edits:
  ros__parameters:
    compliant_tendons: [all]
    tendon_strain: {soleus_r: 0.1, soleus_l: 0.1, gastroc_r: 0.1, gastroc_l: 0.1}
