"""The CasADi model against OpenSim 4.6 (run in .venv-opensim, one process per batch).

Tolerances are those of issue 3; see treadgait_ros/oracle/compare.py for the error
definitions and models/paths.py for the conditional-point smoothing.
"""
import json

import numpy as np
import pytest

from treadgait_ros.cli.main import main
from treadgait_ros.models import GAIT_MODEL, TOES_MODEL, ModelEdits, load_model
from treadgait_ros.oracle.compare import compare, evaluate, load_settings, sample_states
from treadgait_ros.oracle.runner import OracleError, opensim_python, run_opensim

pytestmark = pytest.mark.opensim

REPO_DATA = GAIT_MODEL.parents[1]
BLOCK = REPO_DATA / "block" / "block_on_belt.osim"


@pytest.fixture(scope="module", autouse=True)
def need_opensim():
    try:
        opensim_python()
    except OracleError as err:
        pytest.skip(str(err))


@pytest.fixture(scope="module")
def gait_report():
    return compare(load_model(GAIT_MODEL), GAIT_MODEL, 200, 0)["quantities"]


def test_gait_generalized_forces_match(gait_report):
    err = gait_report["generalized_forces"]
    assert err["count"] == 200 * 10
    assert err["max_rel"] < 1e-6 or err["max_abs"] < 1e-6


def test_gait_mass_and_com_match(gait_report):
    assert gait_report["total_mass"]["max_abs"] < 1e-9
    assert gait_report["com_position"]["max_abs"] < 1e-9
    assert gait_report["com_velocity"]["max_abs"] < 1e-9


def test_gait_contact_forces_match_ground_and_moving_belt(gait_report):
    for name in ("contact_force", "contact_torque", "contact_force_moving_belt"):
        assert gait_report[name]["count"] == 200 * 4 * 3
        assert gait_report[name]["max_rel"] < 1e-6, name


def test_gait_muscle_geometry_within_issue_tolerances(gait_report):
    assert gait_report["muscle_tendon_length"]["max_abs"] < 1e-3
    assert gait_report["moment_arm"]["max_abs"] < 2e-3
    # Away from conditional-point switches the smoothing vanishes.
    assert gait_report["muscle_tendon_length_far_from_switch"]["max_abs"] < 1e-7
    assert gait_report["moment_arm_far_from_switch"]["max_abs"] < 1e-6
    assert gait_report["muscle_tendon_velocity_far_from_switch"]["max_abs"] < 1e-6
    assert gait_report["muscle_tendon_length_near_switch"]["count"] > 0


def test_gait_muscle_forces_and_activation(gait_report):
    assert gait_report["muscle_force_far_from_switch"]["max_rel"] < 1e-6
    assert gait_report["muscle_force"]["max_rel"] < 0.01
    assert gait_report["activation_rate"]["max_rel"] < 1e-9


def test_gait_metabolic_rates_match_opensims_smoothed_bhargava(gait_report):
    """Per muscle, W, against Bhargava2004SmoothedMuscleMetabolics (use_smoothing): equal
    where the two models are the same function; within 2 W where our smoothed path lengths or
    our smooth maintenance-heat corners differ from OpenSim's kinks."""
    err = gait_report["metabolic_rate_far_from_switch_and_corner"]
    assert err["count"] > 2000
    assert err["max_rel"] < 1e-6 and err["max_abs"] < 1e-4
    assert gait_report["metabolic_rate"]["count"] == 200 * 18
    assert gait_report["metabolic_rate"]["max_abs"] < 2.0


