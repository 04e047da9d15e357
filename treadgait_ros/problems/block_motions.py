"""The block on a moving belt: fall, rotate, translate (paper, Tables 1 and 2; Fig. 3).

Each motion is solved twice: a tracking problem on artificial reference states (what the
motion should look like), whose solution is the initial guess of a predictive problem that
minimizes the integral of |controls|^3 under the same bounds and end conditions. Both use
implicit multibody dynamics with the contact against the belt surface moving at the belt
velocity (-belt_speed along ground x). Frames: OpenSim ground (x forward, y up); the belt
surface is y = 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from treadgait_ros.collocation import (
    Method,
    OptimalControlProblem,
    Solution,
    SolverOptions,
    Transcription,
    check_intervals,
    solve_transcription,
)
from treadgait_ros.errors import InputError
from treadgait_ros.metrics.block import block_measures
from treadgait_ros.models.naming import control_path, speed_path, value_path
from treadgait_ros.settings import DATA_DIR, default_parameters

MOTIONS = ("fall", "rotate", "translate")
REST = "rest"  # a block_ty setting resolved to resting_height() when the problem is built


@dataclass(frozen=True)
class BlockMotion:
    """One motion's settings in SI units (angles rad). Speeds: coordinate -> value, where the
    word 'belt' in the YAML stands for the belt surface's velocity."""

    name: str
    duration: float
    intervals: int
    tracked: str
    bounds: dict
    initial: dict
    final: dict
    initial_speeds: dict
    final_speeds: dict
    final_rest_tolerance: float | None = None
    drop_height: float | None = None
    start_angle: float | None = None
    distance: float | None = None


@dataclass(frozen=True)
class BlockStudy:
    """Settings of the whole block study (config/block.yaml)."""

    model_file: Path
    belt_speed: float
    scheme: str
    tolerance: float
    max_iterations: int
    state_weight: float
    effort_weight: float
    motions: dict = field(default_factory=dict)

    @property
    def belt_velocity(self) -> float:
        """Velocity of the belt surface along ground x, m/s (negative: moving posteriorly)."""
        return -self.belt_speed


