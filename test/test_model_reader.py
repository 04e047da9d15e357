"""Reading .osim files: what 2D_gait.osim holds, the block model, SimmSpline, model edits
and the errors for what the reader does not support (no OpenSim needed)."""
import math

import numpy as np
import pytest

from treadgait_ros.cli.main import main
from treadgait_ros.errors import InputError, ModelError
from treadgait_ros.models import GAIT_MODEL, ModelEdits, load_model
from treadgait_ros.models.osim_reader import read_osim
from treadgait_ros.models.splines import simm_spline_expr
from treadgait_ros.planning import GaitService

BLOCK = GAIT_MODEL.parents[1] / "block" / "block_on_belt.osim"
GAIT_COORDINATES = ["pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_l", "hip_flexion_r",
                    "knee_angle_l", "knee_angle_r", "ankle_angle_l", "ankle_angle_r", "lumbar"]


@pytest.fixture(scope="module")
def gait():
    return load_model(GAIT_MODEL)


def test_gait_model_contents(gait):
    assert gait.total_mass == pytest.approx(62.0, abs=1e-9)
    assert gait.coordinate_names == GAIT_COORDINATES
    assert len(gait.body_names) == 12 and gait.body_names[0] == "pelvis"
    assert gait.muscle_names[:3] == ["hamstrings_r", "bifemsh_r", "glut_max_r"]
    assert len(gait.muscle_names) == 18
    assert gait.actuator_names == ["lumbarAct"]
    assert gait.contact_names == ["contactHeel_r", "contactHeel_l", "contactFront_r",
                                  "contactFront_l"]
    assert gait.coordinate_range("hip_flexion_r") == pytest.approx((-math.pi / 3, 2 * math.pi / 3))
    assert gait.coordinate_range("pelvis_tx") == (-5.0, 5.0)
    assert np.allclose(gait.gravity, [0, -9.80665, 0])
    assert np.allclose(gait.actuator_control_bounds, [[-150], [150]])
    assert np.allclose(gait.muscle_control_bounds[0], 0.01)
    soleus = gait.muscles[gait.muscle_names.index("soleus_r")]
    assert soleus.activation_time_constant == pytest.approx(0.015)
    assert soleus.deactivation_time_constant == pytest.approx(0.060)
    assert soleus.fiber_damping == pytest.approx(0.01)
    contact = gait.spec.contacts[0]
    assert (contact.stiffness, contact.dissipation, contact.transition_velocity) == (3067776, 2, 0.2)
    assert (contact.hertz_smoothing, contact.hunt_crossley_smoothing) == (300, 50)
    kinds = {p.kind for m in gait.muscles for p in m.path}
    assert kinds == {"fixed", "conditional", "moving"}


def test_unknown_names_are_input_errors(gait):
    with pytest.raises(InputError, match="knee_r"):
        gait.coordinate_range("knee_r")
    with pytest.raises(InputError, match="femur"):
        gait.point_position("femur", [0, 0, 0])


def test_block_model_without_muscles():
    block = load_model(BLOCK)
    assert block.muscle_names == [] and block.n_muscles == 0
    assert block.coordinate_names == ["block_rz", "block_tx", "block_ty"]
    assert len(block.actuator_names) == 3 and block.contact_names == ["block_contact"]
    assert block.total_mass == pytest.approx(62.0)
    residual = block.dynamics_residual([0, 0, 0.2], [0, 0, 0], [0, 0, 0], [], [], [0, 0, 0], 0.0)
    assert float(residual[2]) == pytest.approx(-62 * 9.80665, rel=1e-9)  # in the air
    assert block.muscle_tendon_lengths([0, 0, 0.1]).shape == (0, 1)
    u = [0.1, 0.2, 0.3]
    assert np.allclose(np.array(block.actuator_generalized_forces(u)).ravel(),
                       [0.3 * 60, 0.1 * 600, 0.2 * 600])


