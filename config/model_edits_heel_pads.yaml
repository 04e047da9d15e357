# Model edits (treadgait_ros.models.ModelEdits.from_yaml): the foot contacts dissipate what heel
# pads dissipate. ROS parameter format. `--edits` repeats: the README's validated row applies
# config/model_edits_compliant_tendons.yaml, then this file.
# A free impact on a Hunt-Crossley contact loses a fraction of its energy set by dissipation x
# touch-down speed alone (test/test_heel_pads.py). Our gaits' heels touch down at 0.15-0.18 m/s
# at 1.2 m/s and 0.28-0.33 m/s at 1.8 m/s, where the bundled model's 2 s/m loses 41-64 %.
# Heel pads lose about 30 % in continuous cycling (Bennett & Ker 1990, J Anat 171:131: they
# return about 70 %, little changed by the loading frequency), about 33 % after 1 s of rest as
# in walking and about 48 % in isolated pendulum impacts (Ker 1996, J Exp Biol 199:1501).
# At 0.75 s/m (x 0.375) an impact at 0.3 m/s loses 33.5 % (at 0.15 m/s 19 %, at 0.33 m/s 36 %).
# The forefoot spheres get the same: the plantar pad under the metatarsal heads is the same kind
# of tissue. Measured with it (README, "Human walking data", 2026-12-24): the second vertical
# GRF peak rises with speed as people's does (1.06 / 1.15 / 1.16 BW at 0.7 / 1.2 / 1.8 m/s).
model_edits:
  ros__parameters:
    contact_dissipation_scale:   # SmoothSphereHalfSpaceForce dissipation x factor, by force name
      contactHeel_r: 0.375
      contactHeel_l: 0.375
      contactFront_r: 0.375
      contactFront_l: 0.375
