"""Treadmill protocols beyond one steady speed, as physics: a grade rotates gravity, split belts
reproduce the tied gait at equal speeds, per-side measures on a stride with known events.

Coarse mesh (conftest), from conftest's cold gait; the 50-interval numbers of the README are
the benchmark's (`treadgait predict --incline 5`, `--right-belt-speed`).
"""
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import COARSE_SPEED, UNEDITED_CONFIG
from treadgait_ros.errors import InputError
from treadgait_ros.metrics.asymmetry import side_measures
from treadgait_ros.metrics.gait import StrideData
from treadgait_ros.models.naming import coordinate_kinds, value_path
from treadgait_ros.planning import GaitPlayback, plan_from_result
from treadgait_ros.problems.gait_prediction import GaitPredictor, stride_powers
from treadgait_ros.problems.gait_transition import SpeedRamp, end_state, predict_transition
from treadgait_ros.problems.surface import Surface, graded_gravity
from test_gait import _scheme_average

GRADE = 5.0   # deg


@pytest.fixture(scope="module")
def predictor(coarse_gait):
    settings, model, _ = coarse_gait
    return GaitPredictor(model, settings)


@pytest.fixture(scope="module")
def uphill(coarse_gait, predictor):
    """5 deg uphill at COARSE_SPEED, from the level gait."""
    return predictor.predict(Surface("treadmill", COARSE_SPEED, grade_deg=GRADE), guess=coarse_gait[2].half)


@pytest.fixture(scope="module")
def tied_split(coarse_gait, predictor):
    """The split-belt problem at equal belt speeds, from the level gait's full stride."""
    return predictor.predict(Surface("treadmill", COARSE_SPEED, right_speed=COARSE_SPEED), guess=coarse_gait[2].half)


def test_gravity_generalized_forces_are_the_static_load(coarse_gait):
    """At rest (qd = qdd = 0) the generalized forces a motion needs are minus gravity's: what
    gravity adds to the residual in a field of its own (dynamics_residual_in)."""
    model = coarse_gait[1]
    rng = np.random.default_rng(3)
    zeros = np.zeros(model.nq)
    for _ in range(3):
        q = rng.uniform(-0.5, 0.5, model.nq)
        a, u = np.full(model.n_muscles, 0.1), np.zeros(model.n_actuators)
        static = np.asarray(model.generalized_forces(q, zeros, zeros)).ravel()
        ft = np.zeros(0)
        gravity = np.asarray(model.dynamics_residual_in(q, zeros, zeros, a, ft, u, 0.0, model.gravity)
                             - model.dynamics_residual_in(q, zeros, zeros, a, ft, u, 0.0, np.zeros(3))).ravel()
        assert np.allclose(static, -gravity, rtol=1e-12, atol=1e-9)


def test_grade_rotates_gravity():
    g = np.array([0.0, -9.80665, 0.0])
    assert np.array_equal(graded_gravity(g, 0.0), g)   # level: the model's, exactly
    up = graded_gravity(g, np.deg2rad(GRADE))
    assert np.linalg.norm(up) == pytest.approx(9.80665, rel=1e-14)
    assert up[0] == pytest.approx(-9.80665 * np.sin(np.deg2rad(GRADE)))   # pulls back, down the slope
    assert up[1] == pytest.approx(-9.80665 * np.cos(np.deg2rad(GRADE)))


def test_uphill_ground_reactions_balance_rotated_gravity(coarse_gait, uphill):
    """Over a periodic stride the momentum returns, so the mean GRF balances gravity in the
    belt's frame: cos(grade) body weights normal to the belt, sin(grade) along it (scheme's
    quadrature: what the defect equations impose)."""
    model = coarse_gait[1]
    assert uphill.measures["converged"], uphill.measures["status"]
    grf = uphill.outputs["grf_r"] + uphill.outputs["grf_l"]
    theta = np.deg2rad(GRADE)
    assert _scheme_average(uphill.stride.time, grf[:, 1]) / model.weight == pytest.approx(np.cos(theta), abs=1e-3)
    assert _scheme_average(uphill.stride.time, grf[:, 0]) / model.weight == pytest.approx(np.sin(theta), abs=1e-3)
    assert uphill.measures["mean_vgrf_bw"] == pytest.approx(np.cos(theta), abs=0.03)


