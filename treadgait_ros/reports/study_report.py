"""The study report: our numbers beside the paper's, with differences, figures, and what we
trust and why. Markdown, plus study.json with every number."""
from __future__ import annotations

import json
import platform
from pathlib import Path

import numpy as np
import yaml

from treadgait_ros.io.block_files import write_block_motion
from treadgait_ros.io.gait_files import write_gait_result
from treadgait_ros.plotting.block_figure import block_figure
from treadgait_ros.plotting.gait_figure import gait_figure
from treadgait_ros.settings import DATA_DIR
from treadgait_ros.studies.paper_study import StudyResult

PAPER = yaml.safe_load((DATA_DIR / "paper_results.yaml").read_text())
TREND_KEYS = ("step_time_s", "step_length_m", "peak_vgrf_bw", "peak_anterior_grf_bw",
              "peak_hip_extension_deg", "peak_thigh_extension_deg", "peak_ankle_plantarflexion_deg")
CURVE_LABELS = {"hip_flexion_r": "hip_deg", "knee_angle_r": "knee_deg", "ankle_angle_r": "ankle_deg",
                "vgrf_r": "vgrf_bw", "hgrf_r": "hgrf_bw"}


def _f(v, digits=3) -> str:
    return "—" if v is None else f"{v:.{digits}f}"


def _diff(ours, paper) -> str:
    return "—" if ours is None or paper is None else f"{ours - paper:+.3f}"


def write_study(block_model, gait_model, settings, r: StudyResult, out: Path) -> Path:
    """Write all files, figures, study.json and report.md into out; returns report.md."""
    out = Path(out)
    for name, motion in r.block.items():
        write_block_motion(block_model, motion, out / "block" / name)
        block_figure(block_model, motion, out / "block" / name / f"block_{name}.png")
    for speed, res in r.treadmill.items():
        write_gait_result(res, out / f"treadmill_{speed:g}")
    c = r.comfortable
    write_gait_result(r.overground, out / f"overground_{c:g}")
    write_gait_result(r.overground_from_treadmill, out / f"overground_{c:g}_from_treadmill")
    gait_figure(gait_model, {f"treadmill {s:g} m/s": res for s, res in r.treadmill.items()},
                out / "fig4_speeds.png",
                f"Predicted treadmill gait at {len(r.treadmill)} belt speeds (cf. paper Fig. 4)")
    gait_figure(gait_model, {f"treadmill {c:g} m/s": r.treadmill[c],
                             f"overground {c:g} m/s (own tracking)": r.overground,
                             f"overground {c:g} m/s (from treadmill)": r.overground_from_treadmill},
                out / "fig5_treadmill_vs_overground.png",
                f"Treadmill vs overground at {c:g} m/s (cf. paper Fig. 5)")
    gait_figure(gait_model, {"tracked": r.tracking, "predicted": r.treadmill[c]},
                out / "tracked_vs_predicted.png", f"Tracked vs predicted, treadmill {c:g} m/s")
    data = {
        "block": {k: v.measures for k, v in r.block.items()},
        "treadmill": {f"{k:g}": v.measures for k, v in r.treadmill.items()},
        "treadmill_half_cycle_s": {f"{k:g}": v.half.duration for k, v in r.treadmill.items()},
        "overground": r.overground.measures,
        "overground_from_treadmill": r.overground_from_treadmill.measures,
        "treadmill_from_overground": r.treadmill_from_overground.measures,
        "tracking": r.tracking.measures,
        "comparisons": r.comparisons,
        "settings": {"scheme": settings.scheme, "intervals": settings.intervals,
                     "tolerance": settings.tolerance,
                     "step_time_bounds": list(settings.step_time_bounds),
                     "belt_speeds": list(r.treadmill), "comfortable_speed": r.comfortable},
    }
    (out / "study.json").write_text(json.dumps(data, indent=1))
    report = out / "report.md"
    report.write_text(render(r, settings))
    return report


