"""Predictions against human walking: the measures people report, z-scores, speed trends, and
the RMSE of a prediction against the bundled reference motion.

Units: m, s, steps/min, deg, body weights (BW), fractions of the gait cycle. Angles as people
report them: hip extension, knee flexion and ankle plantarflexion positive. A measure lies
within the human range when it is within 2 SD of the human mean at that speed.
"""
from __future__ import annotations

import numpy as np

from treadgait_ros.metrics.comparison import rmse
from treadgait_ros.metrics.gait_cycle import ANGLES, cycle_curves, over_cycle
from treadgait_ros.metrics.human_reference import HumanAtSpeed
from treadgait_ros.models.naming import value_path
from treadgait_ros.problems.gait_cycle import full_stride, reference_guess

WITHIN_SD = 2.0
FLAT = 0.01   # a change smaller than this fraction of the two values' mean magnitude is no change
# measures people report and their trend with speed (metrics.human_reference names them)
TRENDS = ("step_length_m", "step_time_s", "cadence_steps_per_min", "first_peak_vgrf_bw", "second_peak_vgrf_bw",
          "peak_posterior_grf_bw", "peak_anterior_grf_bw", "peak_hip_extension_deg", "peak_thigh_extension_deg",
          "peak_ankle_plantarflexion_deg", "peak_knee_flexion_deg", "stance_fraction", "double_support_fraction")


def human_measures(model, result) -> dict:
    """The measures people report, of one GaitResult (symmetric gait: the left foot is the right
    half a cycle later; its foot on the ground where the vertical GRF exceeds the settings'
    grf_threshold, as in its measures)."""
    m = result.measures
    curves = cycle_curves(model, result)
    pct, vgrf = curves["vgrf_r"]
    # stance and double support from the threshold crossings' times (metrics.asymmetry), not
    # from the curves' 1 % grid: a grid point of double support is 0.02 of the cycle, about one
    # human SD
    stance = m["stance_time_r_s"] / m["stride_time_s"]
    first = pct <= 50.0 * stance
    loaded = pct <= 100.0 * stance
    return {"step_length_m": m["step_length_m"], "step_time_s": m["step_time_s"],
            "cadence_steps_per_min": 60.0 / m["step_time_s"],
            "peak_hip_extension_deg": m["peak_hip_extension_deg"],
            "peak_thigh_extension_deg": m["peak_thigh_extension_deg"],
            "peak_knee_flexion_deg": m["peak_knee_flexion_deg"],
            "knee_flexion_at_contact_deg": float(-curves["knee_angle_r"][1][0]),
            "peak_ankle_plantarflexion_deg": m["peak_ankle_plantarflexion_deg"],
            "first_peak_vgrf_bw": float(vgrf[first].max()),
            "second_peak_vgrf_bw": float(vgrf[loaded & ~first].max()) if (loaded & ~first).any() else float("nan"),
            "peak_posterior_grf_bw": m["peak_posterior_grf_bw"], "peak_anterior_grf_bw": m["peak_anterior_grf_bw"],
            "stance_fraction": float(stance), "double_support_fraction": 2.0 * m["double_support_r_s"] / m["stride_time_s"]}


def human_thigh_extension(human: HumanAtSpeed) -> float:
    """Peak thigh extension [deg] of the human mean curves: hip flexion plus the model-signed
    pelvis tilt (clinical anterior tilt is negative there), negated at its minimum."""
    hip, tilt = human.curves["hip_flexion_r"][1], human.curves["pelvis_tilt"][1]
    return float(-(hip + tilt).min())


def compare(predicted: dict, human: HumanAtSpeed) -> dict:
    """Per measure with a human value: predicted, human mean and SD, z = (predicted - mean) / SD
    and whether |z| <= WITHIN_SD."""
    out = {}
    for name, (mean, sd) in human.measures.items():
        if name not in predicted:
            continue
        z = (predicted[name] - mean) / sd if sd > 0 else float("nan")
        out[name] = {"predicted": float(predicted[name]), "human_mean": mean, "human_sd": sd,
                     "z": float(z), "within": bool(abs(z) <= WITHIN_SD)}
    return out


def trends(speeds, predicted: list[dict], human: list[dict]) -> dict:
    """Per measure of TRENDS with finite values: the sign (+1, 0, -1) of each change from one
    speed to the next (speeds ascending; 0 when smaller than FLAT of the values), predicted
    and human, and whether every sign agrees."""
    order = np.argsort(speeds)
    out = {}
    for name in TRENDS:
        if not all(name in p for p in predicted) or not all(name in h for h in human):
            continue
        ours, theirs = ([values[i][name] for i in order] for values in (predicted, human))
        if not np.all(np.isfinite(ours + theirs)):
            continue
        ours, theirs = _signs(ours), _signs(theirs)
        out[name] = {"predicted": ours, "human": theirs, "agree": ours == theirs}
    return out


def _signs(values: list) -> list[int]:
    """+1, 0 or -1 for each change between consecutive values (0: within FLAT of their size)."""
    out = []
    for a, b in zip(values, values[1:]):
        size = 0.5 * (abs(a) + abs(b))
        out.append(0 if abs(b - a) <= FLAT * size else int(np.sign(b - a)))
    return out


def reference_curves(model, reference, structure) -> dict:
    """Right hip, knee and ankle angles [deg] of the reference half cycle over a full gait
    cycle (the half cycle and its mirror), from its first sample, as metrics.gait_cycle lays
    them out: name -> (percent, values)."""
    stride = full_stride(reference_guess(model, reference, structure, treadmill=False), model, structure)
    time = stride.time - stride.time[0]
    return {name: over_cycle(time, np.rad2deg(stride[value_path(model, name)]), 0.0) for name in ANGLES}


def rmse_to_reference(model, result, reference: dict) -> dict:
    """RMSE [deg] of each right joint angle of a GaitResult over its cycle against reference
    curves (reference_curves)."""
    curves = cycle_curves(model, result)
    return {name: rmse(curves[name][1], reference[name][1]) for name in ANGLES}