def test_uphill_energy_balance(coarse_gait, predictor, uphill):
    """Work over a stride in the belt's frame: the actuators' work goes into lifting the body
    (m g v sin(grade) T) and into what the contacts store and dissipate; level, into the
    contacts only. The balance holds to the discretisation error: 5 % of the actuators' work
    on this coarse mesh by the scheme's quadrature, 10 % by the trapezoids on the samples of
    `*_work_per_stride_j` (at 20 intervals 1.5 %); uphill that is a fraction of the lift."""
    model = coarse_gait[1]
    for result in (coarse_gait[2], uphill):
        m = result.measures
        grade = np.deg2rad(result.surface.grade_deg)
        lift = model.weight * COARSE_SPEED * np.sin(grade) * m["stride_time_s"]
        assert m["lift_work_per_stride_j"] == pytest.approx(lift)
        powers = stride_powers(model, predictor.settings, predictor.structure, result.stride, result.surface)
        assert np.all(powers["passive"] == 0)   # no springs, no passive torques in these settings
        work = {k: _scheme_average(result.stride.time, p) * m["stride_time_s"] for k, p in powers.items()}
        assert abs(work["actuator"] + work["contact"] - lift) < 0.06 * work["actuator"]
        assert work["contact"] < 0   # over a cycle the contacts dissipate
        balance = m["actuator_work_per_stride_j"] + m["contact_work_per_stride_j"] - lift
        assert abs(balance) < 0.12 * m["actuator_work_per_stride_j"]
    m = uphill.measures
    lifted = m["actuator_work_per_stride_j"] + m["contact_work_per_stride_j"]
    assert lifted == pytest.approx(m["lift_work_per_stride_j"], rel=0.15)


def test_equal_belts_reproduce_the_tied_gait(coarse_gait, tied_split):
    """The full-stride problem at equal belt speeds keeps the tied gait: left and right alike,
    the same cost per distance. From the tied stride (states, controls and derivatives
    mirrored: feasible to 5e-6) IPOPT takes a few iterations and ends 0.47 % above it on this
    mesh (4 iterations, 2026-12-18): without the tied multipliers it leaves the point a little."""
    tied = coarse_gait[2].measures
    m = tied_split.measures
    assert m["converged"], m["status"]
    assert m["split_belts"] and tied_split.half.meta["full_stride"]
    assert m["objective"] == pytest.approx(tied["objective"], rel=1e-2)
    assert m["stride_time_s"] == pytest.approx(tied["stride_time_s"], rel=1e-2)
    assert abs(m["step_length_asymmetry"]) < 0.01
    assert m["stance_time_ratio"] == pytest.approx(1.0, abs=0.02)
    assert m["step_time_l_s"] == pytest.approx(m["step_time_r_s"], rel=0.02)


def _square_stride(strike_r, off_r, strike_l, off_l, stride=1.0, n=2001):
    """A stride whose vertical GRFs are 1 N in stance, 0 in swing; heels at +-0.3 m, the
    leading one at its strike."""
    t = np.linspace(0.0, stride, n)

    def stance(on, off):
        return ((t - on) % stride) < ((off - on) % stride)

    grf, heel = {}, {}
    for side, on, off in (("r", strike_r, off_r), ("l", strike_l, off_l)):
        f = np.zeros((n, 3))
        f[:, 1] = stance(on, off) * 1000.0
        grf[side] = f
        h = np.zeros((n, 3))
        h[:, 0] = 0.3 * np.cos(2 * np.pi * (t - on) / stride)   # ahead at strike, behind half a stride later
        heel[side] = h
    return StrideData(time=t, grf=grf, heel=heel, com=np.zeros((n, 3)), angles_deg={},
                      body_weight=1000.0, belt_velocity=-1.0)


def test_side_measures_of_known_events():
    """Right stance 0.1-0.75 s, left stance 0.6-1.2 (0.2) s of a 1 s stride."""
    d = _square_stride(0.1, 0.75, 0.6, 0.2)
    m = side_measures(d, threshold=500.0)
    assert m["stance_time_r_s"] == pytest.approx(0.65, abs=2e-3)
    assert m["stance_time_l_s"] == pytest.approx(0.6, abs=2e-3)
    assert m["step_time_r_s"] == pytest.approx(0.5, abs=2e-3)    # left strike 0.6 -> right strike 1.1
    assert m["step_time_l_s"] == pytest.approx(0.5, abs=2e-3)
    assert m["double_support_r_s"] == pytest.approx(0.1, abs=2e-3)   # right strike 0.1 -> left off 0.2
    assert m["double_support_l_s"] == pytest.approx(0.15, abs=2e-3)  # left strike 0.6 -> right off 0.75
    assert m["step_length_r_m"] == pytest.approx(0.6, abs=1e-3)   # +0.3 ahead, -0.3 behind
    assert m["stance_time_ratio"] == pytest.approx(0.6 / 0.65, abs=5e-3)   # slow (left) / fast (right)
    assert m["peak_vgrf_r_bw"] == pytest.approx(1.0)


