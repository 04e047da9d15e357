"""`active_bounds`: every result names the bounds its solution lies on."""
import numpy as np

from treadgait_ros.models.naming import value_path
from treadgait_ros.problems.active_bounds import active_bounds


def test_active_bounds_name_the_bounds_a_solution_touches(coarse_gait):
    settings, model, result = coarse_gait
    half = result.half
    assert result.measures["active_bounds"] == active_bounds(model, settings, half)
    knee = np.rad2deg(half[value_path(model, "knee_angle_r")])
    tight = settings.with_overrides(bounds={**settings.bounds, "knee_angle_r": (float(knee.min()), 0.0)},
                                    step_time_bounds=(half.duration, 2.0))
    on = active_bounds(model, tight, half)
    assert f"knee_angle_r >= {knee.min():.4g} deg" in on and "step time >= 0.25 s" not in on
    assert f"step time >= {half.duration:.4g} s" in on
    loose = settings.with_overrides(bounds={**settings.bounds, "knee_angle_r": (float(knee.min()) - 10.0, 10.0)},
                                    step_time_bounds=(0.1, 2.0))
    off = active_bounds(model, loose, half)
    assert not any(b.startswith(("knee_angle_r", "step time")) for b in off)
