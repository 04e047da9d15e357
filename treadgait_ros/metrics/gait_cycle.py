"""Curves over the gait cycle (0-100 %, from right heel strike), for figures and comparisons:
right hip, knee and ankle angles (deg) and right-foot vertical and horizontal GRF (BW)."""
from __future__ import annotations

import numpy as np

from treadgait_ros.metrics.comparison import rmse
from treadgait_ros.models.naming import value_path

ANGLES = ("hip_flexion_r", "knee_angle_r", "ankle_angle_r")
CURVES = ANGLES + ("vgrf_r", "hgrf_r")


def over_cycle(time: np.ndarray, values: np.ndarray, start: float, points: int = 101):
    """(percent of cycle (points,), values resampled from `start` (s) over one periodic stride)."""
    stride = time[-1] - time[0]
    pct = np.linspace(0.0, 100.0, points)
    t = time[0] + np.mod(start - time[0] + pct / 100.0 * stride, stride)
    return pct, np.interp(t, time, values)


def cycle_curves(model, result) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Curves of one GaitResult over its gait cycle: name -> (percent, values)."""
    stride = result.stride
    time = stride.time - stride.time[0]
    start = result.measures["heel_strike_r_s"]
    bw = model.weight
    curves = {name: over_cycle(time, np.rad2deg(stride[value_path(model, name)]), start)
              for name in ANGLES}
    curves["vgrf_r"] = over_cycle(time, result.outputs["grf_r"][:, 1] / bw, start)
    curves["hgrf_r"] = over_cycle(time, result.outputs["grf_r"][:, 0] / bw, start)
    return curves


def curve_rmse(model, a, b) -> dict[str, float]:
    """RMSE of each cycle curve between two GaitResults (deg for angles, BW for GRF)."""
    ca_, cb = cycle_curves(model, a), cycle_curves(model, b)
    return {name: rmse(ca_[name][1], cb[name][1]) for name in CURVES}