def test_gait_errors_at_switches_are_bounded_and_confined():
    """States placed at and around every conditional-point switch (OpenSim's length jumps
    there, by 0.36 mm for the gastrocnemius): the length is off by at most half the jump,
    the moment arm by at most half of its own jump (0.42 mm for the iliopsoas, 6 mm for
    the vasti at -81 deg knee, outside the gait range); for the muscles whose switches lie
    in the gait ranges (gastrocnemius, iliopsoas) the force stays within 1 % even at the
    switch; and the errors vanish a few ramp widths away."""
    model = load_model(GAIT_MODEL)
    base = sample_states(model, 8, 5, load_settings())
    offsets = np.array([0.0, 0.25, 1.0, 8.0])
    rows = []
    for muscle, coord, value, width in model.conditional_switches():
        k = model.coordinate_names.index(coord)
        lo, hi = model.coordinate_range(coord)
        for offset in offsets:
            for sign in (-1.0, 1.0):
                if lo <= value + sign * offset * width <= hi:  # inside the .osim range
                    rows.append((model.muscle_names.index(muscle), k,
                                 value + sign * offset * width, offset))
    n = len(rows) * len(base["q"])
    s = {key: np.repeat(values, len(rows), axis=0) for key, values in base.items()}
    for r, (_, k, q_k, _) in enumerate(rows):
        s["q"][r::len(rows), k] = q_k
    ours = evaluate(model, s)
    ref = run_opensim(GAIT_MODEL, model.coordinate_names, model.muscle_names,
                      model.contact_names, ["muscle_tendon_length", "moment_arm",
                                            "muscle_force"], s["q"], s["qd"], s["qdd"],
                      s["a"], s["e"])
    j = np.tile([row[0] for row in rows], n // len(rows))
    where = np.tile([row[3] for row in rows], n // len(rows))
    idx = np.arange(n)
    length_err = np.abs(ours["muscle_tendon_length"] - ref["muscle_tendon_length"])[idx, j]
    arm_err = np.abs(ours["moment_arm"] - ref["moment_arm"])[idx, j].max(axis=1)
    f_ref = ref["muscle_force"][idx, j]
    force_err = np.abs(ours["muscle_force"][idx, j] - f_ref) / np.abs(f_ref)
    gait = np.isin(j, [model.muscle_names.index(m) for m in ("gastroc_r", "gastroc_l",
                                                             "iliopsoas_r", "iliopsoas_l")])
    far = where == 8.0
    assert length_err.max() < 1.75e-3 and arm_err.max() < 6.5e-3  # vasti / rectus, -81 deg
    assert length_err[gait].max() < 0.19e-3 and arm_err[gait].max() < 0.5e-3
    assert force_err[gait].max() < 0.01
    assert length_err[far].max() < 1e-8 and arm_err[far].max() < 1e-8
    assert force_err[far].max() < 1e-6


def test_block_model_without_muscles_matches():
    report = compare(load_model(BLOCK), BLOCK, 200, 1)["quantities"]
    assert report["muscle_force"]["count"] == 0
    assert report["generalized_forces"]["max_rel"] < 1e-6
    for name in ("contact_force", "contact_torque", "contact_force_moving_belt"):
        assert report[name]["max_rel"] < 1e-6, name
    assert report["total_mass"]["max_abs"] < 1e-12


def test_toes_model_matches_with_its_mtp_springs_and_toe_spheres():
    model = load_model(TOES_MODEL)
    report = compare(model, TOES_MODEL, 100, 3)["quantities"]
    assert report["generalized_forces"]["count"] == 100 * 12
    assert report["generalized_forces"]["max_rel"] < 1e-6
    springs = report["spring_generalized_forces"]
    assert springs["count"] == 100 * 12 and springs["max_abs"] < 1e-9
    ours = evaluate(model, sample_states(model, 100, 3, load_settings()))["spring_generalized_forces"]
    assert np.abs(ours).max() > 5.0   # N m: the springs work in the sampled states (25 N m/rad)
    for name in ("contact_force", "contact_torque", "contact_force_moving_belt"):
        assert report[name]["count"] == 100 * 6 * 3
        assert report[name]["max_rel"] < 1e-6, name
    assert report["muscle_force_far_from_switch"]["max_rel"] < 1e-6
    assert report["com_position"]["max_abs"] < 1e-9


def test_rotated_frames_moving_points_and_tilted_half_space_match(repo):
    path = repo / "test" / "data" / "two_link_arm.osim"
    report = compare(load_model(path), path, 200, 2)["quantities"]
    assert report["generalized_forces"]["max_rel"] < 1e-6
    assert report["contact_force"]["max_rel"] < 1e-6
    assert report["contact_torque"]["max_rel"] < 1e-6
    assert report["muscle_tendon_length_far_from_switch"]["max_abs"] < 1e-8
    assert report["moment_arm_far_from_switch"]["max_abs"] < 1e-6
    assert report["muscle_force_far_from_switch"]["max_rel"] < 1e-5


def test_edits_reach_every_function(repo):
    """Muscle, mass and contact edits, applied to our model and to OpenSim's (in its process)."""
    edits = ModelEdits.from_yaml(repo / "config" / "model_edits_example.yaml").merged(
        ModelEdits.from_yaml(repo / "config" / "model_edits_soft_heels.yaml"))
    model = load_model(GAIT_MODEL, edits)
    assert model.total_mass == pytest.approx(62 * 1.1)
    report = compare(model, GAIT_MODEL, 30, 3)["quantities"]
    assert report["total_mass"]["max_abs"] < 1e-9
    assert report["generalized_forces"]["max_rel"] < 1e-6
    assert report["muscle_force_far_from_switch"]["max_rel"] < 1e-4
    for name in ("contact_force", "contact_force_moving_belt"):
        assert report[name]["max_rel"] < 1e-6, name


def test_model_check_cli_json(capsys):
    assert main(["model-check", "--model", str(BLOCK), "--states", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["states"] == 5 and out["compliant_muscles"] == []
    for name in ("generalized_forces", "muscle_tendon_length", "moment_arm", "muscle_force",
                 "contact_force"):
        assert set(out["quantities"][name]) >= {"max_abs", "max_rel"}
    assert out["quantities"]["contact_force"]["max_rel"] < 1e-6


def test_moving_points_freeze_outside_the_coordinate_range(repo):
    """OpenSim clamps a MovingPathPoint's coordinate to its range; so do we (lengths)."""
    path = repo / "test" / "data" / "two_link_arm.osim"
    model = load_model(path)
    q = np.array([[0.3, -0.3], [-0.5, -0.1], [1.0, 0.0]])  # elbow range starts at 0
    ref = run_opensim(path, model.coordinate_names, model.muscle_names, model.contact_names,
                      ["muscle_tendon_length"], q)
    ours = np.array(model.muscle_tendon_lengths.map(3)(q.T)).T
    assert np.allclose(ours, ref["muscle_tendon_length"], atol=1e-12)


def test_model_check_compares_compliant_tendons_like_with_like(repo, capsys):
    """With compliant Achilles tendons both sides get the same normalized tendon forces and
    rates: tendon forces, metabolic rates (at those fibers) and the fiber-tendon equilibrium
    residual agree away from the switches, and the report names the compliant muscles."""
    edits = repo / "config" / "model_edits_compliant_achilles.yaml"
    assert main(["model-check", "--model", str(GAIT_MODEL), "--edits", str(edits), "--states", "30",
                 "--seed", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["compliant_muscles"] == ["gastroc_r", "soleus_r", "gastroc_l", "soleus_l"]
    report = out["quantities"]
    assert report["tendon_equilibrium_residual"]["count"] == 30 * 4
    assert report["tendon_equilibrium_residual_far_from_switch"]["max_abs"] < 1e-7
    assert report["tendon_equilibrium_residual"]["max_abs"] < 0.01
    assert report["muscle_force_far_from_switch"]["max_rel"] < 1e-6
    assert report["muscle_force"]["max_rel"] < 0.01
    err = report["metabolic_rate_far_from_switch_and_corner"]
    assert err["max_rel"] < 1e-6 and err["max_abs"] < 1e-4
    assert report["activation_rate"]["max_rel"] < 1e-9
