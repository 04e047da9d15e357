"""`treadgait study` end to end on a coarse mesh: every stage runs and the report shows our
numbers beside the paper's, consistent with study.json; its settings (config/study.yaml)."""
import json
import re
import subprocess
import sys
from types import SimpleNamespace

import pytest

from treadgait_ros.errors import InputError
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.settings import default_parameters, layered_parameters
from treadgait_ros.problems.surface import Surface, SurfaceKind
from treadgait_ros.collocation.solver import IterationInfo
from treadgait_ros.studies.paper_study import descended_cleanly, predict_from_neighbour, run_study
from treadgait_ros.studies.study_settings import load_study_settings


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "study", "--out", str(out),
                           "--intervals", "8"], capture_output=True, text=True, timeout=1200)
    return out, proc


def test_study_runs_every_stage(study):
    out, proc = study
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads((out / "study.json").read_text())
    assert set(data["treadmill"]) == {"0.7", "1.2", "1.8"}
    assert all(m["converged"] for m in data["block"].values())
    for key in ("overground", "overground_from_treadmill", "treadmill_from_overground"):
        assert data[key]["converged"], key
    report = (out / "report.md").read_text()
    assert "How hard each prediction looked" in report
    for speed, m in data["treadmill"].items():   # the spread of every speed, as in study.json
        assert f"| treadmill {float(speed):g} | {m['chosen_start']} | {m['starts_converged']} / " \
               f"{m['starts_tried']} |" in report, speed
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
    bounds = load_study_settings().gait_settings().bounds     # deg, as in config/paper_gait.yaml
    tilt = bounds["pelvis_tilt"]
    assert f"(bounds [{tilt[0]:.3g}, {tilt[1]:.3g}] deg, config/study.yaml gait_config)" in report
    assert f"Our hip bound ({-bounds['hip_flexion_r'][0]:.3g} deg of extension)" in report


# --- settings (config/study.yaml) ------------------------------------------------------------


def test_study_settings_give_the_papers_speeds_and_step_time_bounds():
    study = load_study_settings()
    assert study.belt_speeds == (0.7, 1.2, 1.8) and study.comfortable_speed == 1.2
    paper = load_gait_settings(layered_parameters("paper_gait.yaml", "gait.yaml", "treadgait_gait"))
    settings = study.gait_settings()
    assert study.gait_config == ("paper_gait.yaml",)
    assert settings.step_time_bounds == (0.4, 0.6) != paper.step_time_bounds
    assert settings == paper.with_overrides(step_time_bounds=(0.4, 0.6))
    assert settings.bounds != load_gait_settings().bounds   # the paper's, not the defaults' anatomical ones
    assert study.gait_settings(intervals=12).intervals == 12


@pytest.mark.parametrize("key, value, named", [
    ("belt_speeds", [0.7, "fast"], "fast"),
    ("belt_speeds", [1.2], "[1.2]"),
    ("belt_speeds", [0.7, 0.7], "[0.7, 0.7]"),
    ("comfortable_speed", 1.3, "1.3"),
    ("step_time_bounds", [0.6, 0.4], "[0.6, 0.4]"),
    ("step_time_bounds", [0.0, 0.4], "[0.0, 0.4]"),
    ("warm_max_iterations", 0, "got 0"),
    ("warm_max_iterations", 2.5, "2.5"),
    ("gait_config", "paper_gait.yaml", "'paper_gait.yaml'"),
    ("gait_config", [""], "['']"),
])
def test_bad_study_settings_name_the_value(key, value, named):
    params = dict(default_parameters("study.yaml", "treadgait_study"), **{key: value})
    with pytest.raises(InputError, match=re.escape(named)) as err:
        load_study_settings(params)
    assert key in str(err.value)


def test_study_speed_outside_the_gait_limits_is_refused_before_any_solve():
    params = dict(default_parameters("study.yaml", "treadgait_study"), belt_speeds=[0.7, 1.2, 2.6])
    study = load_study_settings(params)
    service = GaitService(study.gait_settings())
    with pytest.raises(InputError, match="study belt speed 2.6"):
        run_study(None, None, service, study)   # no block motion either: the speeds come first


