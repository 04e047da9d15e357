"""Predictions at several speeds against human walking (metrics.human_comparison): each speed
and the reference motion's own speed predicted cold, as `treadgait predict` does, then every
measure people report compared with the bundled human data at that speed, the trends over the
requested speeds, the RMSE at the reference's speed against the reference motion, and the data kept aside."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from treadgait_ros.metrics.human_comparison import (compare, human_measures, human_thigh_extension,
                                                    reference_curves, rmse_to_reference, trends)
from treadgait_ros.metrics.human_reference import ASIDE, HumanWalking, fukuchi_subject, leg_length
from treadgait_ros.models.naming import value_path

HUMAN_REFERENCE = "Schwartz et al. 2008, J Biomech 41:1639 (data/human_walking/README.md)"
ASIDE_SPEED_GAP = 0.1   # m/s: a trial kept aside is compared with a prediction this close in speed


@dataclass
class Validation:
    """Results by speed (m/s, ascending): GaitResult, HumanAtSpeed, predicted measures; the
    reference motion's speed and curves; the report (JSON-ready)."""

    speeds: list
    results: dict
    humans: dict
    predicted: dict
    reference_speed: float
    reference: dict
    report: dict


def reference_speed(model, reference, structure) -> float:
    """Mean forward speed [m/s] of the reference motion: its forward travel over its duration."""
    x = np.asarray(reference.columns[value_path(model, structure.forward_coordinate)], dtype=float)
    return float((x[-1] - x[0]) / (reference.time[-1] - reference.time[0]))


def validate(service, speeds, kind, progress=None) -> Validation:
    """Predict at `speeds` [m/s] and at the reference's speed on surfaces of `kind`, and compare
    (module docstring). progress(label) -> an IPOPT progress callback, or None."""
    model, predictor = service.model, service.predictor
    v_ref = round(reference_speed(model, predictor.reference, predictor.structure), 3)
    all_speeds = sorted({float(v) for v in speeds} | {v_ref})
    surfaces = {v: service.surface(v, kind) for v in all_speeds}   # every speed checked before a solve
    human, legs = HumanWalking(), leg_length(model)
    results, humans, predicted = {}, {}, {}
    for v in all_speeds:
        results[v] = service.predict(surfaces[v], None, progress(f"{kind} {v:g} m/s") if progress else None)
        humans[v] = human.at_speed(v, legs)
        predicted[v] = human_measures(model, results[v])
    ref_curves = reference_curves(model, predictor.reference, predictor.structure)
    comparisons = {v: compare(predicted[v], humans[v]) for v in all_speeds}
    asked = sorted({float(v) for v in speeds})   # the trends: over the requested speeds only
    human_values = [{**{k: m for k, (m, _) in humans[v].measures.items()},
                     "peak_thigh_extension_deg": human_thigh_extension(humans[v])} for v in asked]
    report = {
        "surface": str(kind), "intervals": service.settings.intervals, "leg_length_m": legs,
        "model_file": str(service.settings.model_file),
        "model_edits": service.edits.as_dict() if service.edits else None,
        "human_reference": HUMAN_REFERENCE,
        "compared": sum(len(c) for c in comparisons.values()),
        "within": sum(c["within"] for cs in comparisons.values() for c in cs.values()),
        "speeds": [{"speed_mps": v, "dimensionless_speed": humans[v].dimensionless_speed,
                    "extrapolated": humans[v].extrapolated, "converged": bool(results[v].measures["converged"]),
                    "status": results[v].measures["status"], "iterations": results[v].measures["iterations"],
                    "objective": results[v].measures["objective"],
                    "active_bounds": results[v].measures.get("active_bounds", []),
                    "predicted": predicted[v], "comparison": comparisons[v]} for v in all_speeds],
        "trends": trends(asked, [predicted[v] for v in asked], human_values),
        "reference_rmse": {"speed_mps": v_ref, "rmse_deg": rmse_to_reference(model, results[v_ref], ref_curves)},
        "aside": _aside(predicted),
    }
    return Validation(all_speeds, results, humans, predicted, v_ref, ref_curves, report)


def _aside(predicted: dict) -> list[dict]:
    """Each measure of the data kept aside against the prediction at the nearest speed, for the
    trials within ASIDE_SPEED_GAP of one."""
    rows = []
    for trial in fukuchi_subject():
        v = trial["belt_speed_m_s"]
        nearest = min(predicted, key=lambda s: abs(s - v))
        if abs(nearest - v) > ASIDE_SPEED_GAP:
            continue
        rows += [{"speed_mps": v, "measure": name, "person": trial[column], "predicted": predicted[nearest][name],
                  "predicted_speed_mps": nearest} for name, column in ASIDE.items()]
    return rows
