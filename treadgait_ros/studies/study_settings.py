"""Settings of `treadgait study` (config/study.yaml), parsed and checked once."""
from __future__ import annotations

from dataclasses import dataclass

from treadgait_ros.errors import InputError
from treadgait_ros.problems.gait_settings import GaitSettings, load_gait_settings
from treadgait_ros.settings import default_parameters, layered_parameters


@dataclass(frozen=True)
class StudySettings:
    """Belt speeds [m/s] of the study, its comfortable speed [m/s] (one of them), the gait
    settings files laid over config/gait.yaml for its problems, the half-cycle duration bounds
    [s] those problems use instead, and the IPOPT iterations after which a warm start from a
    neighbouring speed is given up for a cold one (paper_study.predict_from_neighbour)."""

    belt_speeds: tuple[float, ...]
    comfortable_speed: float
    step_time_bounds: tuple[float, float]
    warm_max_iterations: int
    gait_config: tuple[str, ...]

    def gait_settings(self, intervals: int | None = None) -> GaitSettings:
        """config/gait.yaml with the study's gait_config files laid over it, its step-time bounds
        and `intervals` (None: the files'). Its speeds are requests: checked by the GaitService
        that runs the study."""
        gait = load_gait_settings(layered_parameters(list(self.gait_config), "gait.yaml", "treadgait_gait"))
        return gait.with_overrides(step_time_bounds=self.step_time_bounds, intervals=intervals)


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
        gait_config = params["gait_config"]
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
    if not isinstance(gait_config, list) or not all(isinstance(f, str) and f for f in gait_config):
        raise InputError(f"study settings: gait_config must be a list of gait settings files, got {gait_config!r}")
    return StudySettings(tuple(sorted(speeds)), float(comfortable), bounds, cap, tuple(gait_config))
