"""The predictive objective's terms (config/gait.yaml `cost`): each is reported, they add up to
the objective, a term's weight moves the optimum in its own direction (smoother, more
economical), and bad weights are refused naming the value."""
import re

import numpy as np
import pytest

from conftest import COARSE_SPEED
from treadgait_ros.errors import InputError
from treadgait_ros.models.naming import speed_path
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.surface import Surface
from treadgait_ros.settings import default_parameters


def _mean_square_acceleration(model, solution) -> float:
    """Time average of the sum of squared accelerations, from the speeds' finite differences
    ((rad/s^2)^2): independent of the NLP's acceleration variables."""
    qdd = [np.gradient(solution[speed_path(model, c)], solution.time) for c in model.coordinate_names]
    return float(np.trapezoid(np.sum(np.square(qdd), axis=0), solution.time) / solution.duration)


@pytest.fixture(scope="module")
def smooth(coarse_gait):
    """The coarse treadmill prediction again with a heavy joint-acceleration term, from the
    effort-only optimum."""
    settings, model, base = coarse_gait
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
def economical(coarse_gait):
    """The coarse treadmill prediction again with the metabolic energy term, from the
    effort-only optimum."""
    settings, model, base = coarse_gait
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
