"""`treadgait validate` and the human reference it bundles: the data scale as walking does (speed =
step length x cadence), interpolation between speed classes returns each class at its own
speed, the measures of a coarse prediction are its own curves' and match its measures, z and
trends are what their definitions give, the reference motion's cycle is the half cycle and its
mirror, and a speed out of range is refused before any solve."""
import json
import subprocess
import sys

import numpy as np
import pytest

from treadgait_ros.errors import InputError
from treadgait_ros.metrics.gait_cycle import cycle_curves
from treadgait_ros.metrics.human_comparison import compare, human_measures, reference_curves, trends
from treadgait_ros.models import ModelEdits
from treadgait_ros.reports.validation_report import edits_summary
from treadgait_ros.metrics.human_reference import CLASSES, HumanAtSpeed, HumanWalking, fukuchi_subject, leg_length
from treadgait_ros.models.naming import value_path
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.surface import SurfaceKind
from treadgait_ros.studies.validation import reference_speed, validate

G = 9.81


@pytest.fixture(scope="module")
def human():
    return HumanWalking()


@pytest.fixture(scope="module")
def service():
    return GaitService.from_files(intervals=8)


def test_each_class_walks_at_its_step_length_times_cadence(human):
    """v_hat = step_hat x cadence_hat within 5 % for every class (both scaled by the same L)."""
    for c in CLASSES:
        v = human.parameters["Dimensionless Speed"][c][0]
        step = human.parameters["Dimensionless Step Length"][c][0]
        cadence = human.parameters["Dimensionless Cadence"][c][0]
        assert step * cadence == pytest.approx(v, rel=0.05), c


def test_at_a_class_speed_the_class_itself_comes_back(human):
    legs = 0.9
    for i, c in enumerate(CLASSES):
        v = human.speeds[i] * np.sqrt(G * legs)
        at = human.at_speed(v, legs)
        assert not at.extrapolated
        mean, sd = human.parameters["Max Knee Flex (swing) [deg]"][c]
        assert at.measures["peak_knee_flexion_deg"] == pytest.approx((mean, sd))
        assert at.measures["step_length_m"][0] == pytest.approx(human.parameters["Dimensionless Step Length"][c][0] * legs)
        np.testing.assert_allclose(at.curves["knee_angle_r"][1], human.curves["knee_angle_r"][1][c][0])
        # walking speed = step length x cadence, in metres per second
        assert at.measures["step_length_m"][0] * at.measures["cadence_steps_per_min"][0] / 60.0 == \
            pytest.approx(v, rel=0.05)


def test_between_classes_values_lie_between_and_outside_is_flagged(human):
    legs = 0.9
    lo, hi = (human.speeds[1:3] * np.sqrt(G * legs))
    a, b, mid = (human.at_speed(v, legs).measures["first_peak_vgrf_bw"][0] for v in (lo, hi, 0.5 * (lo + hi)))
    assert min(a, b) <= mid <= max(a, b) and mid == pytest.approx(0.5 * (a + b))
    assert human.at_speed(0.1, legs).extrapolated and human.at_speed(3.0, legs).extrapolated
    with pytest.raises(ValueError, match="-1"):
        human.at_speed(-1.0, legs)


def test_leg_length_is_a_standing_leg(service):
    """0.8-1.0 m for the bundled adult model (1.8 m tall), and below the standing pelvis height
    of the reference (pelvis origin above the hip joint) at its highest."""
    legs = leg_length(service.model)
    assert 0.8 < legs < 1.0
    pelvis = service.predictor.reference.columns[value_path(service.model, "pelvis_ty")]
    assert legs < max(pelvis)


def test_z_and_within_follow_their_definitions():
    at = HumanAtSpeed(1.2, 0.9, 0.4, False, {}, {"step_length_m": (0.65, 0.04), "cadence_steps_per_min": (110.0, 8.0)})
    out = compare({"step_length_m": 0.58, "cadence_steps_per_min": 130.0, "not_human": 1.0}, at)
    assert set(out) == {"step_length_m", "cadence_steps_per_min"}
    assert out["step_length_m"]["z"] == pytest.approx(-1.75) and out["step_length_m"]["within"]
    assert out["cadence_steps_per_min"]["z"] == pytest.approx(2.5) and not out["cadence_steps_per_min"]["within"]


def test_trends_compare_signs_in_speed_order_and_skip_what_is_not_finite():
    predicted = [{"step_length_m": 0.7, "first_peak_vgrf_bw": 1.0}, {"step_length_m": 0.5, "first_peak_vgrf_bw": np.nan},
                 {"step_length_m": 0.6, "first_peak_vgrf_bw": 1.1}]
    human = [{"step_length_m": 0.8, "first_peak_vgrf_bw": 1.2}, {"step_length_m": 0.5, "first_peak_vgrf_bw": 1.0},
             {"step_length_m": 0.65, "first_peak_vgrf_bw": 1.1}]
    out = trends([1.8, 0.7, 1.2], predicted, human)
    assert out == {"step_length_m": {"predicted": [1, 1], "human": [1, 1], "agree": True}}
    flat = trends([0.7, 1.2], [{"step_length_m": 0.600}, {"step_length_m": 0.603}],
                  [{"step_length_m": 0.5}, {"step_length_m": 0.6}])   # +0.5 %: no change
    assert flat["step_length_m"] == {"predicted": [0], "human": [1], "agree": False}


