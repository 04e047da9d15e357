"""Predictive gait on a treadmill and overground, on a coarse mesh so the suite stays quick: the
bundled model unedited at three speeds, and the default model (compliant tendons, heel pads).

The full-resolution study (config/gait.yaml's mesh) is the benchmark `treadgait study`.
"""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import COARSE_INTERVALS, COARSE_SPEED
from treadgait_ros.collocation.schemes import make_scheme
from treadgait_ros.io.solution_files import write_solution
from treadgait_ros.io.sto import read_sto
from treadgait_ros.metrics.comparison import rmse
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.surface import Surface
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.gait_structure import gait_structure
from treadgait_ros.models.naming import activation_path, speed_path, value_path

SETTINGS = load_gait_settings().with_overrides(intervals=COARSE_INTERVALS)
BASE = f"treadmill {COARSE_SPEED:g}"          # conftest's coarse gait, predicted cold
GROUND = f"overground {COARSE_SPEED:g}"


@pytest.fixture(scope="module")
def runs(coarse_gait):
    """On the bundled model unedited (conftest's coarse_gait): treadmill at COARSE_SPEED, cold;
    0.7 and 1.8 m/s and overground at COARSE_SPEED from it."""
    settings, model, base = coarse_gait
    predictor = GaitPredictor(model, settings)
    out = {BASE: base}
    out["treadmill 0.7"] = predictor.predict(Surface("treadmill", 0.7), guess=base.half)
    out["treadmill 1.8"] = predictor.predict(Surface("treadmill", 1.8), guess=base.half)
    out[GROUND] = predictor.predict(Surface("overground", COARSE_SPEED), guess=base.half)
    return out


@pytest.fixture(scope="module")
def default_runs():
    """(model, runs) on the default model (config/gait.yaml's model_edits: compliant tendons,
    heel pads): treadmill at COARSE_SPEED, cold, and overground at COARSE_SPEED from it."""
    model = SETTINGS.load_model()
    predictor = GaitPredictor(model, SETTINGS)
    base = predictor.predict(Surface("treadmill", COARSE_SPEED))
    return model, {BASE: base, GROUND: predictor.predict(Surface("overground", COARSE_SPEED), guess=base.half)}


@pytest.fixture(scope="module")
def models_runs(coarse_gait, runs, default_runs):
    """(label, model, runs) of the bundled model unedited and of the default model."""
    return [("unedited", coarse_gait[1], runs), ("default", *default_runs)]


def _every_run(models_runs):
    for name, model, runs in models_runs:
        for label, r in runs.items():
            yield f"{name}: {label}", model, r


def test_every_prediction_converges(models_runs):
    for label, _, r in _every_run(models_runs):
        assert r.measures["converged"], (label, r.measures["status"])


def test_average_com_speed_relative_to_ground(models_runs):
    for label, _, r in _every_run(models_runs):
        expected = r.surface.ground_speed
        assert abs(r.measures["mean_com_speed_ground_mps"] - expected) < 0.01, label


def test_step_length_is_speed_times_step_time(models_runs):
    for label, _, r in _every_run(models_runs):
        m = r.measures
        assert m["step_length_m"] == pytest.approx(r.surface.speed * m["step_time_s"], rel=0.01), label


def _scheme_average(time, values):
    """Time average of samples on a stride's collocation grid, by the scheme's own quadrature
    (the integral the defect equations impose, exact for the discrete solution)."""
    scheme = make_scheme(SETTINGS.scheme)
    weights = scheme.quadrature(np.diff(time[::len(scheme.tau) - 1]))
    return weights @ values / (time[-1] - time[0])