def test_simm_spline_interpolates_is_c2_and_extrapolates_linearly():
    x = [-2.0944, -1.5708, -1.0472, -0.5, 0.0, 0.1745, 2.0944]
    y = [0.0156, 0.0275, 0.0366, 0.0450, 0.0618, 0.0733, 0.0573]
    def f(t):
        return float(simm_spline_expr(x, y, t))
    assert np.allclose([f(t) for t in x], y, atol=1e-12)
    h = 1e-4
    def d2(t):
        return (f(t + h) - 2 * f(t) + f(t - h)) / h ** 2
    for knot in x[1:-1]:
        assert d2(knot - 3 * h) == pytest.approx(d2(knot + 3 * h), abs=0.05)
    slope = (f(x[-1] + 0.2) - f(x[-1] + 0.1)) / 0.1
    assert f(x[-1] + 0.3) - f(x[-1] + 0.2) == pytest.approx(0.1 * slope, rel=1e-9)
    assert float(simm_spline_expr([0, 2], [1, 5], 1.5)) == pytest.approx(4.0)


def test_edits_from_yaml_scale_mass_and_muscles(repo, gait):
    edits = ModelEdits.from_yaml(repo / "config" / "model_edits_example.yaml")
    edited = load_model(GAIT_MODEL, edits)
    assert edited.total_mass == pytest.approx(68.2)
    q, a = np.array([-0.2, 0, 0.9, 0.3, 0.3, -0.4, -0.4, 0.1, 0.1, 0.1]), np.full(18, 0.5)
    zeros = np.zeros(10)
    assert np.allclose(edited.generalized_forces(q, zeros, zeros), 1.1 * gait.generalized_forces(q, zeros, zeros))
    ratio = np.array(edited.muscle_forces(a, [], q, zeros)).ravel() / np.array(gait.muscle_forces(a, [], q, zeros)).ravel()
    expected = [0.5 if n in ("soleus_r", "gastroc_r") else 1.0 for n in gait.muscle_names]
    assert np.allclose(ratio, expected)
    args = ModelEdits.from_args(["soleus_l=0.25"], 0.9)
    assert args.merged(edits).muscle_force_scale == {"soleus_l": 0.25, "soleus_r": 0.5, "gastroc_r": 0.5}
    heels = ModelEdits(contact_stiffness_scale={"contactHeel_r": 0.5}).merged(
        ModelEdits(contact_stiffness_scale={"contactHeel_r": 0.5, "contactHeel_l": 2}))
    assert heels.contact_stiffness_scale == {"contactHeel_r": 0.25, "contactHeel_l": 2.0}


def test_edits_files_apply_in_order(repo):
    """`--edits A --edits B` (ModelEdits.from_yamls, GaitService.from_files): B after A, factors
    multiplying, both after the settings' model_edits; none is no edit."""
    config = repo / "config"
    both = ModelEdits.from_yamls([config / "model_edits_compliant_tendons.yaml", config / "model_edits_heel_pads.yaml"])
    assert both.compliant_tendons == ("all",) and both.tendon_strain["soleus_r"] == 0.1
    assert both.contact_dissipation_scale == {f"contact{p}_{s}": 0.375 for p in ("Heel", "Front") for s in "rl"}
    twice = ModelEdits.from_yamls([config / "model_edits_soft_heels.yaml"] * 2)
    assert twice.contact_stiffness_scale == {"contactHeel_r": 0.25, "contactHeel_l": 0.25}
    assert ModelEdits.from_yamls([]) is None
    service = GaitService.from_files(edits_file=[config / "model_edits_soft_heels.yaml"] * 2)
    assert service.edits == both.merged(twice)   # config/gait.yaml's model_edits first
    assert service.model.spec.contacts == both.merged(twice).apply(read_osim(GAIT_MODEL)).contacts
    paper = GaitService.from_files("paper_gait.yaml", edits_file=[config / "model_edits_soft_heels.yaml"] * 2)
    assert paper.edits == twice and paper.settings.model_edits == (config / "model_edits_soft_heels.yaml",) * 2


