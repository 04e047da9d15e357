# Numbers reported by the paper this project reproduces (Methods/Results of
# ../shared/paper/treadmill-predictive-gait.txt), for side-by-side reports. Data, not results.
treadmill_by_speed:          # measure -> {belt speed m/s: value}
  step_length_m: {0.7: 0.39, 1.8: 0.56}
  step_time_s: {0.7: 0.59, 1.8: 0.40}
  peak_vgrf_bw: {0.7: 1.08, 1.8: 1.95}
  peak_anterior_grf_bw: {0.7: 0.10, 1.8: 0.23}
  peak_hip_extension_deg: {0.7: 5.11, 1.8: 14.90}
  peak_ankle_plantarflexion_deg: {0.7: 0.62, 1.8: 15.01}
tracked_vs_predicted_1_2:    # RMSE at 1.2 m/s on the treadmill
  hip_deg: 5.50
  knee_deg: 6.46
  ankle_deg: 8.49
  vgrf_bw: 0.08
  hgrf_bw: 0.3
treadmill_vs_overground_1_2: # RMSE between speed-matched predictions
  hip_deg: 2.22
  knee_deg: 2.94
  ankle_deg: 3.16
  vgrf_bw: 0.37
  hgrf_bw: 0.09
  step_length_difference_m: 0.02
  step_time_difference_s: 0.03
block:
  rmse: {fall: 0.2, rotate: 4.0, translate: 0.04}    # m, deg, m
  fall_peak_vgrf_bw: 8.1
moco_example:                # settings of Moco's 2D walking example, on which the paper builds
  step_time_bounds_s: [0.4, 0.6]   # half-cycle duration; the paper's 0.59 s and 0.40 s sit on them