def test_stride_average_vertical_grf_is_body_weight(models_runs):
    """Vertical momentum returns to its start over a periodic stride, so the average vertical
    GRF is body weight: exactly for the scheme's quadrature, to a few per cent for the
    trapezoidal average of the samples that `mean_vgrf_bw` reports on this coarse mesh."""
    for label, model, r in _every_run(models_runs):
        bw = model.total_mass * 9.80665
        vgrf = r.outputs["grf_r"][:, 1] + r.outputs["grf_l"][:, 1]
        assert _scheme_average(r.stride.time, vgrf) / bw == pytest.approx(1.0, abs=1e-3), label
        assert r.measures["mean_vgrf_bw"] == pytest.approx(1.0, abs=0.03), label


def test_states_continuous_across_the_mirrored_boundary(models_runs):
    """The second half starts where the first ended: x_right(T) = x_left(0) and so on, and
    the stride closes on itself (but for the forward translation)."""
    for name, model, runs in models_runs:
        s = gait_structure(model)
        half = runs[BASE].half
        pairs = [(path(model, c), path(model, s.mirror(c))) for c in model.coordinate_names
                 if c != s.forward_coordinate for path in (value_path, speed_path)]
        pairs += [(activation_path(m), activation_path(s.mirror(m))) for m in model.muscle_names]
        for a, mirror in pairs:
            assert half[a][-1] == pytest.approx(half[mirror][0], abs=2e-3), (name, a)
        stride = runs[BASE].stride
        for a, _ in pairs:
            assert stride[a][-1] == pytest.approx(stride[a][0], abs=2e-3), (name, a)


def test_treadmill_is_overground_seen_from_the_belt(models_runs):
    """Same cost and constraints, contact on a moving belt vs fixed ground: the same motion.
    The overground solve starts from the treadmill optimum moved into the ground frame; it is
    already optimal there (Galilean invariance of contact and dynamics)."""
    for name, model, runs in models_runs:
        tm, og = runs[BASE], runs[GROUND]
        for joint in ("hip_flexion_r", "knee_angle_r", "ankle_angle_r"):
            path = value_path(model, joint)
            assert rmse(np.rad2deg(tm.stride[path]), np.rad2deg(og.stride[path])) < 1.0, (name, joint)
        bw = model.total_mass * 9.80665
        for axis in (0, 1):
            assert rmse(tm.outputs["grf_r"][:, axis], og.outputs["grf_r"][:, axis]) / bw < 0.02, name
        assert og.measures["objective"] == pytest.approx(tm.measures["objective"], rel=1e-6), name
        assert og.measures["iterations"] <= 5, name


def test_speed_trends_of_the_paper(runs):
    """From 0.7 to 1.8 m/s: shorter steps in time, longer in space, larger peak anterior force,
    more ankle plantarflexion. Peak vertical GRF is not asserted on this 8-interval mesh: heel
    strike falls between few points, and the optimum the strategy keeps peaks at 2.09 BW at
    0.7 m/s and 1.99 at 1.8 (the study checks it at 50 intervals). Peak hip extension is
    measured but does not follow the paper here (the README and the study report say why)."""
    slow, fast = runs["treadmill 0.7"].measures, runs["treadmill 1.8"].measures
    assert fast["step_time_s"] < slow["step_time_s"]
    for key in ("step_length_m", "peak_anterior_grf_bw", "peak_ankle_plantarflexion_deg"):
        assert fast[key] > slow[key], key
    assert all(math.isfinite(r.measures["peak_hip_extension_deg"]) for r in runs.values())


def _cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "predict", *args],
                          capture_output=True, text=True, timeout=timeout)