def test_the_reference_cycle_is_the_half_cycle_and_its_mirror(service):
    model, predictor = service.model, service.predictor
    curves = reference_curves(model, predictor.reference, predictor.structure)
    ref = predictor.reference
    hip_r = np.rad2deg(ref.columns[value_path(model, "hip_flexion_r")])
    hip_l = np.rad2deg(ref.columns[value_path(model, "hip_flexion_l")])
    pct, hip = curves["hip_flexion_r"]
    assert hip[0] == pytest.approx(hip_r[0])
    assert np.interp(50.0, pct, hip) == pytest.approx(hip_l[0], abs=0.5)   # the left leg half a cycle on
    assert reference_speed(model, ref, predictor.structure) == pytest.approx(1.33, abs=0.01)


def test_the_data_kept_aside_are_read_with_braking_as_a_magnitude():
    rows = fukuchi_subject()
    assert [r["belt_speed_m_s"] for r in rows] == [1.3, 1.49, 1.69, 1.88]
    assert all(r["ap_braking_peak_bw"] > 0 for r in rows)


@pytest.fixture(scope="module")
def validated(tmp_path_factory):
    out = tmp_path_factory.mktemp("validate")
    proc = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "validate", "--intervals", "8",
                           "--speeds", "0.8", "1.2", "--out", str(out), "--json"], capture_output=True, text=True,
                          timeout=900)
    return out, proc


def test_validate_writes_its_report_figures_and_predictions(validated, repo):
    out, proc = validated
    assert proc.returncode == 0, proc.stderr[-2000:]
    report = json.loads(proc.stdout)
    assert report == json.loads((out / "validation.json").read_text())
    speeds = [s["speed_mps"] for s in report["speeds"]]
    assert speeds == [0.8, 1.2, report["reference_rmse"]["speed_mps"]]
    for name in ("validation.md", "validation.csv", "curves_vs_human.png", "trends_vs_human.png",
                 "treadmill_0.8/stride.sto", "treadmill_1.2/measures.json"):
        assert (out / name).stat().st_size > 0, name
    rows = (out / "validation.csv").read_text().splitlines()
    assert len(rows) == 1 + report["compared"]
    assert report["within"] == sum(c["within"] for s in report["speeds"] for c in s["comparison"].values())
    for s in report["speeds"]:
        for c in s["comparison"].values():
            assert c["z"] == pytest.approx((c["predicted"] - c["human_mean"]) / c["human_sd"])
    assert set(report["trends"]) >= {"step_length_m", "step_time_s", "first_peak_vgrf_bw", "peak_thigh_extension_deg",
                                     "peak_ankle_plantarflexion_deg"}
    assert all(len(t["predicted"]) == 1 for t in report["trends"].values())   # over 0.8 and 1.2 only
    assert all(0.0 < x < 20.0 for x in report["reference_rmse"]["rmse_deg"].values())
    assert "| peak_knee_flexion_deg |" in (out / "validation.md").read_text()
    # the default model: config/gait.yaml's model_edits, compliant tendons then heel pads
    defaults = ModelEdits.from_yamls([repo / "config" / "model_edits_compliant_tendons.yaml",
                                      repo / "config" / "model_edits_heel_pads.yaml"])
    assert report["model_file"].endswith("2D_gait.osim") and report["model_edits"] == defaults.as_dict()
    assert f"2D_gait.osim, edits {edits_summary(defaults.as_dict())}" in (out / "validation.md").read_text()


def test_the_report_names_the_edits_that_change_the_model(repo):
    edits = ModelEdits.from_yamls([repo / "config" / "model_edits_heel_pads.yaml"]).as_dict()
    assert edits_summary(edits) == ("contact_dissipation_scale {'contactHeel_r': 0.375, 'contactHeel_l': 0.375, "
                             "'contactFront_r': 0.375, 'contactFront_l': 0.375}")


def test_validate_measures_are_the_predictions_own(validated, service):
    """The measures in the report equal those recomputed from the prediction's files' measures and
    curves: step time and cadence agree, and the first vGRF peak is the curve's largest value
    before mid-stance."""
    out, _ = validated
    report = json.loads((out / "validation.json").read_text())
    m = json.loads((out / "treadmill_1.2" / "measures.json").read_text())
    p = report["speeds"][1]["predicted"]
    assert p["step_time_s"] == pytest.approx(m["step_time_s"])
    assert p["cadence_steps_per_min"] == pytest.approx(60.0 / m["step_time_s"])
    assert p["peak_hip_extension_deg"] == pytest.approx(m["peak_hip_extension_deg"])
    assert p["first_peak_vgrf_bw"] <= m["peak_vgrf_bw"] + 1e-9
    assert p["stance_fraction"] == pytest.approx(m["stance_time_r_s"] / m["stride_time_s"]) and 0.5 < p["stance_fraction"] < 0.8
    assert p["double_support_fraction"] == pytest.approx(2 * (p["stance_fraction"] - 0.5))   # symmetric gait


def test_a_coarse_prediction_measures_from_its_own_curves(service):
    surface = service.surface(1.0, SurfaceKind.TREADMILL)
    result = service.predict(surface)
    p = human_measures(service.model, result)
    pct, vgrf = cycle_curves(service.model, result)["vgrf_r"]
    assert max(p["first_peak_vgrf_bw"], p["second_peak_vgrf_bw"]) == pytest.approx(vgrf.max())
    assert p["knee_flexion_at_contact_deg"] == pytest.approx(-cycle_curves(service.model, result)["knee_angle_r"][1][0])


def test_a_speed_out_of_range_is_refused_before_any_solve(service):
    with pytest.raises(InputError, match="3.5"):
        validate(service, [1.2, 3.5], SurfaceKind.TREADMILL)