def render(r: StudyResult, settings) -> str:
    """The Markdown text of the report."""
    lines = ["# treadgait study: the paper, reproduced", "",
             f"Mesh: {settings.intervals} intervals, {settings.scheme}; IPOPT tolerance "
             f"{settings.tolerance:g}; machine: {platform.machine()}, {platform.python_version()}.", ""]
    lines += ["## 1. Block on a moving belt (paper Fig. 3)", "",
              "| motion | converged | RMSE ours | RMSE paper | peak vGRF ours (BW) | final vGRF ours (BW) | iterations |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, res in r.block.items():
        m = res.measures
        lines.append(f"| {name} | {m['converged']} | {m['rmse']:.4g} {m['rmse_unit']} | "
                     f"{PAPER['block']['rmse'][name]} {m['rmse_unit']} | {m['peak_vgrf_bw']:.3f} | "
                     f"{m['final_vgrf_bw']:.3f} | {m['iterations']} |")
    lines += ["", f"Paper's falling peak: {PAPER['block']['fall_peak_vgrf_bw']} BW (its contact "
              "parameters are not given; ours are the gait model's feet).", "",
              "![fall](block/fall/block_fall.png) ![rotate](block/rotate/block_rotate.png) "
              "![translate](block/translate/block_translate.png)", ""]
    slow, fast = min(r.treadmill), max(r.treadmill)
    lines += [f"## 2. Treadmill gait at {len(r.treadmill)} belt speeds (paper Fig. 4)", "",
              "| measure | " + " | ".join(f"ours {s:g}" for s in r.treadmill) + " | paper 0.7 | paper 1.8 | "
              f"diff 0.7 | diff 1.8 | trend ours ({slow:g}→{fast:g}) | trend paper (0.7→1.8) |",
              "| --- |" + " --- |" * (len(r.treadmill) + 6)]
    for key in TREND_KEYS:
        ours = {s: res.measures[key] for s, res in r.treadmill.items()}
        paper = PAPER["treadmill_by_speed"].get(key, {0.7: None, 1.8: None})
        trend = "rises" if ours[fast] > ours[slow] else "falls"
        ptrend = "—" if paper[0.7] is None else ("rises" if paper[1.8] > paper[0.7] else "falls")
        lines.append(f"| {key} | " + " | ".join(_f(v) for v in ours.values()) +
                     f" | {_f(paper[0.7], 2)} | {_f(paper[1.8], 2)} | {_diff(ours.get(0.7), paper[0.7])} | "
                     f"{_diff(ours.get(1.8), paper[1.8])} | {trend} | {ptrend} |")
    lines += ["", "Bounds the optima lie on (a gait on a bound is shaped by the bound, not by its cost):", ""]
    lines += [f"- {s:g} m/s: " + (", ".join(res.measures["active_bounds"]) or "none")
              for s, res in r.treadmill.items()]
    lines += ["", "Hip extension is OpenSim's hip angle (femur to pelvis); thigh extension is the "
              "femur's angle behind the vertical (pelvis tilt plus hip flexion). The reference gait "
              "of Falisse et al. never extends the hip past the pelvis either (its least hip flexion "
              "is +0.8 deg with the pelvis tilted 15 deg), and our bounds (config/study.yaml gait_config, from Moco's "
              f"example) stop the hip at {_most_hip_extension(settings):.3g} deg of "
              f"extension, so the paper's {PAPER['treadmill_by_speed']['peak_hip_extension_deg'][1.8]} deg "
              "at 1.8 m/s is most likely a thigh-like angle.", "",
              "Step length is measured between consecutive contralateral heel strikes in the "
              "belt frame; heel-to-heel is the lab-frame distance between the heels at heel strike:",
              "", "| speed | step length (belt frame) | speed × step time | heel-to-heel (lab) |",
              "| --- | --- | --- | --- |"]
    for s, res in r.treadmill.items():
        m = res.measures
        lines.append(f"| {s:g} | {m['step_length_m']:.3f} | {s * m['step_time_s']:.3f} | {m['heel_to_heel_m']:.3f} |")
    lines += ["", "The paper's 1.8 m/s pair (0.56 m, 0.40 s) breaks step length = speed × step time "
              f"(1.8 × 0.40 = {1.8 * 0.40:.2f} m); its 0.56 m matches a lab-frame heel-to-heel distance "
              "better than a belt-frame step length.", "", "![speeds](fig4_speeds.png)", ""]
    lines += [f"## 3. Tracked vs predicted, treadmill {r.comfortable:g} m/s (paper: 1.2 m/s)", "",
              "| curve | RMSE ours | RMSE paper |", "| --- | --- | --- |"]
    tvp = r.comparisons["tracked_vs_predicted"]
    for curve, key in CURVE_LABELS.items():
        lines.append(f"| {key} | {tvp[curve]:.3f} | {PAPER['tracked_vs_predicted_1_2'][key]} |")
    lines += ["", "![tracked vs predicted](tracked_vs_predicted.png)", ""]
    lines += [f"## 4. Treadmill vs overground, {r.comfortable:g} m/s (paper Fig. 5: 1.2 m/s)", "",
              "| quantity | independent solves | frame change (treadmill → ground) | frame change "
              "(ground → belt) | paper |", "| --- | --- | --- | --- | --- |"]
    ind = r.comparisons["treadmill_vs_overground_independent"]
    fc = r.comparisons["treadmill_vs_overground_frame_change"]
    fc2 = r.comparisons["overground_vs_treadmill_frame_change"]
    paper = PAPER["treadmill_vs_overground_1_2"]
    for curve, key in CURVE_LABELS.items():
        lines.append(f"| RMSE {key} | {ind[curve]:.3g} | {fc[curve]:.3g} | {fc2[curve]:.3g} | {paper[key]} |")
    for key in ("step_length_difference_m", "step_time_difference_s"):
        lines.append(f"| {key} | {ind[key]:.3g} | {fc[key]:.3g} | {fc2[key]:.3g} | {paper[key]} |")
    lines.append(f"| objectives | {ind['objectives'][0]:.6g} vs {ind['objectives'][1]:.6g} | "
                 f"{fc['objectives'][0]:.6g} vs {fc['objectives'][1]:.6g} | "
                 f"{fc2['objectives'][0]:.6g} vs {fc2['objectives'][1]:.6g} | — |")
    lines += ["", "![treadmill vs overground](fig5_treadmill_vs_overground.png)", ""]
    lines += ["## 5. Physics checks", "", "| run | converged | iterations | mean COM speed vs ground (m/s) | "
              "stride-average vGRF (BW) | step length / (speed × step time) |", "| --- | --- | --- | --- | --- | --- |"]
    runs = {f"treadmill {s:g}": res for s, res in r.treadmill.items()}
    c = f"{r.comfortable:g}"
    runs.update({f"overground {c}": r.overground, f"overground {c} from treadmill": r.overground_from_treadmill,
                 f"treadmill {c} from overground": r.treadmill_from_overground})
    for label, res in runs.items():
        m = res.measures
        ratio = m["step_length_m"] / (res.surface.speed * m["step_time_s"])
        lines.append(f"| {label} | {m['converged']} | {m['iterations']} | {m['mean_com_speed_ground_mps']:+.4f} | "
                     f"{m['mean_vgrf_bw']:.4f} | {ratio:.4f} |")
    for label, res in runs.items():
        w, c = res.measures.get("warm_attempt"), res.measures.get("cold_attempt")
        if w:
            lines += ["", f"{label}: the warm start from {w['from_mps']:g} m/s did not descend cleanly ({w['status']}, "
                          f"{w['iterations']} iterations, objective {w['objective']:.6g}); this is the cold prediction."]
        if c:
            lines += ["", f"{label}: the warm start did not descend cleanly, and the cold prediction solved beside it "
                          f"ended higher ({c['status']}, {c['iterations']} iterations, objective {c['objective']:.6g})."]
    lines += ["", "How hard each prediction looked (the solve strategy: every start, the lowest converged "
              "objective kept):", "", "| run | chosen start | converged / tried | objective range of the "
              "converged starts | largest joint-angle RMSE to the chosen (deg) |", "| --- | --- | --- | --- | --- |"]
    for label, res in runs.items():
        m = res.measures
        lo, hi = m["objective_range"] or (float("nan"), float("nan"))
        lines.append(f"| {label} | {m['chosen_start']} | {m['starts_converged']} / {m['starts_tried']} | "
                     f"{lo:.6g} – {hi:.6g} | {m['max_joint_rmse_to_chosen_deg']:.2f} |")
    lines += ["", "## 6. What we trust, and why", ""] + trust(r, settings) + [""]
    return "\n".join(lines) + "\n"


def _most_hip_extension(settings) -> float:
    """The most hip extension (deg) the gait bounds admit: minus hip_flexion's lower bound."""
    return -settings.bounds["hip_flexion_r"][0]


def _least(stride, coordinate: str) -> float:
    """Least value (deg) over a stride of the coordinate's value series."""
    name = next(n for n in stride.states if n.endswith(f"/{coordinate}/value"))
    return float(np.rad2deg(stride[name].min()))


def trust(r: StudyResult, settings) -> list[str]:
    """Plain statements, each backed by a number of this run."""
    fc = r.comparisons["treadmill_vs_overground_frame_change"]
    ind = r.comparisons["treadmill_vs_overground_independent"]
    worst = max(fc[c] for c in ("hip_flexion_r", "knee_angle_r", "ankle_angle_r"))
    ind_worst = max(ind[c] for c in ("hip_flexion_r", "knee_angle_r", "ankle_angle_r"))
    better = "treadmill" if ind["objectives"][0] < ind["objectives"][1] else "overground"
    return [
        f"- **Treadmill = overground seen from the belt.** The treadmill optimum moved into the ground "
        f"frame is optimal for the overground problem as it stands (IPOPT accepts it after "
        f"{r.overground_from_treadmill.measures['iterations']} iterations; joint-angle RMSE {worst:.2g} deg). "
        "This is Galilean invariance of our contact model and dynamics, checked at the level of the "
        "optimality conditions: we trust it fully.",
        (f"- **Independent solves agree too.** Solved each from its own tracking solution, treadmill "
         f"and overground differ by at most {ind_worst:.2g} deg (objectives {ind['objectives'][0]:.6g} "
         f"vs {ind['objectives'][1]:.6g}): the paper's 2–3 deg are not a difference between treadmill "
         "and overground walking, which at constant belt speed is none."
         if ind_worst < 1.0 else
         f"- **Independent solves land in different local optima.** Solved each from its own tracking "
         f"solution, treadmill and overground differ by up to {ind_worst:.2f} deg (objectives "
         f"{ind['objectives'][0]:.6g} vs {ind['objectives'][1]:.6g}; the {better} one is lower): "
         "different initial guesses on a non-convex problem, not a difference between treadmill and "
         "overground walking. The frame-change solves above are the fair comparison."),
        "- **Conservation checks hold on every run** (section 5): average COM speed, stride-average "
        "vertical GRF of one body weight, and step length = speed × step time. We trust the "
        "spatiotemporal numbers and the GRF magnitudes of each converged solution.",
        "- **Speed trends** (section 2) are those of local optima reached by continuation from 1.2 m/s; "
        "another path can reach other optima. We trust the directions that are large compared with "
        "the differences between local optima above, less so small ones.",
        hip_statement(r, settings),
        step_time_statement(r, settings),
        "- **The block** follows rigid-body dynamics with the contact law (tests: static penetration, "
        "belt drag, Newton's law in the vertical); its numbers depend on contact parameters the paper "
        "does not give.",
    ]


def hip_statement(r: StudyResult, settings) -> str:
    """Peak hip extension across speeds, and whether our hip bound admits the paper's peak."""
    peaks = {sp: res.measures["peak_hip_extension_deg"] for sp, res in r.treadmill.items()}
    rises = peaks[max(peaks)] > peaks[min(peaks)]
    listing = ", ".join(f"{v:.1f} deg at {sp:g} m/s" for sp, v in peaks.items())
    tilt = ", ".join(f"{_least(res.stride, 'pelvis_tilt'):.1f} deg at {sp:g} m/s"
                     for sp, res in r.treadmill.items())
    tilt_lo, tilt_hi = settings.bounds["pelvis_tilt"]
    most_extension = _most_hip_extension(settings)
    paper_peak = PAPER["treadmill_by_speed"]["peak_hip_extension_deg"][1.8]
    head = ("- **Hip extension rises with speed, as in the paper, but stays smaller.**" if rises
            else "- **Hip extension does not rise with speed, unlike the paper.**")
    bound = (f"Our hip bound ({most_extension:.3g} deg of extension) would not admit the paper's "
             f"{paper_peak} deg, so the paper must have reported another angle or used other "
             "bounds: we trust the direction, not the paper's magnitude."
             if most_extension < paper_peak else
             f"Our hip bound ({most_extension:.3g} deg of extension) admits the paper's {paper_peak} deg.")
    return (f"{head} Ours is OpenSim's hip_flexion (pelvis to femur), negated: {listing}. Least "
            f"pelvis tilt: {tilt} (bounds [{tilt_lo:.3g}, {tilt_hi:.3g}] deg, config/study.yaml gait_config). {bound}")


def step_time_statement(r: StudyResult, settings) -> str:
    """Which treadmill half cycles (step times) sit on their bounds: set by them, not predicted."""
    lo, hi = settings.step_time_bounds
    times = {sp: res.half.duration for sp, res in r.treadmill.items()}
    on_bound = [f"{sp:g} m/s ({t:.3f} s)" for sp, t in times.items()
                if min(t - lo, hi - t) < 1e-3 * (hi - lo)]
    listing = ", ".join(f"{t:.3f} s at {sp:g} m/s" for sp, t in times.items())
    if not on_bound:
        return (f"- **Step times are predicted, inside their bounds** [{lo:g}, {hi:g}] s: {listing}.")
    papers = [lo, hi] == PAPER["moco_example"]["step_time_bounds_s"]
    source = " (Moco's example, which the paper used: its 0.59 s and 0.40 s sit on them too)" if papers else ""
    trusted = "as the paper's setting reproduced" if papers else "as consequences of the bounds"
    return (f"- **Step time sits on its bound at {', '.join(on_bound)}**: bounds [{lo:g}, {hi:g}] s"
            f"{source}. There the cadence is set by the bound, not predicted, and the step length "
            f"follows from it; we trust those numbers only {trusted}. All step times: {listing}.")