def test_cli_predict_from_a_guess(tmp_path, default_runs):
    """`predict` on the default model from that model's coarse optimum as the guess."""
    guess = write_solution(default_runs[1][BASE].half, tmp_path / "guess.json")
    out = tmp_path / "p13"
    proc = _cli("--belt-speed", "1.3", "--intervals", str(COARSE_INTERVALS), "--guess", str(guess), "--out", str(out), "--json")
    assert proc.returncode == 0, proc.stderr
    m = json.loads(proc.stdout)
    for key in ("converged", "iterations", "solve_time_s", "objective", "step_time_s", "step_length_m",
                "heel_to_heel_m", "peak_vgrf_bw", "peak_anterior_grf_bw", "peak_hip_extension_deg",
                "peak_ankle_plantarflexion_deg", "mean_com_speed_ground_mps", "mean_vgrf_bw",
                "belt_speed_mps"):
        assert key in m, key
    assert m["converged"] and m["belt_speed_mps"] == 1.3
    assert "[treadmill 1.3 m/s predictive guess: exact Hessian] iteration" in proc.stderr
    stride = read_sto(out / "stride.sto")
    assert "/jointset/hip_r/hip_flexion_r/value" in stride.columns
    assert stride.time[-1] == pytest.approx(2 * m["step_time_s"], rel=0.02)
    grf = read_sto(out / "grf.sto")
    assert {"ground_force_r_vy", "ground_force_l_px", "ground_torque_r_z"} <= set(grf.columns)
    assert (out / "gait.png").read_bytes()[:4] == b"\x89PNG"
    opened_by_opensim(out / "stride.sto", out / "grf.sto")


OPENSIM_READS = """
import sys, opensim
opensim.Logger.removeFileSink()   # no opensim.log beside the bundled model
model = opensim.Model(sys.argv[1]); model.initSystem()
states = opensim.TimeSeriesTable(sys.argv[2])
traj = opensim.StatesTrajectory.createFromStatesTable(model, states, True, True)
grf = opensim.Storage(sys.argv[3])
print(traj.getSize(), states.getNumRows(), grf.getSize())
"""


def opened_by_opensim(stride_sto, grf_sto):
    """OpenSim 4.6 (own process) reads the stride as the model's states and the GRF file."""
    from treadgait_ros.oracle.runner import clean_env, opensim_python

    proc = subprocess.run([str(opensim_python()), "-c", OPENSIM_READS, str(SETTINGS.model_file),
                           str(stride_sto), str(grf_sto)], env=clean_env(), capture_output=True,
                          text=True, timeout=300, cwd=stride_sto.parent)
    assert proc.returncode == 0, proc.stderr[-1500:]
    n_traj, n_rows, n_grf = (int(v) for v in proc.stdout.split()[-3:])
    assert n_traj == n_rows == n_grf > 0


@pytest.mark.parametrize("speed, shown", [("-1", "-1"), ("nan", "nan"), ("100", "100")])
def test_cli_rejects_bad_belt_speeds(tmp_path, speed, shown):
    proc = _cli("--belt-speed", speed, "--out", str(tmp_path / "o"), timeout=120)
    assert proc.returncode == 2
    assert f"belt speed {shown}" in proc.stderr.replace(".0 ", " ") and "Traceback" not in proc.stderr


def test_cli_reports_a_solve_that_does_not_converge(tmp_path, repo, runs):
    config = tmp_path / "gait.yaml"
    config.write_text((repo / "config" / "gait.yaml").read_text().replace(
        "max_iterations: 1500", "max_iterations: 2").replace(
        "model_file: moco2d/2D_gait.osim", f"model_file: {SETTINGS.model_file}").replace(
        "reference_file: moco2d/referenceCoordinates.sto", f"reference_file: {SETTINGS.reference_file}"))
    guess = write_solution(runs["treadmill 0.7"].half, tmp_path / "guess.json")
    out = tmp_path / "fail"
    proc = _cli("--belt-speed", "1.6", "--intervals", str(COARSE_INTERVALS), "--guess", str(guess), "--config", str(config),
                "--out", str(out), "--json")
    assert proc.returncode == 1
    m = json.loads(proc.stdout)
    assert m["converged"] is False and m["status"] == "Maximum_Iterations_Exceeded"
    assert "did not converge" in proc.stderr
    last = json.loads((out / "half_cycle.json").read_text())
    assert last["status"] == "Maximum_Iterations_Exceeded" and all(
        math.isfinite(v) for v in last["states"]["/jointset/hip_r/hip_flexion_r/value"])
