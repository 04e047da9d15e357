"""One door for a gait: settings read once (speed limits included), a request checked once,
answered from the disk cache or by the predictor, and GaitSolution fields both ways.

    service = GaitService.from_files(config=None, model_file=None, edits_file=None,
                                     cache_folder=None, intervals=None)
    surface = service.surface(1.2)             # InputError outside settings.speed_limits [m/s]
    plan = service.cached(surface) or service.plan(service.predict(surface))
    fields = service.message_fields(plan)      # treadgait_msgs/GaitSolution fields, plain values
    gait = service.from_message(msg)           # a GaitSolution (rclpy or rosbags) -> RecordedGait

The planner node, `treadgait predict`, `study` and `bag-validate` all come through here, so a
speed is checked in one place against one set of limits (config/gait.yaml `speed_limits`).
Speeds in m/s (treadmill: belt moving posteriorly); solutions in OpenSim ground axes, message
GRFs in ROS axes (REP 103).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from treadgait_ros.collocation import Solution
from treadgait_ros.errors import InputError
from treadgait_ros.metrics.asymmetry import fast_side, side_measures
from treadgait_ros.metrics.gait import gait_measures
from treadgait_ros.models import ModelEdits
from treadgait_ros.models.naming import activation_path, speed_path, value_path
from treadgait_ros.planning.cache import SolutionCache, model_id
from treadgait_ros.planning.plan import GaitPlan, plan_from_entry, plan_from_result, solution_fields
from treadgait_ros.problems.gait_prediction import GaitPredictor, GaitResult, stride_data, stride_outputs
from treadgait_ros.problems.gait_settings import GaitSettings, load_gait_settings
from treadgait_ros.problems.gait_transition import SpeedRamp, TransitionResult
from treadgait_ros.problems.surface import Surface, SurfaceKind
from treadgait_ros.settings import layered_parameters
from treadgait_ros.visualization.frames import vector_to_ros

FEET = {"left": "l", "right": "r"}


@dataclass(frozen=True)
class RecordedGait:
    """A published GaitSolution recomputed from its stride: treadmill surface, stride, outputs
    (OpenSim ground), recomputed and published measures, the largest gap between recomputed
    and published GRFs [N], and the strategy's published fields (objective, starts)."""

    surface: Surface
    from_cache: bool
    stride: Solution
    outputs: dict
    measures: dict
    published: dict
    grf_gap_n: float
    strategy: dict

    @property
    def speed(self) -> float:
        """Belt speed [m/s] (split belts: the left belt's)."""
        return self.surface.speed


def message_surface(msg) -> Surface:
    """The treadmill surface a GaitSolution was solved for (a message recorded before split
    belts and grades existed: tied level belts)."""
    split = bool(getattr(msg, "split_belts", False))
    return Surface(SurfaceKind.TREADMILL, float(msg.belt_speed),
                   float(msg.right_belt_speed) if split else None, float(getattr(msg, "grade", 0.0)))