def test_split_belts_need_a_treadmill():
    with pytest.raises(InputError, match="1.4"):
        Surface("overground", 0.7, right_speed=1.4)


@pytest.mark.parametrize("flags, named", [(["--right-belt-speed", "3"], "right belt speed 3.0"),
                                          (["--incline", "30"], "grade 30.0 deg"),
                                          (["--incline", "nan"], "grade nan")])
def test_cli_rejects_bad_belts_and_grades(tmp_path, flags, named):
    run = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "predict", "--belt-speed", "1.0",
                          *flags, "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    assert named in run.stderr
    assert not (tmp_path / "out" / "measures.json").exists()


def test_split_measures_reach_the_json(tmp_path, coarse_gait):
    """`predict --right-belt-speed` writes the split stride (a --guess for the next split solve)
    and prints the per-side measures."""
    half = tmp_path / "half.json"
    from treadgait_ros.io.solution_files import write_solution
    write_solution(coarse_gait[2].half, half)
    run = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "predict", "--belt-speed", "1.0",
                          "--right-belt-speed", "1.0", "--intervals", str(coarse_gait[0].intervals),
                          "--config", str(UNEDITED_CONFIG),
                          "--guess", str(half), "--out", str(tmp_path / "out"), "--json"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    m = json.loads(run.stdout.strip().splitlines()[-1])
    assert m["split_belts"] and m["right_belt_speed_mps"] == 1.0
    assert {"step_length_asymmetry", "stance_time_ratio", "stance_time_l_s", "stance_time_r_s"} <= set(m)
    assert (tmp_path / "out" / "split_stride.json").is_file()


@pytest.fixture(scope="module")
def transition(coarse_gait, predictor):
    """COARSE_SPEED -> 1.3 m/s over a 1 s ramp, between the level gait and the 1.3 m/s one."""
    end = predictor.predict(Surface("treadmill", 1.3), guess=coarse_gait[2].half)
    return predict_transition(predictor, SpeedRamp(COARSE_SPEED, 1.3, 1.0), start=coarse_gait[2], end=end)


def test_transition_joins_the_two_periodic_gaits(coarse_gait, transition):
    """It starts on the old gait's first state and ends on the new gait's (mirrored after an odd
    number of steps), the forward translation aside, under the ramp's belt speeds."""
    model, structure = coarse_gait[1], GaitPredictor(coarse_gait[1], coarse_gait[0]).structure
    m = transition.measures
    assert m["converged"], m["status"]
    assert m["start_state_gap"] < 1e-3 and m["end_state_gap"] < 1e-3
    assert m["duration_s"] >= transition.ramp.ramp and m["steps"] >= 2
    end = end_state(model, structure, transition.end.half, mirrored=m["steps"] % 2 == 1)
    knee = value_path(model, "knee_angle_r")
    assert transition.solution[knee][-1] == pytest.approx(end[knee], abs=1e-6)
    ramp = transition.ramp
    assert ramp.speed(0.0) == COARSE_SPEED and ramp.speed(ramp.ramp) == 1.3 and ramp.speed(5.0) == 1.3
    assert ramp.distance(2.0) == pytest.approx(np.trapezoid(ramp.speed(np.linspace(0, 2, 20001)),
                                                            np.linspace(0, 2, 20001)), rel=1e-8)


def test_a_stopped_transition_goes_on_from_its_last_iterate(predictor, transition):
    """Resumed from its own optimum the descent accepts it at once; stopped after 5 iterations
    and resumed, it converges, joined to both gaits (the planner's worker resumes a transition
    a gait request stopped)."""
    ramp, start, end = transition.ramp, transition.start, transition.end
    again = predict_transition(predictor, ramp, start, end, resume=transition.solution)
    assert again.measures["converged"] and again.measures["iterations"] <= 1
    assert again.solution.objective == pytest.approx(transition.solution.objective, rel=1e-6)
    calls = []
    stopped = predict_transition(predictor, ramp, start, end, lambda stage, info: calls.append(stage) or len(calls) > 5)
    assert not stopped.measures["converged"] and stopped.measures["iterations"] == 5
    resumed = predict_transition(predictor, ramp, start, end, resume=stopped.solution)
    m = resumed.measures
    assert m["converged"], m["status"]
    assert m["start_state_gap"] < 1e-3 and m["end_state_gap"] < 1e-3


