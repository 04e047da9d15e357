"""Settings of the gait problems (config/gait.yaml), parsed and checked once."""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from treadgait_ros.collocation import check_intervals
from treadgait_ros.collocation.stall_watch import STALL_RELATIVE, Stall
from treadgait_ros.errors import InputError
from treadgait_ros.models import Model, ModelEdits, load_model
from treadgait_ros.models.passive_torques import PassiveJoint
from treadgait_ros.problems.gait_strategy import COLD_ORIGINS, check_starts
from treadgait_ros.problems.surface import SurfaceKind
from treadgait_ros.settings import DATA_DIR, config_file, default_parameters


# terms of the predictive objective (config/gait.yaml `cost`), each integrated over the half
# cycle and divided by the distance walked: effort = sum |excitation|^p + |lumbar control|^p;
# joint_acceleration = sum of squared generalized accelerations, (rad/s^2)^2 and (m/s^2)^2;
# activation_rate = sum of squared muscle activation rates, 1/s^2; metabolic_energy = the
# muscles' metabolic energy rate (models/metabolics.py, Bhargava et al. 2004) per body mass, W/kg;
# passive_torque = sum of squared passive joint torques (models/passive_torques.py), (N m)^2;
# trunk_stability = squared excess of the trunk's centre-of-mass acceleration over
# trunk_stability.limits (horizontal, vertical), (m/s^2)^2 (Ong et al. 2019's head stability)
COST_TERMS = ("effort", "joint_acceleration", "activation_rate", "metabolic_energy", "passive_torque",
              "trunk_stability")


