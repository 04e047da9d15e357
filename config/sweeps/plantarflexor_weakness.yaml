# Which belt speed keeps a patient with weak plantarflexors closest to normal step lengths?
# `treadgait sweep --config config/sweeps/plantarflexor_weakness.yaml --out DIR`: 3 strength
# levels of both legs' plantarflexors x 3 belt speeds = 9 treadmill predictions at the default
# mesh (config/gait.yaml). ROS parameter format; speeds m/s; factors multiply max_isometric_force.
treadgait_sweep:
  ros__parameters:
    belt_speeds: [0.8, 1.2, 1.6]           # tied belts; each within config/gait.yaml speed_limits
    surfaces: [treadmill]                  # treadmill (belt speed) and/or overground (walking speed)
    muscle_groups:                         # names for sets of muscles, usable where a muscle name is
      plantarflexors: [soleus_r, gastroc_r, soleus_l, gastroc_l]
    strength:                              # a grid axis per muscle or group
      plantarflexors: [1.0, 0.75, 0.5]
    settings: {}                           # overrides of config/gait.yaml (e.g. {intervals: 20})
    starts: 1                              # the first N starts of the strategy (cold and warm)
