"""Measures of a block motion: predicted vs tracked RMSE and vertical GRF in body weights."""
from __future__ import annotations

import numpy as np

from treadgait_ros.metrics.comparison import rmse
from treadgait_ros.models.naming import value_path

ROTATIONAL = {"block_rz"}


def block_measures(model, motion, tracked, predicted, grf, body_weight) -> dict:
    """converged, rmse (m, or deg for rotations), peak and final vertical GRF (body weights),
    iterations and solve time of both stages. grf: (n, 3) N on the predicted mesh."""
    name = value_path(model, motion.tracked)
    track_on_pred = np.interp(predicted.time, tracked.time, tracked[name])
    scale = np.rad2deg(1.0) if motion.tracked in ROTATIONAL else 1.0
    vgrf = np.asarray(grf)[:, 1] / body_weight
    return {
        "converged": bool(tracked.success and predicted.success),
        "rmse": rmse(predicted[name] * scale, track_on_pred * scale),
        "rmse_unit": "deg" if motion.tracked in ROTATIONAL else "m",
        "peak_vgrf_bw": float(vgrf.max()),
        "final_vgrf_bw": float(vgrf[-1]),
        "iterations": int(predicted.iterations),
        "solve_time_s": float(predicted.solve_time_s),
        "status": predicted.status,
        "tracking_converged": bool(tracked.success),
        "tracking_iterations": int(tracked.iterations),
        "tracking_solve_time_s": float(tracked.solve_time_s),
        "objective": float(predicted.objective),
    }
