"""The files of `treadgait validate`: each speed's predict files in <surface>_<speed>/,
validation.json (everything), validation.csv (one row a speed and measure), validation.md (the
tables a person reads) and the figures curves_vs_human.png and trends_vs_human.png."""
from __future__ import annotations

import csv
import json
from pathlib import Path

from treadgait_ros.io.atomic import write_atomic
from treadgait_ros.io.gait_files import write_gait_result
from treadgait_ros.metrics.human_reference import fukuchi_subject
from treadgait_ros.models.edits import ModelEdits
from treadgait_ros.plotting.validation_figure import curves_figure, trends_figure
from treadgait_ros.studies.validation import Validation

PAPER_RMSE_DEG = {"hip_flexion_r": 5.5, "knee_angle_r": 6.5, "ankle_angle_r": 8.5}   # tracked vs predicted


def write_validation(out: Path, model, v: Validation) -> list[Path]:
    """Write a Validation (studies.validation) of `model` into the folder out; the paths."""
    out, report = Path(out), v.report
    paths = []
    for speed, result in v.results.items():
        paths += write_gait_result(result, out / f"{report['surface']}_{speed:g}")
    paths.append(curves_figure(model, [(s, v.results[s], v.humans[s]) for s in v.speeds], out / "curves_vs_human.png",
                               v.reference, v.reference_speed))
    paths.append(trends_figure(v.speeds, [v.predicted[s] for s in v.speeds], [v.humans[s] for s in v.speeds],
                               fukuchi_subject(), out / "trends_vs_human.png"))
    paths.append(write_atomic(out / "validation.json", json.dumps(report, indent=1, default=float)))
    rows = [[s["speed_mps"], name, c["predicted"], c["human_mean"], c["human_sd"], c["z"], c["within"]]
            for s in report["speeds"] for name, c in s["comparison"].items()]
    with (out / "validation.csv").open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["speed_mps", "measure", "predicted", "human_mean", "human_sd", "z", "within_2sd"])
        writer.writerows(rows)
    paths.append(out / "validation.csv")
    paths.append(write_atomic(out / "validation.md", _markdown(report)))
    return paths


def edits_summary(edits: dict) -> str:
    """The edits that change the model (ModelEdits.as_dict), in one line."""
    identity = ModelEdits().as_dict()
    changed = {k: v for k, v in edits.items() if v != identity[k]}
    return "; ".join(f"{k} {v}" for k, v in changed.items())


def _markdown(r: dict) -> str:
    lines = [f"# Validation against human walking ({r['surface']}, {r['intervals']} intervals)", "",
             f"Model: {r['model_file']}" + (f", edits {edits_summary(r['model_edits'])}" if r["model_edits"] else ", unedited")
             + ".", "",
             f"Human reference: {r['human_reference']}. Leg length of the model {r['leg_length_m']:.3f} m; "
             f"a measure is within the human range when |z| <= 2 (z = (predicted - mean) / SD).", "",
             f"Within range: {r['within']} of {r['compared']} comparisons.", ""]
    names = list(r["speeds"][0]["comparison"])
    lines += ["| measure | " + " | ".join(f"{s['speed_mps']:g} m/s: predicted / human (z)" for s in r["speeds"]) + " |",
              "| --- |" + " --- |" * len(r["speeds"])]
    for name in names:
        cells = []
        for s in r["speeds"]:
            c = s["comparison"][name]
            mark = "" if c["within"] else " **out**"
            cells.append(f"{c['predicted']:.3g} / {c['human_mean']:.3g} +- {c['human_sd']:.2g} ({c['z']:+.1f}){mark}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "| speed | status | iterations | objective | on bounds |", "| --- | --- | --- | --- | --- |"]
    lines += [f"| {s['speed_mps']:g} m/s | {s['status']} | {s['iterations']} | {s['objective']:.6g} | "
              f"{', '.join(s['active_bounds']) or 'none'} |" for s in r["speeds"]]
    lines += ["",
              "## Trends with speed", "",
              "| measure | predicted | human | same way |", "| --- | --- | --- | --- |"]
    for name, t in r["trends"].items():
        lines.append(f"| {name} | {_signs(t['predicted'])} | {_signs(t['human'])} | {'yes' if t['agree'] else '**no**'} |")
    ref = r["reference_rmse"]
    lines += ["", f"## The prediction at the reference's speed ({ref['speed_mps']:.3f} m/s) against the reference motion",
              "", "| angle | RMSE (deg) | paper, tracked vs predicted (deg) |", "| --- | --- | --- |"]
    for name, value in ref["rmse_deg"].items():
        lines.append(f"| {name} | {value:.1f} | {PAPER_RMSE_DEG[name]} |")
    lines += ["", "## Data kept aside (Fukuchi et al. 2018, one adult on a treadmill)", "",
              "| belt speed | measure | person | predicted (at speed) |", "| --- | --- | --- | --- |"]
    for row in r["aside"]:
        lines.append(f"| {row['speed_mps']:g} m/s | {row['measure']} | {row['person']:.3g} | "
                     f"{row['predicted']:.3g} ({row['predicted_speed_mps']:g} m/s) |")
    lines += ["", "Figures: curves_vs_human.png, trends_vs_human.png; each speed's predict files in its folder.", ""]
    return "\n".join(lines)


def _signs(signs: list) -> str:
    return " ".join({1: "up", -1: "down", 0: "flat"}[s] for s in signs)