def test_transition_momentum_balances_the_impulse(coarse_gait, transition):
    """m (v_com(T) - v_com(0)) = the impulse of the GRFs and gravity over the transition, in x
    and y: to 1e-3 of m g T with the scheme's quadrature (the measure's trapezoids: 1 %)."""
    model = coarse_gait[1]
    sol = transition.solution
    grf = transition.outputs["grf_r"] + transition.outputs["grf_l"]
    impulse = np.array([_scheme_average(sol.time, grf[:, i]) * sol.duration for i in range(2)]) \
        + model.total_mass * model.gravity[:2] * sol.duration
    momentum = np.array(transition.measures["momentum_change_ns"])
    assert np.max(np.abs(momentum - impulse)) < 1e-3 * model.weight * sol.duration
    assert transition.measures["momentum_residual_of_mgt"] < 1e-2


@pytest.mark.parametrize("flags, named", [(["--ramp", "0"], "--ramp must be a time"),
                                          (["--ramp", "nan"], "--ramp must be a time"),
                                          (["--ramp", "1", "--to", "3"], "--to belt speed 3.0")])
def test_cli_transition_rejects_bad_ramps_and_speeds(tmp_path, flags, named):
    args = ["--from", "1.0", "--to", "1.2", *flags]
    run = subprocess.run([sys.executable, "-m", "treadgait_ros.cli.main", "transition", *args,
                          "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    assert named in run.stderr and "Traceback" not in run.stderr


def _largest_joint_step(model, samples) -> float:
    """Largest change (rad) of a rotational coordinate between consecutive playback samples."""
    kinds = coordinate_kinds(model)
    rotational = [i for i, c in enumerate(model.coordinate_names) if kinds[c] == "rotational"]
    q = np.array([s.q[rotational] for s in samples])
    return float(np.max(np.abs(np.diff(q, axis=0))))


def test_playback_through_a_transition_has_no_jump(coarse_gait, transition):
    """Played at 50 Hz: the old gait, the transition from its next stride start, then the new
    gait. The largest joint-angle step between consecutive samples over the transition and its
    two hand-overs is no larger than in steady walking at the faster speed, but for the phases
    the samples happen to fall on (5 %; a wrong hand-over, e.g. the unmirrored gait, jumps by
    tenths of a radian); the belts follow the ramp."""
    model = coarse_gait[1]
    start_plan = plan_from_result(transition.start)
    end_plan = plan_from_result(transition.end)
    rate, period = 50.0, start_plan.stride.duration

    def steady(plan):
        playback = GaitPlayback(model)
        playback.swap(plan, 0.0)
        return _largest_joint_step(model, [playback.sample(k / rate) for k in range(int(3 * period * rate))])

    playback = GaitPlayback(model)
    playback.swap(start_plan, 0.0)
    begins = playback.transition(transition, end_plan, 0.3 * period)
    assert begins == pytest.approx(period)
    times = np.arange(0.0, begins + transition.solution.duration + 2 * period, 1.0 / rate)
    samples = [playback.sample(t) for t in times]
    ends = begins + transition.solution.duration
    window = [s for t, s in zip(times, samples) if begins - 1.0 / rate <= t <= ends + 1.0 / rate]
    assert _largest_joint_step(model, window) <= 1.05 * max(steady(start_plan), steady(end_plan))
    during = [s for t, s in zip(times, samples) if begins < t < begins + transition.ramp.ramp]
    assert during and all(COARSE_SPEED < s.speed < 1.3 for s in during[1:])
    assert samples[-1].speed == 1.3 and playback.speed == 1.3
    # the belt moved by the ramp's distance while the transition played
    before = next(s for t, s in zip(times, samples) if t >= begins).belt_x["l"]
    after = next(s for t, s in zip(times, samples) if t >= ends).belt_x["l"]
    assert before - after == pytest.approx(transition.ramp.distance(transition.solution.duration), rel=0.02)
