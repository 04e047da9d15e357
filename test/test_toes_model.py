"""The bundled toes model (treadgait_ros/data/moco2d_toes/): what scripts/make_toes_model.py
writes, what it holds, and that with straight, still toes it is the welded model it came from
(test_model_vs_opensim checks it against OpenSim)."""
import subprocess
import sys

import numpy as np
import pytest

from treadgait_ros.cli.main import main
from treadgait_ros.models import GAIT_MODEL, TOES_MODEL, load_model
from treadgait_ros.errors import InputError
from treadgait_ros.io.sto import StoTable, read_sto
from treadgait_ros.problems.gait_cycle import reference_coordinates
from treadgait_ros.problems.gait_structure import gait_structure

REPO = TOES_MODEL.parents[3]
FILES = ("2D_gait_toes.osim", "referenceCoordinates.sto")


@pytest.fixture(scope="module")
def models():
    return load_model(GAIT_MODEL), load_model(TOES_MODEL)


def test_bundled_files_are_what_the_script_writes(tmp_path):
    subprocess.run([sys.executable, str(REPO / "scripts" / "make_toes_model.py"), str(tmp_path)], check=True)
    for name in FILES:
        assert (tmp_path / name).read_bytes() == (TOES_MODEL.parent / name).read_bytes(), name


def test_toes_model_contents(models):
    welded, toes = models
    assert toes.coordinate_names == welded.coordinate_names[:-1] + ["mtp_angle_l", "mtp_angle_r", "lumbar"]
    assert toes.coordinate_range("mtp_angle_r") == pytest.approx(np.radians([-30.0, 60.0]))
    assert toes.contact_names == ["contactHeel_r", "contactHeel_l", "contactFront_r", "contactToe_r",
                                  "contactFront_l", "contactToe_l"]
    assert toes.total_mass == pytest.approx(welded.total_mass, abs=1e-12)
    assert toes.muscle_names == welded.muscle_names
    q, qd = np.zeros(toes.nq), np.zeros(toes.nq)
    q[9:11], qd[9:11] = (0.2, -0.1), (1.0, 2.0)   # mtp_angle_l, mtp_angle_r
    tau = np.asarray(toes.spring_generalized_forces(q, qd)).ravel()
    assert tau[9:11] == pytest.approx([-25 * 0.2 - 0.03 * 1.0, 25 * 0.1 - 0.03 * 2.0])
    assert np.count_nonzero(tau) == 2
    # with straight toes the toe sphere sits level with the front sphere in the foot's frame,
    # 4.5 cm ahead of the mtp joint, so a flat forefoot rests on both
    q = np.zeros(toes.nq)
    x, y, angle = np.asarray(toes.body_poses(q))[:, toes.body_names.index("calcn_r")]
    rotation = np.array([[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]])
    centres = rotation @ (np.asarray(toes.contact_sphere_centres(q))[:2] - [[x], [y]])
    front, toe = centres[:, 2], centres[:, 3]
    assert toe[1] == pytest.approx(front[1], abs=1e-9)
    assert 0.02 < toe[0] - front[0] < 0.045


def test_straight_still_toes_are_the_welded_model(models):
    """Random states with the mtp joints at 0 and still: every generalized force but the mtp
    ones, the centre of mass, muscle lengths and moment arms, and the heel and front contact
    forces equal the welded model's."""
    welded, toes = models
    rng = np.random.default_rng(4)
    keep = [toes.coordinate_names.index(n) for n in welded.coordinate_names]
    for _ in range(20):
        q, qd, qdd = (rng.normal(0, s, welded.nq) for s in (0.3, 1.0, 5.0))
        q[2] += 0.9   # pelvis_ty: the feet near the floor
        Q, QD, QDD = (np.zeros(toes.nq) for _ in range(3))
        Q[keep], QD[keep], QDD[keep] = q, qd, qdd
        assert np.asarray(toes.generalized_forces(Q, QD, QDD)).ravel()[keep] == \
            pytest.approx(np.asarray(welded.generalized_forces(q, qd, qdd)).ravel(), rel=1e-10, abs=1e-9)
        assert np.asarray(toes.com_position(Q)) == pytest.approx(np.asarray(welded.com_position(q)), abs=1e-12)
        assert np.asarray(toes.muscle_tendon_lengths(Q)) == \
            pytest.approx(np.asarray(welded.muscle_tendon_lengths(q)), abs=1e-12)
        assert np.asarray(toes.moment_arms(Q))[:, keep] == \
            pytest.approx(np.asarray(welded.moment_arms(q)), abs=1e-12)
        f_toes = np.asarray(toes.contact_forces(Q, QD, 0.3)[0])
        f_welded = np.asarray(welded.contact_forces(q, qd, 0.3)[0])
        same = [toes.contact_names.index(n) for n in welded.contact_names]
        assert f_toes[:, same] == pytest.approx(f_welded, abs=1e-9)


def test_reference_holds_the_original_and_straight_toes():
    original = read_sto(GAIT_MODEL.parent / "referenceCoordinates.sto")
    toes = read_sto(TOES_MODEL.parent / "referenceCoordinates.sto")
    assert np.array_equal(toes.time, original.time)
    for label, values in original.columns.items():
        assert np.array_equal(toes.columns[label], values), label
    for side in "rl":
        assert not np.any(toes.columns[f"/jointset/mtp_{side}/mtp_angle_{side}/value"])


def test_the_toes_model_with_the_welded_reference_is_a_clear_error(tmp_path, capsys):
    argv = ["predict", "--belt-speed", "1.2", "--model", str(TOES_MODEL), "--intervals", "4", "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "lacks the column(s) '/jointset/mtp_l/mtp_angle_l/value', '/jointset/mtp_r/mtp_angle_r/value'" in err
    assert "moco2d_toes/referenceCoordinates.sto" in err and not any((tmp_path / "out").glob("*"))


def test_a_missing_column_of_another_model_gets_no_toes_hint(models):
    welded, _ = models
    reference = read_sto(TOES_MODEL.parent / "referenceCoordinates.sto")
    label = "/jointset/knee_l/knee_angle_l/value"
    lacking = StoTable(reference.time, {k: v for k, v in reference.columns.items() if k != label},
                       reference.metadata)
    with pytest.raises(InputError, match=f"lacks the column\\(s\\) '{label}'") as err:
        reference_coordinates(welded, lacking, gait_structure(welded), treadmill=True)
    assert "moco2d_toes" not in str(err.value)
