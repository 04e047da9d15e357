"""Settings of `treadgait study` (config/study.yaml), parsed and checked once."""
from __future__ import annotations

from dataclasses import dataclass

from treadgait_ros.errors import InputError
from treadgait_ros.problems.gait_settings import GaitSettings
from treadgait_ros.settings import default_parameters


@dataclass(frozen=True)
class StudySettings:
    """Belt speeds [m/s] of the study, its comfortable speed [m/s] (one of them), the
    half-cycle duration bounds [s] its gait problems use instead of config/gait.yaml's, and the
    IPOPT iterations after which a warm start from a neighbouring speed is given up for a cold
    one (paper_study.predict_from_neighbour)."""

    belt_speeds: tuple[float, ...]
    comfortable_speed: float
    step_time_bounds: tuple[float, float]
    warm_max_iterations: int

    def gait_settings(self, gait: GaitSettings) -> GaitSettings:
        """`gait` with the study's step-time bounds (its speeds are requests: checked by the
        GaitService that runs the study)."""
        return gait.with_overrides(step_time_bounds=self.step_time_bounds)


def _numbers(params: dict, key: str) -> tuple[float, ...]:
    value = params[key]
    try:
        return tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise InputError(f"study settings: {key} must be a list of numbers, got {value!r}") from None


def load_study_settings(params: dict | None = None) -> StudySettings:
    """Parse the ros__parameters of config/study.yaml (the package's by default)."""
    params = params if params is not None else default_parameters("study.yaml", "treadgait_study")
    try:
        speeds = _numbers(params, "belt_speeds")
        bounds = _numbers(params, "step_time_bounds")
        comfortable = params["comfortable_speed"]
        cap = params["warm_max_iterations"]
    except KeyError as err:
        raise InputError(f"study settings lack {err}") from None
    if len(speeds) < 2 or len(set(speeds)) != len(speeds):
        raise InputError(f"study settings: belt_speeds must hold two or more different speeds, "
                         f"got {list(speeds)}")
    if comfortable not in speeds:
        raise InputError(f"study settings: comfortable_speed {comfortable!r} is not one of "
                         f"belt_speeds {list(speeds)}")
    if len(bounds) != 2 or not 0 < bounds[0] < bounds[1]:
        raise InputError(f"study settings: step_time_bounds must be [lower, upper] with "
                         f"0 < lower < upper, got {list(bounds)}")
    if isinstance(cap, bool) or not isinstance(cap, int) or cap < 1:
        raise InputError(f"study settings: warm_max_iterations must be a positive integer, got {cap!r}")
    return StudySettings(tuple(sorted(speeds)), float(comfortable), bounds, cap)
