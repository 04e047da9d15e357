"""The block on a moving belt: contact physics, the three motions, and the CLI."""
import json
import subprocess
import sys

import numpy as np
import pytest

from treadgait_ros.models import load_model
from treadgait_ros.models.forward import simulate
from treadgait_ros.problems.block_motions import (
    fall_start_height,
    load_block_study,
    resting_height,
)

STUDY = load_block_study()


@pytest.fixture(scope="module")
def model():
    return load_model(STUDY.model_file)


@pytest.fixture(scope="module")
def block_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("block")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "block", "--motion", "all",
                           "--out", str(out), "--json"], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return out, json.loads(proc.stdout), proc.stderr


def read_csv(path):
    with open(path) as fh:
        names = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {n: data[:, i] for i, n in enumerate(names)}


def test_static_penetration_matches_the_contact_law(model):
    """Resting height from the smooth law's root; within the Hertz closed form's smoothing."""
    weight = model.total_mass * -model.gravity[1]
    contact, sphere = model.spec.contacts[0], model.spec.spheres[0]
    k = 0.5 * contact.stiffness ** (2.0 / 3.0)
    hertz_depth = (weight / (4.0 / 3.0 * k * np.sqrt(sphere.radius * k))) ** (2.0 / 3.0)
    rest = resting_height(model)
    depth = sphere.radius - rest  # sphere centre at the block's centre
    assert depth == pytest.approx(hertz_depth, rel=0.05)  # smoothing: (d^2 + 1e-5)^(3/4), tanh
    q = np.array([0.0, 0.0, rest])
    force, _ = model.contact_forces(q, np.zeros(3), 0.0)
    assert float(force[1]) == pytest.approx(weight, rel=1e-10)


def test_resting_block_is_dragged_to_belt_speed(model):
    """No actuation, level block held from turning: friction brings it to the belt's speed,
    and it stays at its resting height."""
    rest = resting_height(model)
    t = np.linspace(0.0, 1.5, 151)
    q, qd = simulate(model, np.array([0.0, 0.0, rest]), np.zeros(3), t,
                     belt_velocity=STUDY.belt_velocity, locked=("block_rz",))
    tx_speed = qd[:, model.coordinate_names.index("block_tx")]
    assert tx_speed[0] == 0.0
    assert tx_speed[-1] == pytest.approx(STUDY.belt_velocity, abs=1e-6)
    assert np.all(np.diff(tx_speed) <= 1e-9)  # accelerates monotonically backwards
    np.testing.assert_allclose(q[:, 2], rest, atol=1e-6)


def test_free_block_rolls_on_its_sphere(model):
    """Free to turn, the block rolls on its single sphere: contact point at belt speed."""
    rest = resting_height(model)
    t = np.linspace(0.0, 2.0, 101)
    q, qd = simulate(model, np.array([0.0, 0.0, rest]), np.zeros(3), t, belt_velocity=-1.2)
    radius = model.spec.spheres[0].radius
    contact_speed = qd[-1, 1] + qd[-1, 0] * (radius - (radius - rest) / 2)
    assert contact_speed == pytest.approx(-1.2, abs=0.05)


def test_fall_starts_two_centimetres_above_the_belt(model):
    motion = STUDY.motions["fall"]
    assert fall_start_height(model, motion) - model.spec.spheres[0].radius == pytest.approx(0.02)


def test_cli_summary_schema(block_run):
    _, summary, stderr = block_run
    assert set(summary) == {"fall", "rotate", "translate"}
    for name, m in summary.items():
        assert set(m) == {"converged", "rmse", "peak_vgrf_bw", "final_vgrf_bw", "iterations",
                          "solve_time_s"}, name
        assert m["converged"] is True, name
        assert m["iterations"] > 0 and m["solve_time_s"] > 0
    assert "[block fall predictive] iteration" in stderr  # progress is shown


def test_fall_impact_then_one_body_weight(block_run):
    out, summary, _ = block_run
    fall = summary["fall"]
    assert fall["peak_vgrf_bw"] > 1.5
    assert fall["final_vgrf_bw"] == pytest.approx(1.0, abs=0.02)
    grf = read_csv(out / "fall" / "predicted_grf.csv")
    vgrf = grf["block_contact_force_vy"] / (62.0 * 9.80665)
    assert vgrf[0] == pytest.approx(0.0, abs=1e-3)  # starts in the air
    late = grf["time"] > 0.6
    np.testing.assert_allclose(vgrf[late], 1.0, atol=0.02)


def test_translate_carries_one_body_weight_throughout(block_run):
    out, summary, _ = block_run
    grf = read_csv(out / "translate" / "predicted_grf.csv")
    np.testing.assert_allclose(grf["block_contact_force_vy"] / (62.0 * 9.80665), 1.0, atol=0.02)
    sol = read_csv(out / "translate" / "predicted_solution.csv")
    tx = sol["/jointset/block_to_ground/block_tx/value"]
    assert tx[0] == pytest.approx(0.0, abs=1e-9) and tx[-1] == pytest.approx(-0.5, abs=1e-9)
    np.testing.assert_allclose(sol["/jointset/block_to_ground/block_tx/speed"], -1.2, atol=0.01)


def test_rotate_newton_vertical(block_run):
    """vGRF = m (g + a_y) - actuator ty force, at every point of the predicted rotation."""
    out, _, _ = block_run
    sol = json.loads((out / "rotate" / "predicted_solution.json").read_text())
    grf = read_csv(out / "rotate" / "predicted_grf.csv")
    ay = np.asarray(sol["derivatives"]["der(/jointset/block_to_ground/block_ty/speed)"])
    f_ty = np.asarray(sol["controls"]["/block_ty_actuator"]) * 600.0
    np.testing.assert_allclose(grf["block_contact_force_vy"], 62.0 * (9.80665 + ay) - f_ty, atol=1e-3)
    rz = np.rad2deg(sol["states"]["/jointset/block_to_ground/block_rz/value"])
    assert rz[0] == pytest.approx(10.0) and rz[-1] == pytest.approx(0.0, abs=1e-9)


def test_files_and_figures(block_run):
    out, _, _ = block_run
    for name in ("fall", "rotate", "translate"):
        d = out / name
        for f in ("predicted_solution.sto", "predicted_solution.csv", "predicted_grf.sto",
                  "tracking_solution.sto", "measures.json", f"block_{name}.png"):
            assert (d / f).stat().st_size > 0, f
        assert (d / f"block_{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, message", [
    (["--motion", "jump"], "unknown motion 'jump'"),
    (["--intervals", "0"], "got 0"),
    (["--intervals", "-3"], "got -3"),
])
def test_bad_input_is_one_clear_line(tmp_path, args, message):
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "block", "--out",
                           str(tmp_path / "o")] + args, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr


def test_unwritable_out_and_contradictory_bounds(tmp_path, repo):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "block", "--out",
                           str(blocker / "sub")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "cannot be created" in proc.stderr and "Traceback" not in proc.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text((repo / "config" / "block.yaml").read_text().replace(
        "block_ty: [0.08, 0.09]", "block_ty: [0.09, 0.08]"))
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "block", "--motion",
                           "translate", "--config", str(bad), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "contradictory bounds bounds.block_ty" in proc.stderr and "Traceback" not in proc.stderr