def _check_count(name: str, value, minimum: int) -> None:
    """InputError naming `value` unless it is an integer (not a bool) of at least `minimum` (0 or 1)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        kind = "positive" if minimum == 1 else "non-negative"
        raise InputError(f"{name} must be a {kind} integer, got {value!r}")


@dataclass(frozen=True)
class GaitSettings:
    """Units as in config/gait.yaml: speeds m/s, times s; `bounds` maps a coordinate to
    (lower, upper) in deg (rotational) or m (translational), converted where problems are built.
    No field has a default here: config/gait.yaml holds them (load_gait_settings)."""

    model_file: Path
    model_edits: tuple[Path, ...]   # model edits YAMLs applied to model_file in order (ModelEdits.from_yamls)
    reference_file: Path
    scheme: str
    intervals: int
    tolerance: float
    constraint_tolerance: float
    acceptable_tolerance: float   # IPOPT's acceptable_tol (0: off), with constraint_tolerance kept
    acceptable_iterations: int    # ... for this many consecutive iterations
    max_iterations: int
    speed_limits: tuple[float, float]
    step_time_bounds: tuple[float, float]
    effort_exponent: float
    coordinate_weight: float
    activation_weight: float
    lumbar_weight: float
    rotational_residual_scale: float
    translational_residual_scale: float
    bounds: dict
    speed_bound: float
    grf_threshold: float
    conditional_switch_width: float   # rad or m: ramp of the model's conditional path points
    starts: tuple[str, ...]
    warm_starts: tuple[str, ...]
    split_start: str
    split_steps: int
    grade_limits: tuple[float, float]   # deg
    solve_frame: SurfaceKind
    limited_memory_iterations: int
    seed: int
    polish_mu_init: float
    coarse_intervals: int       # cold starts solved on this mesh, then refined (0: on `intervals`)
    coarse_stall_iterations: int   # their exact phase stops after this many iterations without progress (0: off)
    warm_stall_iterations: int     # a warm start's convexified descent hands over to the exact finish after
                                   # this many iterations without progress (0: off)
    warm_stall_fall: float         # ... progress: a fall of its lowest feasible objective by this fraction of it
    refine_mu_init: float
    warm_coarse_intervals: int  # warm starts first solved on this mesh, the change carried over (0: off)
    transition_mu_init: float   # IPOPT's first barrier parameter of a transition's descent
    perturbation_deg: float
    cost_weights: dict
    convexified_costs: tuple[str, ...]   # cost terms whose Hessian is PSD-projected (OptimalControlProblem.integral)
    exact_finish_tolerance: float   # the projected descents stop at this NLP error, the exact Hessian finishes (0: off)
    passive_torques: bool       # add the passive joint torques to the dynamics
    passive_damping: float      # N m s/rad
    passive_joints: dict        # joint -> PassiveJoint
    trunk_body: str             # body whose centre-of-mass acceleration trunk_stability limits
    trunk_limits: tuple[float, float]   # m/s^2: (horizontal, vertical) acceleration free of cost
    trunk_reference_speed: float   # m/s: the speed at which the limits hold as given
    trunk_speed_exponent: float    # the limits scale as (speed / trunk_reference_speed)^this (0: fixed)

    def with_overrides(self, **changes) -> GaitSettings:
        """A copy with some fields changed, checked again."""
        out = replace(self, **{k: v for k, v in changes.items() if v is not None})
        out.check()
        return out

    def load_model(self, edits: ModelEdits | None = None) -> Model:
        """model_file with `edits` (None: model_edits'), its conditional path points ramped over
        conditional_switch_width: the model a predictor of these settings takes."""
        return load_model(self.model_file, edits if edits is not None else self.read_edits(),
                          self.conditional_switch_width)

    def read_edits(self) -> ModelEdits | None:
        """The edits of the model_edits files, applied in order (None: no file); InputError
        naming a missing or malformed file."""
        return ModelEdits.from_yamls(self.model_edits)

    @property
    def coarse_mesh(self) -> int | None:
        """Intervals of the mesh cold starts are solved on, when coarser than `intervals`."""
        return self.coarse_intervals if 0 < self.coarse_intervals < self.intervals else None

    @property
    def coarse_stall(self) -> Stall | None:
        """The Stall of the coarse search's stall stop (gait_strategy.StallWatch), or None."""
        return self._stall(self.coarse_stall_iterations, self.constraint_tolerance, STALL_RELATIVE)

    @property
    def warm_stall(self) -> Stall | None:
        """The Stall after which a warm start's convexified descent hands over to
        the exact finish (SolverOptions.finish_stall), or None. Its iterates count as feasible up
        to exact_finish_tolerance, the NLP error at which the descent hands over anyway: a
        descent that cycles with its constraint violation over constraint_tolerance (1.8 m/s,
        metabolic_energy 0.3: 1.5e-4 to 6e-4 for hundreds of iterations) would not count.
        Progress is a fall by warm_stall_fall of the lowest objective."""
        return self._stall(self.warm_stall_iterations, self.exact_finish_tolerance, self.warm_stall_fall)

    def _stall(self, iterations: int, feasibility: float, fall: float) -> Stall | None:
        """Stall(iterations, feasibility, fall), or None when iterations is 0 (off)."""
        return Stall(iterations, feasibility, fall) if iterations else None

    @property
    def warm_coarse_mesh(self) -> int | None:
        """Intervals of the mesh of a two-level warm start, when coarser than `intervals`."""
        return self.warm_coarse_intervals if 0 < self.warm_coarse_intervals < self.intervals else None

    def check(self) -> None:
        """InputError naming the first bad value."""
        check_intervals(self.intervals)
        object.__setattr__(self, "model_edits", _edits_files(self.model_edits))
        missing = [str(f) for f in self.model_edits if not f.is_file()]
        if missing:
            raise InputError(f"model_edits: no such model edits file(s): {', '.join(missing)}")
        for name in ("tolerance", "constraint_tolerance", "conditional_switch_width"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"{name} must be positive, got {v!r}")
        if not (self.acceptable_tolerance == 0 or self.tolerance < self.acceptable_tolerance < np.inf):
            raise InputError(f"acceptable_tolerance must be 0 (off) or above tolerance ({self.tolerance}), "
                             f"got {self.acceptable_tolerance!r}")
        _check_count("acceptable_iterations", self.acceptable_iterations, 1)
        lo, hi = self.speed_limits
        if not (0 <= lo < hi):
            raise InputError(f"speed_limits must satisfy 0 <= lower < upper, got {self.speed_limits}")
        check_starts(self.starts, "strategy.starts", COLD_ORIGINS)
        _check_count("strategy.limited_memory_iterations", self.limited_memory_iterations, 1)
        check_starts(self.warm_starts, "strategy.warm_starts")
        check_starts((self.split_start,), "strategy.split_start", ("guess",))
        _check_count("strategy.split_steps", self.split_steps, 1)
        lo, hi = self.grade_limits
        if not (-45.0 < lo <= 0.0 <= hi < 45.0):
            raise InputError(f"grade_limits must satisfy -45 < lower <= 0 <= upper < 45 deg, got {self.grade_limits}")
        _check_count("strategy.seed", self.seed, 0)
        if not (np.isfinite(self.perturbation_deg) and self.perturbation_deg > 0):
            raise InputError(f"strategy.perturbation_deg must be positive, got {self.perturbation_deg!r}")
        for name in ("polish_mu_init", "refine_mu_init", "transition_mu_init"):   # IPOPT's first barrier parameters
            value = getattr(self, name)
            if not (np.isfinite(value) and 0 < value < 1):
                raise InputError(f"strategy.{name} must be in (0, 1), got {value!r}")
        for name in ("coarse_intervals", "coarse_stall_iterations", "warm_stall_iterations", "warm_coarse_intervals"):
            _check_count(f"strategy.{name}", getattr(self, name), 0)
        if not (np.isfinite(self.warm_stall_fall) and 0 < self.warm_stall_fall < 1):
            raise InputError(f"strategy.warm_stall_fall must be in (0, 1), got {self.warm_stall_fall!r}")
        finish = self.exact_finish_tolerance
        if not (finish == 0 or self.tolerance < finish < np.inf):
            raise InputError(f"strategy.exact_finish_tolerance must be 0 (off) or above tolerance ({self.tolerance}), "
                             f"got {finish!r}")
        object.__setattr__(self, "solve_frame", SurfaceKind.parse(self.solve_frame, "strategy.solve_frame"))
        for term, weight in self.cost_weights.items():
            if term not in COST_TERMS:
                raise InputError(f"cost: unknown term {term!r}; known: {', '.join(COST_TERMS)}")
            if not (np.isfinite(weight) and weight >= 0):
                raise InputError(f"cost.{term} must be a non-negative weight, got {weight!r}")
        if not isinstance(self.convexified_costs, (tuple, list)) or any(t not in COST_TERMS for t in self.convexified_costs):
            raise InputError(f"strategy.convexified_costs must list cost terms ({', '.join(COST_TERMS)}), "
                             f"got {self.convexified_costs!r}")
        if not any(self.cost_weights.values()):
            raise InputError(f"cost: at least one weight must be positive, got {self.cost_weights}")
        if not (np.isfinite(self.passive_damping) and self.passive_damping >= 0):
            raise InputError(f"passive_torques.damping must be a non-negative N m s/rad, got {self.passive_damping!r}")
        if self.passive_torques and not self.passive_joints:
            raise InputError("passive_torques.enabled needs at least one joint under passive_torques.joints")
        if self.cost_weights.get("passive_torque") and not self.passive_torques:
            raise InputError(f"cost.passive_torque is {self.cost_weights['passive_torque']!r} but "
                             "passive_torques.enabled is false: there are no passive torques to weigh")
        if len(self.trunk_limits) != 2 or not all(np.isfinite(v) and v >= 0 for v in self.trunk_limits):
            raise InputError("trunk_stability.limits must be [horizontal, vertical] non-negative m/s^2, "
                             f"got {list(self.trunk_limits)!r}")
        if not (np.isfinite(self.trunk_reference_speed) and self.trunk_reference_speed > 0):
            raise InputError(f"trunk_stability.reference_speed must be a positive speed (m/s), "
                             f"got {self.trunk_reference_speed!r}")
        if not (np.isfinite(self.trunk_speed_exponent) and 0 <= self.trunk_speed_exponent <= 3):
            raise InputError(f"trunk_stability.speed_exponent must be in [0, 3], got {self.trunk_speed_exponent!r}")
        lo, hi = self.step_time_bounds
        if not (0 < lo < hi):
            raise InputError(f"step_time_bounds must satisfy 0 < lower < upper, got {self.step_time_bounds}")

    def check_speed(self, speed: float, what: str = "belt speed") -> float:
        """The speed (m/s) if admissible, else InputError naming it and the limits."""
        return _within(speed, what, "m/s", self.speed_limits)

    def check_grade(self, grade, what: str = "grade") -> float:
        """The grade (deg, uphill positive) if admissible, else InputError naming it and the limits."""
        return _within(grade, what, "deg", self.grade_limits)


def _within(value, what: str, unit: str, limits) -> float:
    """float(value) if finite within limits [lo, hi], else InputError naming it, `unit` and the limits."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number of {unit}, got {value!r}") from None
    lo, hi = limits
    if not np.isfinite(v) or not lo <= v <= hi:
        raise InputError(f"{what} {value!r} {unit} is outside the admissible range [{lo}, {hi}] {unit}")
    return v


def _names(value):
    """A list of names as a tuple; anything else as it is, for check() to name."""
    return tuple(value) if isinstance(value, (list, tuple)) else value


def _resolve(path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() or p.exists() else DATA_DIR / p


def _edits_files(value) -> tuple[Path, ...]:
    """model_edits: a list of YAML files (as given, else in the package's config folder)."""
    if not isinstance(value, (list, tuple)) or not all(isinstance(f, (str, Path)) and str(f) for f in value):
        raise InputError(f"gait settings: model_edits must be a list of model edits YAML files, got {value!r}")
    return tuple(config_file(f) for f in value)


def load_gait_settings(params: dict | None = None) -> GaitSettings:
    """Parse the ros__parameters of config/gait.yaml (the package's by default)."""
    params = params if params is not None else default_parameters("gait.yaml", "treadgait_gait")
    try:
        tracking, residual = params["tracking"], params["residual_scale"]
        bounds = {}
        for name, pair in params["bounds"].items():
            if not isinstance(pair, (list, tuple)) or len(pair) != 2 or pair[0] > pair[1]:
                raise InputError(f"gait settings: bounds.{name} must be [lower, upper], got {pair!r}")
            bounds[name] = tuple(float(v) for v in pair)
        settings = GaitSettings(
            model_file=_resolve(params["model_file"]),
            model_edits=params["model_edits"],   # checked: a list of files
            reference_file=_resolve(params["reference_file"]),
            scheme=str(params["scheme"]),
            intervals=int(params["intervals"]),
            tolerance=float(params["tolerance"]),
            constraint_tolerance=float(params["constraint_tolerance"]),
            acceptable_tolerance=float(params["acceptable_tolerance"]),
            acceptable_iterations=params["acceptable_iterations"],   # checked: an integer
            max_iterations=int(params["max_iterations"]),
            speed_limits=tuple(float(v) for v in params["speed_limits"]),
            step_time_bounds=tuple(float(v) for v in params["step_time_bounds"]),
            effort_exponent=float(params["effort_exponent"]),
            coordinate_weight=float(tracking["coordinate_weight"]),
            activation_weight=float(tracking["activation_weight"]),
            lumbar_weight=float(tracking["lumbar_weight"]),
            rotational_residual_scale=float(residual["rotational"]),
            translational_residual_scale=float(residual["translational"]),
            bounds=bounds,
            speed_bound=float(params["speed_bound"]),
            grf_threshold=float(params["grf_threshold"]),
            conditional_switch_width=float(params["conditional_switch_width"]),
            starts=tuple(params["strategy"]["starts"]),
            warm_starts=tuple(params["strategy"]["warm_starts"]),
            split_start=str(params["strategy"]["split_start"]),
            split_steps=params["strategy"]["split_steps"],   # checked: an integer
            grade_limits=tuple(float(v) for v in params["grade_limits"]),
            solve_frame=SurfaceKind.parse(params["strategy"]["solve_frame"], "strategy.solve_frame"),
            limited_memory_iterations=params["strategy"]["limited_memory_iterations"],   # checked: an integer
            seed=params["strategy"]["seed"],   # checked: an integer
            polish_mu_init=float(params["strategy"]["polish_mu_init"]),
            coarse_intervals=params["strategy"]["coarse_intervals"],   # checked: an integer
            coarse_stall_iterations=params["strategy"]["coarse_stall_iterations"],   # checked: an integer
            warm_stall_iterations=params["strategy"]["warm_stall_iterations"],   # checked: an integer
            warm_stall_fall=float(params["strategy"]["warm_stall_fall"]),
            refine_mu_init=float(params["strategy"]["refine_mu_init"]),
            warm_coarse_intervals=params["strategy"]["warm_coarse_intervals"],   # checked: an integer
            transition_mu_init=float(params["strategy"]["transition_mu_init"]),
            convexified_costs=_names(params["strategy"]["convexified_costs"]),
            exact_finish_tolerance=float(params["strategy"]["exact_finish_tolerance"]),
            perturbation_deg=float(params["strategy"]["perturbation_deg"]),
            cost_weights={str(k): float(v) for k, v in params["cost"].items()},
            passive_torques=bool(params["passive_torques"]["enabled"]),
            passive_damping=float(params["passive_torques"]["damping"]),
            passive_joints={str(name): PassiveJoint.parse(str(name), value)
                            for name, value in params["passive_torques"]["joints"].items()},
            trunk_body=str(params["trunk_stability"]["body"]),
            trunk_limits=tuple(float(v) for v in params["trunk_stability"]["limits"]),
            trunk_reference_speed=float(params["trunk_stability"]["reference_speed"]),
            trunk_speed_exponent=float(params["trunk_stability"]["speed_exponent"]),
        )
    except KeyError as err:
        raise InputError(f"gait settings lack {err}") from None
    except (TypeError, ValueError) as err:
        raise InputError(f"gait settings: {err}") from None
    settings.check()
    return settings