def test_study_cli_refuses_a_bad_config_in_one_line(tmp_path):
    bad = tmp_path / "study.yaml"
    bad.write_text("treadgait_study:\n  ros__parameters:\n    belt_speeds: [0.7, 1.2]\n"
                   "    comfortable_speed: 1.8\n    step_time_bounds: [0.4, 0.6]\n    warm_max_iterations: 400\n")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "study", "--out",
                           str(tmp_path / "out"), "--config", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    assert "comfortable_speed 1.8" in proc.stderr
    assert not (tmp_path / "out").exists()


class _Service:
    """A gait service whose warm prediction descends cleanly or not and ends at `warm_objective`
    (cold ones: 0.032, cleanly); it records each call's guess."""

    def __init__(self, warm_clean: bool, warm_objective: float = 0.0569):
        self.warm_clean, self.warm_objective, self.guesses = warm_clean, warm_objective, []

    def predict(self, surface, guess, progress=None):
        self.guesses.append(guess)
        cold = guess is None
        if progress:
            progress("exact Hessian", None)
        exact = "Solve_Succeeded" if cold or self.warm_clean else "Maximum_Iterations_Exceeded"
        phases = [{"phase": "limited-memory", "status": "Maximum_Iterations_Exceeded"}] if cold else []
        phases += [{"phase": "exact Hessian", "status": exact}, {"phase": "treadmill frame", "status": "Solve_Succeeded"}]
        return SimpleNamespace(surface=surface, half=f"half at {surface.speed}", measures={
            "converged": True, "status": "Solve_Succeeded", "iterations": 239 if cold else 1975,
            "objective": 0.032 if cold else self.warm_objective, "starts": [{"phases": phases}]})


@pytest.mark.parametrize("warm_clean, warm_objective, kept", [
    (True, 0.0569, "warm"),      # a clean warm descent is kept as it is
    (False, 0.0569, "cold"),     # stopped in its exact phase, polished to a costlier optimum
    (False, 0.0300, "warm"),     # ... to a cheaper one than the cold start's
])
def test_a_warm_start_that_did_not_descend_cleanly_is_solved_cold_too(warm_clean, warm_objective, kept):
    service, stages = _Service(warm_clean, warm_objective), []
    neighbour = SimpleNamespace(surface=Surface(SurfaceKind.TREADMILL, 1.2), half="half at 1.2")
    result = predict_from_neighbour(service, Surface(SurfaceKind.TREADMILL, 1.8), neighbour,
                                    lambda stage, info: stages.append(stage))
    if warm_clean:
        assert service.guesses == ["half at 1.2"] and descended_cleanly(result)
        assert "warm_attempt" not in result.measures and "cold_attempt" not in result.measures
        return
    assert service.guesses == ["half at 1.2", None] and stages == ["exact Hessian", "cold, exact Hessian"]
    if kept == "cold":
        assert result.measures["objective"] == 0.032
        assert result.measures["warm_attempt"] == {"from_mps": 1.2, "status": "Solve_Succeeded",
                                                   "iterations": 1975, "objective": 0.0569}
    else:
        assert result.measures["objective"] == 0.0300
        assert result.measures["cold_attempt"] == {"status": "Solve_Succeeded", "iterations": 239, "objective": 0.032}


def test_a_warm_start_is_given_up_for_a_cold_one_at_the_iteration_cap():
    """The warm descent is asked to stop once it has taken max_iterations iterations (its
    start points, iteration 0, not counted); stopped, it is not clean and the speed is solved
    cold."""
    asked = []

    class Stopping(_Service):
        def predict(self, surface, guess, progress=None):
            if guess is not None:
                for k in range(1000):
                    if progress("exact Hessian", IterationInfo(k % 100, 0.0, 0.0, 0.0)):
                        asked.append(k)
                        break
                self.warm_clean = not asked
            return super().predict(surface, guess)

    service = Stopping(True)
    neighbour = SimpleNamespace(surface=Surface(SurfaceKind.TREADMILL, 1.2), half="half at 1.2")
    result = predict_from_neighbour(service, Surface(SurfaceKind.TREADMILL, 1.8), neighbour, None, max_iterations=250)
    # iterations 1-99, 101-199 and 201-252 of three phases: the 250th at k = 252
    assert asked == [252] and service.guesses == ["half at 1.2", None]
    assert result.measures["objective"] == 0.032 and "warm_attempt" in result.measures
    asked.clear()
    uncapped = Stopping(True)
    assert predict_from_neighbour(uncapped, Surface(SurfaceKind.TREADMILL, 1.8), neighbour).measures["objective"] == 0.0569
    assert asked == [] and uncapped.guesses == ["half at 1.2"]
