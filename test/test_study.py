"""`treadgait study` end to end on a coarse mesh: every stage runs and the report shows our
numbers beside the paper's, consistent with study.json."""
import json
import subprocess
import sys

import pytest


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "study", "--out", str(out),
                           "--mesh", "8"], capture_output=True, text=True, timeout=1200)
    return out, proc


def test_study_runs_every_stage(study):
    out, proc = study
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads((out / "study.json").read_text())
    assert set(data["treadmill"]) == {"0.7", "1.2", "1.8"}
    assert all(m["converged"] for m in data["block"].values())
    for key in ("overground", "overground_from_treadmill", "treadmill_from_overground"):
        assert data[key]["converged"], key
    for name in ("fig4_speeds.png", "fig5_treadmill_vs_overground.png", "tracked_vs_predicted.png",
                 "block/fall/block_fall.png", "treadmill_1.8/stride.sto", "overground_1.2/grf.sto"):
        assert (out / name).stat().st_size > 0, name


def test_report_sets_ours_beside_the_papers(study):
    out, _ = study
    report = (out / "report.md").read_text()
    data = json.loads((out / "study.json").read_text())
    for heading in ("## 1. Block", "## 2. Treadmill gait", "## 3. Tracked vs predicted",
                    "## 4. Treadmill vs overground", "## 5. Physics checks", "## 6. What we trust"):
        assert heading in report
    step_07 = data["treadmill"]["0.7"]["step_time_s"]
    assert f"| step_time_s | {step_07:.3f} |" in report
    assert "| 0.59 | 0.40 |" in report  # the paper's step times beside ours
    frame = data["comparisons"]["treadmill_vs_overground_frame_change"]
    assert frame["hip_flexion_r"] < 1e-3  # the frame-change check the paper could not make
    assert "![speeds](fig4_speeds.png)" in report


def test_report_says_which_step_times_sit_on_their_bounds(study):
    out, _ = study
    report = (out / "report.md").read_text()
    data = json.loads((out / "study.json").read_text())
    lo, hi = data["settings"]["step_time_bounds"]
    on_bound = [speed for speed, t in data["treadmill_half_cycle_s"].items()
                if min(t - lo, hi - t) < 1e-3 * (hi - lo)]
    line = next(x for x in report.splitlines() if x.startswith("- **Step time"))
    if on_bound:
        assert line.startswith("- **Step time sits on its bound at "), line
        for speed, t in data["treadmill_half_cycle_s"].items():
            assert (f"{speed} m/s ({t:.3f} s)" in line) == (speed in on_bound), (speed, line)
    else:
        assert line.startswith("- **Step times are predicted"), line
    hip = data["treadmill"]
    rises = hip["1.8"]["peak_hip_extension_deg"] > hip["0.7"]["peak_hip_extension_deg"]
    assert ("- **Hip extension rises with speed" in report) == rises