class GaitService:
    """Gaits of one model with one set of settings: the predictor (problems built once), the
    disk cache (None: no cache) and the model's identity (file name, content hash, edits)."""

    def __init__(self, settings: GaitSettings, edits: ModelEdits | None = None,
                 cache_folder: str | Path | None = None, model=None, predictor: GaitPredictor | None = None):
        """edits: the model's edits (None: those of settings.model_edits, if any); model: the
        loaded model of settings.model_file and edits (None: loaded here); predictor: one of that
        model whose settings differ from these in speed_limits at most."""
        edits = edits if edits is not None else settings.read_edits()
        self.settings, self.edits = settings, edits
        self.model = model if model is not None else settings.load_model(edits)
        self.model_id = model_id(settings.model_file, edits, settings.conditional_switch_width)
        self.cache_folder = cache_folder
        self.cache = SolutionCache(cache_folder, settings, edits) if cache_folder is not None else None
        self.predictor = predictor if predictor is not None else GaitPredictor(self.model, settings)

    @classmethod
    def from_files(cls, config: str | Path | Sequence[str | Path] | None = None, model_file: str | Path | None = None,
                   edits_file: str | Path | Sequence[str | Path] | None = None,
                   cache_folder: str | Path | None = None, **overrides) -> GaitService:
        """From gait settings YAMLs laid in order over config/gait.yaml (None: that file alone), a model file,
        model edits YAMLs applied in order after the settings' model_edits, and settings overrides (None values
        keep the file's)."""
        settings = load_gait_settings(layered_parameters(config, "gait.yaml", "treadgait_gait"))
        files = [edits_file] if isinstance(edits_file, (str, Path)) else edits_file or []
        settings = settings.with_overrides(model_file=Path(model_file) if model_file else None,
                                           model_edits=settings.model_edits + tuple(files), **overrides)
        return cls(settings, cache_folder=cache_folder)

    def with_settings(self, **overrides) -> GaitService:
        """A service with some settings changed (checked; InputError names a bad value). The
        model is kept unless its file or its conditional_switch_width changes; a changed mesh gets
        problems and cache of its own."""
        settings = self.settings.with_overrides(**overrides)
        if settings == self.settings:
            return self
        if (settings.model_file, settings.conditional_switch_width) != \
                (self.settings.model_file, self.settings.conditional_switch_width):
            return GaitService(settings, self.edits, self.cache_folder)
        same_problems = replace(settings, speed_limits=self.settings.speed_limits) == self.settings
        return GaitService(settings, self.edits, self.cache_folder, self.model,
                           self.predictor if same_problems else None)

    # requests --------------------------------------------------------------------------------
    def surface(self, speed, kind: SurfaceKind | str = SurfaceKind.TREADMILL, what: str | None = None,
                right_speed=None, grade=0.0) -> Surface:
        """The surface of a request: InputError naming the speed (as `what`, by default 'belt
        speed' or 'walking speed') unless it lies within settings.speed_limits [m/s], the
        right belt's speed of split belts likewise, the grade (deg) within
        settings.grade_limits. The one place where a requested surface is checked."""
        kind = SurfaceKind.parse(kind)
        what = what or ("belt speed" if kind == SurfaceKind.TREADMILL else "walking speed")
        right = None if right_speed is None else self.settings.check_speed(right_speed, "right belt speed")
        return Surface(kind, self.settings.check_speed(speed, what), right,
                       self.settings.check_grade(grade))

    def predict(self, surface: Surface, guess: Solution | None = None, progress=None) -> GaitResult:
        """The prediction on a checked surface (GaitPredictor.predict)."""
        return self.predictor.predict(surface, guess, progress)

    def plan(self, result: GaitResult) -> GaitPlan:
        """The publishable plan of a fresh prediction."""
        return plan_from_result(result)

    def cached(self, surface: Surface) -> GaitPlan | None:
        """The cached gait of a treadmill surface's speed, or None (no cache, no entry, overground).
        The entry holds the speed rounded to the cache's resolution: the plan is at that speed."""
        if self.cache is None or surface.kind != SurfaceKind.TREADMILL:
            return None
        entry = self.cache.get(surface)
        return None if entry is None else plan_from_entry(self.model, self.settings, entry)

    def cached_transition(self, ramp: SpeedRamp) -> TransitionResult | None:
        """The cached transition of a ramp (its outputs recomputed under the ramp's belt
        speeds), or None (no cache, no entry)."""
        if self.cache is None:
            return None
        entry = self.cache.get_transition(ramp)
        if entry is None:
            return None
        solution, measures = entry
        outputs = stride_outputs(self.model, self.predictor.structure, solution,
                                 Surface(SurfaceKind.TREADMILL, ramp.end), belt_speeds=ramp.speed(solution.time))
        return TransitionResult(ramp, None, None, solution, outputs, measures)

    # messages --------------------------------------------------------------------------------
    def message_fields(self, plan: GaitPlan) -> dict:
        """The fields of a treadgait_msgs/GaitSolution for plan (planning.plan.solution_fields)."""
        return solution_fields(self.model, plan, self.model_id)

    def stride_from_message(self, msg) -> Solution:
        """The stride Solution of a GaitSolution message (InputError if its joints are not the
        model's coordinates, or if it was solved with another model)."""
        if msg.model_id != self.model_id:
            raise InputError(f"solution of model '{msg.model_id}', but the model given is '{self.model_id}' "
                             "(give the model and edits the planner used: --model / --edits)")
        names, model = list(msg.joint_names), self.model
        if names != list(model.coordinate_names):
            raise InputError(f"GaitSolution joints {names} are not the coordinates of model '{model.name}' "
                             f"{list(model.coordinate_names)}")
        n = len(msg.time)
        q = np.asarray(msg.positions, dtype=float).reshape(n, len(names))
        qd = np.asarray(msg.velocities, dtype=float).reshape(n, len(names))
        states = {value_path(model, c): q[:, j] for j, c in enumerate(names)}
        states.update({speed_path(model, c): qd[:, j] for j, c in enumerate(names)})
        if len(msg.muscle_names):
            a = np.asarray(msg.activations, dtype=float).reshape(n, len(msg.muscle_names))
            states.update({activation_path(m): a[:, j] for j, m in enumerate(msg.muscle_names)})
        return Solution(time=np.asarray(msg.time, dtype=float), states=states)

    def from_message(self, msg) -> RecordedGait:
        """A GaitSolution recomputed: GRFs, heels and COM from its stride with the model's
        functions (each foot on its belt), measures by metrics.gait and metrics.asymmetry (the
        split-belt asymmetries), next to what the message says."""
        stride = self.stride_from_message(msg)
        structure = self.predictor.structure
        surface = message_surface(msg)
        outputs = stride_outputs(self.model, structure, stride, surface)
        data = stride_data(self.model, structure, stride, outputs, surface.belt_velocity)
        measures = gait_measures(data, self.settings.grf_threshold)
        measures.update(side_measures(data, self.settings.grf_threshold, fast_side(surface)))
        gap = max(float(np.max(np.abs(vector_to_ros(outputs[f"grf_{side}"]) -
                                      np.array([[v.x, v.y, v.z] for v in getattr(msg, f"grf_{foot}")]))))
                  for foot, side in FEET.items())
        return RecordedGait(surface, bool(msg.from_cache), stride, outputs, measures,
                            dict(zip(msg.measure_names, map(float, msg.measure_values))), gap,
                            {"objective": float(msg.objective), "starts_tried": int(msg.starts_tried),
                             "starts_converged": int(msg.starts_converged), "success": bool(msg.success)})
