"""The predictive objective's terms (config/gait.yaml `cost`): each is reported, they add up to
the objective, a term's weight moves the optimum in its own direction (smoother, more
economical), and bad weights are refused naming the value. Each term is added to the paper's
problem (config/paper_gait.yaml: effort alone), from its optimum (conftest's paper_gait)."""
import re

import numpy as np
import pytest

from conftest import COARSE_SPEED, paper_settings
from treadgait_ros.errors import InputError
from treadgait_ros.models.naming import speed_path, value_path
from treadgait_ros.models import load_model
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.gait_problem import trunk_acceleration_excess
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.surface import Surface
from treadgait_ros.settings import default_parameters


def _mean_square_acceleration(model, solution) -> float:
    """Time average of the sum of squared accelerations, from the speeds' finite differences
    ((rad/s^2)^2): independent of the NLP's acceleration variables."""
    qdd = [np.gradient(solution[speed_path(model, c)], solution.time) for c in model.coordinate_names]
    return float(np.trapezoid(np.sum(np.square(qdd), axis=0), solution.time) / solution.duration)


@pytest.fixture(scope="module")
def smooth(paper_gait):
    """The coarse treadmill prediction again with a heavy joint-acceleration term, from the
    effort-only optimum."""
    settings, model, base = paper_gait
    settings = settings.with_overrides(cost_weights={"effort": 1.0, "joint_acceleration": 1e-5})
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED), base.half)
    assert result.measures["converged"], result.measures["status"]
    return settings, model, base, result


def test_terms_are_reported_and_add_up_to_the_objective(smooth):
    _, _, base, result = smooth
    assert set(base.half.costs) == {"effort per distance"}
    costs = result.half.costs
    assert set(costs) == {"effort per distance", "joint_acceleration per distance"}
    assert all(v > 0 for v in costs.values())
    assert sum(costs.values()) == pytest.approx(result.half.objective, rel=1e-9)


def test_an_acceleration_weight_makes_the_gait_smoother_and_costs_effort(smooth):
    """Against the effort-only optimum: lower mean squared accelerations (measured from the
    speeds, not from the NLP's variables), at more effort per distance."""
    _, model, base, result = smooth
    assert _mean_square_acceleration(model, result.half) < 0.8 * _mean_square_acceleration(model, base.half)
    assert result.half.costs["effort per distance"] > base.half.costs["effort per distance"]


@pytest.fixture(scope="module")
def economical(paper_gait):
    """The coarse treadmill prediction again with the metabolic energy term, from the
    effort-only optimum."""
    settings, model, base = paper_gait
    settings = settings.with_overrides(cost_weights={"effort": 1.0, "metabolic_energy": 0.1})
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED), base.half)
    assert result.measures["converged"], result.measures["status"]
    return base, result


def test_a_metabolic_weight_lowers_the_metabolic_cost_of_transport(economical):
    """The optimum with the metabolic term spends less metabolic energy per kg and metre (the
    measure, computed from the solution's series, not from the NLP's integral) than the
    effort-only optimum, which spends less effort; the term's value is the measure less the
    basal rate's share (1.2 W/kg over the speed), to the quadrature's accuracy."""
    base, result = economical
    cot = result.measures["metabolic_cot_j_per_kg_m"]
    assert 1.5 < cot < base.measures["metabolic_cot_j_per_kg_m"] < 10.0
    assert result.half.costs["effort per distance"] > base.half.costs["effort per distance"]
    net = result.half.costs["metabolic_energy per distance"] / 0.1
    assert net == pytest.approx(cot - 1.2 / COARSE_SPEED, rel=0.05)


def _peak_trunk_excess(model, settings, solution) -> float:
    """Largest excess [m/s^2] of the trunk's vertical acceleration over its limit, from the
    finite differences of its centre of mass' velocity (not from the NLP's accelerations)."""
    com = model.spec.bodies[model.body_names.index(settings.trunk_body)].mass_center
    velocity = model.point_velocity(settings.trunk_body, com)
    q = np.array([solution[value_path(model, c)] for c in model.coordinate_names])
    qd = np.array([solution[speed_path(model, c)] for c in model.coordinate_names])
    vy = np.array(velocity.map(q.shape[1])(q, qd))[1]
    return float(np.max(np.abs(np.gradient(vy, solution.time))) - settings.trunk_limits[1])


@pytest.fixture(scope="module")
def steady(paper_gait):
    """The coarse treadmill prediction again with a heavy trunk-stability term and a 0.25 g
    vertical limit, from the effort-only optimum."""
    settings, model, base = paper_gait
    settings = settings.with_overrides(cost_weights={"effort": 1.0, "trunk_stability": 1.0},
                                       trunk_limits=(2.4516625, 2.4516625))
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED), base.half)
    assert result.measures["converged"], result.measures["status"]
    return settings, model, base, result