def test_contact_edits_equal_the_same_change_in_the_file(repo, gait, tmp_path):
    """The soft-heels edits give the contact forces of a copy of the .osim whose heel
    stiffness is halved; the forefoot contacts stay the model's."""
    edited = load_model(GAIT_MODEL, ModelEdits.from_yaml(repo / "config" / "model_edits_soft_heels.yaml"))
    text = GAIT_MODEL.read_text()
    heel = "<stiffness>3067776</stiffness>"
    blocks = text.split("<SmoothSphereHalfSpaceForce ")
    for i, block in enumerate(blocks):
        if block.startswith('name="contactHeel_'):
            assert heel in block
            blocks[i] = block.replace(heel, "<stiffness>1533888</stiffness>")
    path = tmp_path / "soft_heels.osim"
    path.write_text("<SmoothSphereHalfSpaceForce ".join(blocks))
    by_file = load_model(path)
    # standing, the pelvis low enough that heels and forefeet indent the ground
    q, qd = np.array([-0.05, 0.0, 0.90, 0.2, -0.1, -0.1, -0.05, 0.05, 0.1, 0.0]), np.full(10, 0.1)
    ours, theirs, base = (np.array(m.contact_forces(q, qd, -1.2)[0]) for m in (edited, by_file, gait))
    heels = [i for i, name in enumerate(gait.contact_names) if "Heel" in name]
    assert np.abs(base[:, heels]).max() > 10.0   # the heels carry load in this state
    assert np.allclose(ours, theirs, rtol=1e-12, atol=1e-9)
    assert not np.allclose(ours[:, heels], base[:, heels], rtol=1e-3)
    front = [i for i in range(gait.n_contacts) if i not in heels]
    assert np.allclose(ours[:, front], base[:, front], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("bad, match", [
    (dict(muscle_force_scale={"soleus": 0.5}), "soleus"),
    (dict(contact_stiffness_scale={"contactHeel": 0.5}), "contactHeel"),
    (dict(contact_dissipation_scale={"contactFront_l": 0.0}), "contactFront_l"),
    (dict(muscle_force_scale={"soleus_r": -1}), "soleus_r"),
    (dict(mass_scale=0), "mass_scale"),
])
def test_bad_edits_are_input_errors(bad, match):
    with pytest.raises(InputError, match=match):
        load_model(GAIT_MODEL, ModelEdits(**bad))


def test_bad_edit_files_and_arguments(tmp_path):
    path = tmp_path / "edits.yaml"
    path.write_text("model_edits:\n  ros__parameters:\n    mass_scal: 1.1\n")
    with pytest.raises(InputError, match="mass_scal"):
        ModelEdits.from_yaml(path)
    with pytest.raises(InputError, match="not found"):
        ModelEdits.from_yaml(tmp_path / "missing.yaml")
    with pytest.raises(InputError, match="soleus_r"):
        ModelEdits.from_args(["soleus_r"])


def _variant(tmp_path, old, new, source=BLOCK):
    text = source.read_text()
    assert old in text
    path = tmp_path / "variant.osim"
    path.write_text(text.replace(old, new))
    return path


MARKERS = ('<MarkerSet name="markerset"><objects><Marker name="toe_marker"><socket_parent_frame>'
           '/bodyset/block</socket_parent_frame></Marker></objects></MarkerSet>')


@pytest.mark.parametrize("old, new, match", [
    ("PlanarJoint", "CustomJoint", "CustomJoint 'block_to_ground'.*planar"),
    ("<ContactGeometrySet", MARKERS + "<ContactGeometrySet", "Marker 'toe_marker'"),
    ("<SmoothSphereHalfSpaceForce", "<PointActuator name='pusher'><body>block</body>"
     "</PointActuator><SmoothSphereHalfSpaceForce", "PointActuator 'pusher'"),
    ("<mass>62</mass>", "<mass>62</mass><WrapObjectSet><objects><WrapCylinder name='w'/>"
     "</objects></WrapObjectSet>", "WrapObjectSet"),
    ("<mass>62</mass>", "<mass>62</mass><mass_centre>0 0 0</mass_centre>", "mass_centre"),
    ("<orientation>0 0 0</orientation>", "<orientation>0.1 0 0</orientation>", "planar"),
    ("<Ground", "<gravity>0 -9.8 1</gravity><Ground", "planar"),
    ("<BodySet", "<ConstraintSet><objects><WeldConstraint name='glue'/></objects>"
     "</ConstraintSet><BodySet", "WeldConstraint 'glue'"),
    ("<default_value>0.1</default_value>", "<locked>true</locked>", "locked"),
    ("<mass>62</mass>", "<mass>sixty</mass>", "sixty"),
    ("<SmoothSphereHalfSpaceForce", "<SpringGeneralizedForce name='s'><coordinate>nowhere</coordinate>"
     "</SpringGeneralizedForce><SmoothSphereHalfSpaceForce", "SpringGeneralizedForce 's'.*'nowhere' not found"),
    ("<SmoothSphereHalfSpaceForce", "<SpringGeneralizedForce name='s'><coordinate>block_ty</coordinate>"
     "<stifness>3</stifness></SpringGeneralizedForce><SmoothSphereHalfSpaceForce", "<stifness>"),
])
def test_unsupported_elements_raise_model_error_naming_them(tmp_path, old, new, match):
    with pytest.raises(ModelError, match=match):
        read_osim(_variant(tmp_path, old, new))


def test_spring_generalized_force_is_read(tmp_path):
    """SpringGeneralizedForce: -stiffness (q - rest_length) - viscosity qd on its coordinate."""
    path = _variant(tmp_path, "<SmoothSphereHalfSpaceForce",
                    "<SpringGeneralizedForce name='s'><coordinate>block_ty</coordinate><stiffness>3</stiffness>"
                    "<rest_length>0.1</rest_length><viscosity>2</viscosity></SpringGeneralizedForce>"
                    "<SmoothSphereHalfSpaceForce")
    model = load_model(path)
    k = model.coordinate_names.index("block_ty")
    q, qd = np.full(model.nq, 0.5), np.full(model.nq, -1.0)
    tau = np.asarray(model.spring_generalized_forces(q, qd)).ravel()
    assert tau[k] == pytest.approx(-3 * (0.5 - 0.1) + 2.0) and np.count_nonzero(tau) == 1
    qdd = np.zeros(model.nq)
    a, ft, u, vb = np.zeros(0), np.zeros(0), np.zeros(model.n_actuators), np.zeros(model.n_contacts)
    with_spring = np.asarray(model.dynamics_residual(q, qd, qdd, a, ft, u, vb)).ravel()
    without = np.asarray(load_model(BLOCK).dynamics_residual(q, qd, qdd, a, ft, u, vb)).ravel()
    assert with_spring - without == pytest.approx(tau)


def test_unsupported_path_elements(tmp_path, repo):
    arm = repo / "test" / "data" / "two_link_arm.osim"
    wrap = "<PathWrapSet>\n\t\t\t\t\t\t\t<objects><PathWrap name='over_elbow'/></objects>"
    with pytest.raises(ModelError, match="PathWrapSet"):
        read_osim(_variant(tmp_path, "<PathWrapSet>\n\t\t\t\t\t\t\t<objects />", wrap, arm))
    with pytest.raises(ModelError, match="PiecewiseLinearFunction"):
        read_osim(_variant(tmp_path, "Constant>", "PiecewiseLinearFunction>", arm))


def test_compliant_tendons_are_read(tmp_path, repo):
    """ignore_tendon_compliance false makes a muscle compliant, with its file's tendon strain at
    one normalized force (0.049, OpenSim's default, when absent)."""
    arm = repo / "test" / "data" / "two_link_arm.osim"
    rigid = read_osim(arm)
    assert all(m.ignore_tendon_compliance for m in rigid.muscles)
    compliant = read_osim(_variant(tmp_path, "<ignore_tendon_compliance>true", "<ignore_tendon_compliance>false", arm))
    assert not any(m.ignore_tendon_compliance for m in compliant.muscles)
    assert all(m.tendon_strain_at_one_norm_force == pytest.approx(0.049) for m in compliant.muscles)
    gait = read_osim(GAIT_MODEL)
    assert all(m.ignore_tendon_compliance and m.tendon_strain_at_one_norm_force == pytest.approx(0.049)
               for m in gait.muscles)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ModelError, match="not found"):
        read_osim(tmp_path / "nothing.osim")
    bad = tmp_path / "bad.osim"
    bad.write_text("<OpenSimDocument><Model>")
    with pytest.raises(ModelError, match="not valid XML"):
        read_osim(bad)


@pytest.mark.parametrize("argv, match", [
    (["--model", "test/data/unsupported_custom_joint.osim"], "CustomJoint 'block_to_ground'"),
    (["--model", "no/such/model.osim"], "not found"),
    (["--model", str(GAIT_MODEL), "--scale-muscle", "soleus=0.5"], "unknown muscle"),
])
def test_model_check_cli_errors_exit_2_with_one_line(repo, monkeypatch, capsys, argv, match):
    monkeypatch.chdir(repo)
    assert main(["model-check", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and match in err


def test_missing_opensim_is_a_clear_error(repo, monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("TREADGAIT_OPENSIM_PYTHON", str(tmp_path / "no-python"))
    assert main(["model-check", "--model", str(BLOCK), "--states", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "OpenSim interpreter not found" in err