def _positive(value, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise InputError(f"{what} must be positive, got {value!r}")
    return v


def load_block_study(params: dict | None = None, *, intervals: int | None = None) -> BlockStudy:
    """Parse block settings (the ros__parameters of config/block.yaml by default).

    intervals overrides every motion's mesh (must be a positive integer)."""
    params = params if params is not None else default_parameters("block.yaml", "treadgait_block")
    if intervals is not None:
        check_intervals(intervals)
    try:
        model_file = Path(params["model_file"])
        if not model_file.is_absolute() and not model_file.exists():
            model_file = DATA_DIR / "block" / model_file
        belt_speed = float(params["belt_speed"])
        if not np.isfinite(belt_speed) or belt_speed < 0:
            raise InputError(f"belt_speed must be a non-negative number of m/s, got {belt_speed!r}")
        tracking = params["tracking"]
        study = BlockStudy(
            model_file=model_file, belt_speed=belt_speed, scheme=str(params["scheme"]),
            tolerance=_positive(params["tolerance"], "tolerance"),
            max_iterations=int(params["max_iterations"]),
            state_weight=_positive(tracking["state_weight"], "tracking.state_weight"),
            effort_weight=_positive(tracking["effort_weight"], "tracking.effort_weight"),
        )
        raw_motions = params["motions"]
    except KeyError as err:
        raise InputError(f"block settings lack {err}") from None
    motions = {name: _parse_motion(name, raw_motions.get(name), study, intervals) for name in MOTIONS}
    return BlockStudy(**{**study.__dict__, "motions": motions})


def _parse_motion(name: str, raw: dict | None, study: BlockStudy, intervals: int | None) -> BlockMotion:
    if not isinstance(raw, dict):
        raise InputError(f"block settings: motion {name!r} is missing or not a mapping")
    rot = {"block_rz"}  # rotational coordinates of the block: settings in deg

    def si(coord, value, where):
        if isinstance(value, str) and value.strip() == "belt" and where.endswith("speeds"):
            return study.belt_velocity if coord == "block_tx" else 0.0
        if isinstance(value, str) and value.strip() == "rest" and coord == "block_ty" \
                and where in ("initial", "final"):
            return REST
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InputError(f"motion {name!r}: {where}.{coord} must be a number, got {value!r}") from None
        return np.deg2rad(v) if coord in rot else v

    def table(key, pairs=False):
        out = {}
        for coord, value in (raw.get(key) or {}).items():
            if pairs:
                if not isinstance(value, (list, tuple)) or len(value) != 2:
                    raise InputError(f"motion {name!r}: {key}.{coord} must be [lower, upper], got {value!r}")
                lo, hi = si(coord, value[0], key), si(coord, value[1], key)
                if lo > hi:
                    raise InputError(f"motion {name!r}: contradictory bounds {key}.{coord} = {value!r}")
                out[coord] = (lo, hi)
            else:
                out[coord] = si(coord, value, key)
        return out

    try:
        n = intervals if intervals is not None else int(raw["intervals"])
        if name == "translate":
            distance = _positive(raw["distance"], "motion 'translate': distance")
            if study.belt_speed <= 0:
                raise InputError("motion 'translate' needs a moving belt: belt_speed is 0")
            duration = distance / study.belt_speed
        else:
            distance, duration = None, _positive(raw["duration"], f"motion {name!r}: duration")
        check_intervals(n)
        return BlockMotion(
            name=name, duration=duration, intervals=n, tracked=str(raw["tracked"]),
            bounds=table("bounds", pairs=True), initial=table("initial"), final=table("final"),
            initial_speeds=table("initial_speeds"), final_speeds=table("final_speeds"),
            final_rest_tolerance=raw.get("final_rest_tolerance"),
            drop_height=raw.get("drop_height"),
            start_angle=np.deg2rad(raw["start_angle"]) if "start_angle" in raw else None,
            distance=distance,
        )
    except KeyError as err:
        raise InputError(f"block settings: motion {name!r} lacks {err}") from None


# ---- statics of the contact --------------------------------------------------------------------
@lru_cache(maxsize=8)
def resting_height(model, belt_velocity: float = 0.0) -> float:
    """Block centre height (block_ty, m) at which the contact carries the weight, level block
    (solved once per model and belt velocity: references and bounds all use it)."""
    weight = model.weight
    idx = model.coordinate_names.index("block_ty")
    centre0 = float(model.contact_sphere_centres(np.zeros(model.nq))[1, 0])
    radius = model.spec.spheres[0].radius

    def excess(ty):
        q = np.zeros(model.nq)
        q[idx] = ty
        force, _ = model.contact_forces(q, np.zeros(model.nq), belt_velocity)
        return float(np.sum(np.asarray(force)[1, :])) - weight

    top = radius - centre0  # sphere just touching
    return brentq(excess, top - 0.5 * radius, top, xtol=1e-14)


# ---- references ---------------------------------------------------------------------------------
def reference(model, motion: BlockMotion, study: BlockStudy, t) -> dict:
    """Artificial reference coordinates (SI) of a motion as CasADi expressions of time t [s]."""
    rest = resting_height(model, study.belt_velocity)
    g = -model.gravity[1]
    ref = {"block_tx": ca.SX(motion.initial.get("block_tx", 0.0)) + 0 * t,
           "block_ty": ca.SX(rest) + 0 * t, "block_rz": ca.SX(motion.initial.get("block_rz", 0.0)) + 0 * t}
    rides = motion.initial_speeds.get("block_tx") == study.belt_velocity
    if rides:
        ref["block_tx"] = motion.initial.get("block_tx", 0.0) + study.belt_velocity * t
    if motion.name == "fall":
        ty0 = fall_start_height(model, motion)
        ref["block_ty"] = ca.fmax(rest, ty0 - 0.5 * g * t**2)
        # at rest in the lab until it lands, then carried by the belt
        landing = np.sqrt(2.0 * (ty0 - rest) / g)
        ref["block_tx"] = motion.initial.get("block_tx", 0.0) + study.belt_velocity * ca.fmax(0, t - landing)
    elif motion.name == "rotate":
        theta = motion.start_angle * 0.5 * (1 + ca.cos(np.pi * t / motion.duration))
        ref["block_rz"] = theta
        # keep the sphere's centre at its resting height while the block turns about it
        q = ca.vertcat(theta, 0, 0)
        offset = model.contact_sphere_centres(q)[1, 0]
        centre_rest = rest + float(model.contact_sphere_centres(np.zeros(model.nq))[1, 0])
        ref["block_ty"] = centre_rest - offset
    return ref


def fall_start_height(model, motion: BlockMotion) -> float:
    """block_ty at t = 0 of the fall: the sphere's lowest point drop_height above the belt."""
    drop = _positive(motion.drop_height, "motion 'fall': drop_height")
    centre0 = float(model.contact_sphere_centres(np.zeros(model.nq))[1, 0])
    return drop + model.spec.spheres[0].radius - centre0


# ---- problems -----------------------------------------------------------------------------------
@dataclass
class BlockProblem:
    """A block problem and the expressions needed to read its results."""

    ocp: OptimalControlProblem
    transcription: Transcription
    grf: ca.SX  # (6,) contact force on the block (N) and its point (m), ground frame


def _problem(model, motion: BlockMotion, study: BlockStudy, kind: str) -> BlockProblem:
    ocp = OptimalControlProblem(f"block {motion.name} {kind}")
    names = model.coordinate_names
    initial = dict(motion.initial)
    final = dict(motion.final)
    if motion.name == "fall":
        initial["block_ty"] = fall_start_height(model, motion)
    for table in (initial, final):
        if table.get("block_ty") == REST:
            table["block_ty"] = resting_height(model, study.belt_velocity)
    bounds = [motion.bounds.get(c, model.coordinate_range(c)) for c in names]
    for c, (lo, hi) in zip(names, bounds):
        for where, table in (("initial", initial), ("final", final)):
            if c in table and not lo - 1e-12 <= table[c] <= hi + 1e-12:
                raise InputError(f"motion {motion.name!r}: {where} {c} = {table[c]} lies outside "
                                 f"its bounds [{lo}, {hi}]")
    fin = [final.get(c) for c in names]
    if motion.final_rest_tolerance is not None:
        rest = resting_height(model, study.belt_velocity)
        tol = _positive(motion.final_rest_tolerance, f"motion {motion.name!r}: final_rest_tolerance")
        fin[names.index("block_ty")] = (rest - tol, rest + tol)
    q = ocp.add_states([value_path(model, c) for c in names], [b[0] for b in bounds],
                       [b[1] for b in bounds], initial=[initial.get(c) for c in names], final=fin,
                       scale=0.1)
    qd = ocp.add_states([speed_path(model, c) for c in names], -5.0, 5.0,
                        initial=[motion.initial_speeds.get(c) for c in names],
                        final=[motion.final_speeds.get(c) for c in names])
    lo, hi = model.actuator_control_bounds
    u = ocp.add_controls([control_path(a) for a in model.actuator_names], list(lo), list(hi))
    ocp.set_final_time(motion.duration)
    ocp.set_der(q, qd)
    weight = model.weight
    residual = model.dynamics_residual(q, qd, ocp.der(qd), ca.SX(0, 1), ca.SX(0, 1), u, study.belt_velocity)
    ocp.add_implicit_dynamics(residual / weight)
    force, point = model.contact_forces(q, qd, study.belt_velocity)
    grf = ca.vertcat(ca.sum2(force), point[:, 0])
    if kind == "tracking":
        ref = reference(model, motion, study, ocp.t)
        error = ca.sumsqr(ca.vertcat(*[q[i] - ref[c] for i, c in enumerate(names)]))
        ocp.add_integral_cost(study.state_weight * error, "tracking")
        ocp.add_integral_cost(study.effort_weight * ca.sumsqr(u), "effort")
    else:
        ocp.add_integral_cost(ca.sum1(ca.fabs(u) ** 3), "effort")
    method = Method(study.scheme, motion.intervals)
    return BlockProblem(ocp, Transcription(ocp, method), grf)


def tracking_problem(model, motion: BlockMotion, study: BlockStudy) -> BlockProblem:
    """Track the motion's artificial reference (squared error plus a little effort)."""
    return _problem(model, motion, study, "tracking")


def predictive_problem(model, motion: BlockMotion, study: BlockStudy) -> BlockProblem:
    """Minimize the integral of sum |u|^3 under the motion's bounds and end conditions."""
    return _problem(model, motion, study, "predictive")


def reference_guess(model, motion: BlockMotion, study: BlockStudy, points: int = 201) -> Solution:
    """The reference sampled as a Solution (speeds by differentiation, no actuation)."""
    t = ca.SX.sym("t")
    ref = reference(model, motion, study, t)
    time = np.linspace(0.0, motion.duration, points)
    states = {}
    for c in model.coordinate_names:
        fn = ca.Function("ref", [t], [ref[c], ca.jacobian(ref[c], t)])
        values = np.array([[float(v) for v in fn(ti)] for ti in time])
        states[value_path(model, c)] = values[:, 0]
        states[speed_path(model, c)] = values[:, 1]
    return Solution(time=time, states=states)


# ---- the study ----------------------------------------------------------------------------------
@dataclass
class MotionResult:
    """Tracked and predicted solutions of one motion, their GRFs and the measures."""

    motion: BlockMotion
    tracking: Solution
    predicted: Solution
    tracking_grf: np.ndarray  # (n, 6): force x, y, z (N), point x, y, z (m), ground frame
    predicted_grf: np.ndarray
    body_weight: float  # N
    measures: dict


def solve_motion(model, motion: BlockMotion, study: BlockStudy, progress=None) -> MotionResult:
    """Tracking, then prediction from it; progress(stage, IterationInfo) sees every iteration."""
    options = SolverOptions(tol=study.tolerance, max_iter=study.max_iterations)

    def report(stage):
        return (lambda info: progress(stage, info)) if progress else None

    track = tracking_problem(model, motion, study)
    tracked = solve_transcription(track.transcription, reference_guess(model, motion, study),
                                  options, report("tracking"))
    pred = predictive_problem(model, motion, study)
    predicted = solve_transcription(pred.transcription, tracked, options, report("predictive"))
    weight = model.weight
    track_grf = track.transcription.sample(tracked, track.grf)
    pred_grf = pred.transcription.sample(predicted, pred.grf)
    measures = block_measures(model, motion, tracked, predicted, pred_grf, weight)
    return MotionResult(motion, tracked, predicted, track_grf, pred_grf, weight, measures)