def test_trunk_stability_calms_the_trunk_and_the_landing(steady):
    """Against the effort-only optimum, whose trunk exceeds 0.25 g: the trunk's peak vertical
    acceleration (from its velocity's differences) comes closer to the limit, the vertical GRF
    peak falls, and the term is reported beside effort, which rises."""
    settings, model, base, result = steady
    before, after = _peak_trunk_excess(model, settings, base.half), _peak_trunk_excess(model, settings, result.half)
    assert before > 1.0 and after < 0.2 * before
    assert result.measures["peak_vgrf_bw"] < base.measures["peak_vgrf_bw"]
    assert set(result.half.costs) == {"effort per distance", "trunk_stability per distance"}
    assert result.half.costs["effort per distance"] > base.half.costs["effort per distance"]


def test_trunk_stability_costs_only_accelerations_beyond_its_limits():
    """Standing still costs nothing; the trunk accelerated upward at 10 m/s^2 (the pelvis'
    vertical acceleration, every joint still) costs the square of its excess over the 0.5 g
    limit, within the hinge's smoothing; the same downward costs the same."""
    settings = paper_settings()
    model = settings.load_model()
    q = np.array([model.coordinate_default(c) for c in model.coordinate_names])
    zero = np.zeros(model.nq)
    assert float(trunk_acceleration_excess(model, settings, q, zero, zero)) < 1e-5
    up = zero.copy()
    up[model.coordinate_names.index("pelvis_ty")] = 10.0
    horizontal, vertical = settings.trunk_limits
    assert vertical == pytest.approx(0.5 * 9.80665)
    for sign in (1.0, -1.0):
        cost = float(trunk_acceleration_excess(model, settings, q, zero, sign * up))
        assert cost == pytest.approx((10.0 - vertical) ** 2, rel=1e-3)


def test_trunk_limits_scale_with_speed():
    """With speed_exponent k the limits are the given ones at reference_speed and (v / v_ref)^k
    times them at speed v: the trunk accelerated upward at 10 m/s^2 costs (10 - 0.5 g)^2 at
    1.2 m/s, (10 - 1.5 x 0.5 g)^2 at 1.8 m/s with k = 1, nothing at 2.4 m/s with k = 2 (limit
    2 g), and without a speed or with k = 0 the limits hold as given."""
    model = load_model(load_gait_settings().model_file)
    q = np.array([model.coordinate_default(c) for c in model.coordinate_names])
    zero, up = np.zeros(model.nq), np.zeros(model.nq)
    up[model.coordinate_names.index("pelvis_ty")] = 10.0
    vertical = 0.5 * 9.80665
    for exponent, speed, limit in ((1.0, 1.2, vertical), (1.0, 1.8, 1.5 * vertical), (2.0, 2.4, 4 * vertical),
                                   (0.0, 2.4, vertical), (2.0, None, vertical)):
        settings = load_gait_settings().with_overrides(trunk_speed_exponent=exponent, trunk_reference_speed=1.2,
                                                       trunk_limits=(0.25 * 9.80665, vertical))
        cost = float(trunk_acceleration_excess(model, settings, q, zero, up, speed))
        assert cost == pytest.approx(max(10.0 - limit, 0.0) ** 2, rel=1e-3, abs=1e-4), (exponent, speed)


@pytest.mark.parametrize("change, message", [
    ({"reference_speed": 0.0}, "trunk_stability.reference_speed must be a positive speed (m/s), got 0.0"),
    ({"speed_exponent": -1.0}, "trunk_stability.speed_exponent must be in [0, 3], got -1.0"),
])
def test_bad_trunk_speed_scaling_names_the_value(change, message):
    params = default_parameters("gait.yaml", "treadgait_gait")
    params["trunk_stability"] = {**params["trunk_stability"], **change}
    with pytest.raises(InputError, match=re.escape(message)):
        load_gait_settings(params)


@pytest.mark.parametrize("limits, message", [
    ([2.45], "trunk_stability.limits must be [horizontal, vertical] non-negative m/s^2, got [2.45]"),
    ([2.45, -1.0], "got [2.45, -1.0]"),
])
def test_bad_trunk_limits_name_the_value(limits, message):
    params = default_parameters("gait.yaml", "treadgait_gait")
    params["trunk_stability"] = {**params["trunk_stability"], "limits": limits}
    with pytest.raises(InputError, match=re.escape(message)):
        load_gait_settings(params)


@pytest.mark.parametrize("cost, message", [
    ({"effort": 1.0, "jerk": 1.0}, "cost: unknown term 'jerk'"),
    ({"effort": -1.0}, "cost.effort must be a non-negative weight, got -1.0"),
    ({"effort": 0.0}, "cost: at least one weight must be positive"),
])
def test_bad_cost_weights_name_the_value(cost, message):
    params = default_parameters("gait.yaml", "treadgait_gait")
    params["cost"] = cost
    with pytest.raises(InputError, match=re.escape(message)):
        load_gait_settings(params)
