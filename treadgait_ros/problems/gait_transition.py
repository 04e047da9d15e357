"""Gait through a belt-speed change: a non-periodic problem over several steps, from the
periodic gait at the old speed to the periodic gait at the new one, under the belt speed the
protocol commands (its ramp).

Time t = 0 is the start of the ramp and the first sample of the old gait's half cycle. The
belts run at v(t) = V0 + (V1 - V0) s(min(t / S, 1)), s(x) = x^2 (3 - 2 x) (smoothstep: the
acceleration is continuous at both ends of the ramp), S the ramp time [s]. The problem starts
on every state of the old gait's first sample and ends on every state of the new gait's first
sample, mirrored after an odd number of steps. The forward translation is free at the end: the
body may drift on the belt. Its steps are the old gait's for the first half, the new gait's for
the rest, as many as cover the ramp and one more step, and its duration tf is theirs, fixed:
with a free duration the cost per distance drove tf to its upper bound (0.7 -> 1.2 m/s over
2 s, 50 intervals a step: 3.6 s for 5 steps, objective 0.133). The cost is the predictive one
(settings' cost terms) per distance walked on the belt, V1 tf - (V1 - V0) S / 2 (the integral
of v for tf >= S). The mesh has settings.intervals intervals per step.

V0, V1, S and the grade are NLP parameters, and the end states are bounds, so every transition
of one model and settings shares one point function (and its compiled code). It is solved on
the full mesh from a small first barrier parameter (settings.transition_mu_init: 0.7 -> 1.2 m/s
over 2 s, 50 intervals a step, 2026-12-18, 112 iterations to 0.0106 where IPOPT's default took
249 to 0.0935). Searched on the strategy's coarse mesh and refined (as cold predictions are), the
same transition took 235 coarse iterations and more than 340 refining ones.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from treadgait_ros.collocation import Method, NlpSolver, OptimalControlProblem, Solution, SolverOptions, Transcription
from treadgait_ros.errors import InputError
from treadgait_ros.models.naming import activation_path, speed_path, tendon_force_path, value_path
from treadgait_ros.problems.gait_cycle import chain_steps, mirrored_name, reference_guess
from treadgait_ros.problems.gait_problem import GRADE, GRADE_LIMIT, add_costs_per_distance, declare_gait_dynamics
from treadgait_ros.problems.gait_settings import GaitSettings
from treadgait_ros.problems.gait_structure import GaitStructure, gait_structure
from treadgait_ros.problems.gait_prediction import coordinate_series, stride_outputs
from treadgait_ros.problems.gait_strategy import barrier_from, descend, phase_summaries
from treadgait_ros.problems.surface import Surface, SurfaceKind, graded_gravity

START_SPEED, END_SPEED, RAMP_TIME = "start_speed", "end_speed", "ramp_time"   # NLP parameters, m/s, m/s, s


@dataclass(frozen=True)
class SpeedRamp:
    """A belt-speed change from `start` to `end` [m/s] over `ramp` s (smoothstep, module
    docstring), both belts, at `grade_deg`."""

    start: float
    end: float
    ramp: float
    grade_deg: float = 0.0

    def __post_init__(self):
        if not (np.isfinite(self.ramp) and self.ramp > 0):
            raise InputError(f"ramp time must be a positive number of s, got {self.ramp!r}")

    @property
    def speeds(self) -> str:
        """'0.700 -> 1.200 m/s' (what the planner says plays: GaitPlayback.playing)."""
        return f"{self.start:.3f} -> {self.end:.3f} m/s"

    @property
    def label(self) -> str:
        """'0.700 -> 1.200 m/s over 2 s' (logs and reports)."""
        return f"{self.speeds} over {self.ramp:g} s"

    def speed(self, t):
        """Belt speed [m/s] at t [s] (numbers or arrays)."""
        x = np.clip(np.asarray(t, dtype=float) / self.ramp, 0.0, 1.0)
        return self.start + (self.end - self.start) * x * x * (3.0 - 2.0 * x)

    def distance(self, tf: float) -> float:
        """Belt travel [m] from 0 to tf >= ramp."""
        return self.end * tf - (self.end - self.start) * self.ramp / 2


def _ramp_speed(t, v0, v1, ramp):
    """v(t) as a CasADi expression (module docstring)."""
    x = ca.fmin(t / ramp, 1.0)
    return v0 + (v1 - v0) * x * x * (3.0 - 2.0 * x)


def steps_for(ramp: SpeedRamp, start_step_s: float, end_step_s: float) -> int:
    """Half cycles the transition spans: the fewest, at least 2, whose steps (the old gait's
    for the first half, the new gait's for the rest) last the ramp and one more new step."""
    steps = 2
    while step_duration(steps, start_step_s, end_step_s) < ramp.ramp + end_step_s:
        steps += 1
    return steps


def step_duration(steps: int, start_step_s: float, end_step_s: float) -> float:
    """Duration [s] of `steps` half cycles, the first steps // 2 of start_step_s, the rest of end_step_s."""
    return (steps // 2) * start_step_s + (steps - steps // 2) * end_step_s


def end_state(model, structure: GaitStructure, gait: Solution, mirrored: bool) -> dict:
    """The state values (name -> number) of a half cycle's first sample, or of its mirror:
    coordinates, speeds, activations and compliant muscles' normalized tendon forces."""
    names = [value_path(model, c) for c in model.coordinate_names] + \
        [speed_path(model, c) for c in model.coordinate_names] + [activation_path(m) for m in model.muscle_names] + \
        [tendon_force_path(m) for m in model.compliant_names]
    out = {}
    for name in names:
        source = mirrored_name(model, structure, name) if mirrored else name
        out[name] = float(gait.states[source][0])
    return out


@dataclass
class TransitionProblem:
    """A built transition problem of `steps` half cycles between two given gaits."""

    ocp: OptimalControlProblem
    transcription: Transcription
    steps: int
    solver: NlpSolver = field(init=False)

    def __post_init__(self):
        self.solver = NlpSolver(self.transcription)

    def solve(self, ramp: SpeedRamp, guess: Solution, options: SolverOptions, progress=None) -> Solution:
        """Solve under `ramp` from a guess; the solution's meta records the ramp."""
        sol = self.solver.solve(guess, options, progress, {
            START_SPEED: ramp.start, END_SPEED: ramp.end, RAMP_TIME: ramp.ramp,
            GRADE: float(np.deg2rad(ramp.grade_deg))})
        sol.meta.update({"kind": "transition", "surface": "treadmill", "start_speed_mps": ramp.start,
                         "end_speed_mps": ramp.end, "ramp_s": ramp.ramp, "grade_deg": ramp.grade_deg,
                         "steps": self.steps})
        return sol


def transition_problem(model, settings: GaitSettings, ramp: SpeedRamp, start_gait: Solution,
                       end_gait: Solution, steps: int, intervals: int | None = None) -> TransitionProblem:
    """The transition from the first sample of `start_gait` (a half cycle at ramp.start, belt
    frame) to that of `end_gait` (at ramp.end), mirrored when `steps` is odd, in the duration
    of its steps (step_duration), on `intervals` (default settings.intervals) a step."""
    structure = gait_structure(model)
    ocp = OptimalControlProblem("gait transition treadmill")
    v0 = ocp.add_parameters([START_SPEED], 0.0, np.inf, guess=1.0)
    v1 = ocp.add_parameters([END_SPEED], 0.0, np.inf, guess=1.0)
    ramp_time = ocp.add_parameters([RAMP_TIME], 1e-3, np.inf, guess=1.0)
    grade = ocp.add_parameters([GRADE], -GRADE_LIMIT, GRADE_LIMIT, guess=0.0)
    belt_velocity = -_ramp_speed(ocp.t, v0, v1, ramp_time)
    first = end_state(model, structure, start_gait, mirrored=False)
    last = end_state(model, structure, end_gait, mirrored=steps % 2 == 1)
    last.pop(value_path(model, structure.forward_coordinate))   # free: the body may drift on the belt
    symbols = declare_gait_dynamics(model, settings, ocp, structure, belt_velocity, grade,
                                    initial=first, final=last)
    # held by its bounds, an unknown scaled by 1 s: the point function holds no duration
    ocp.set_final_time(step_duration(steps, start_gait.duration, end_gait.duration), scale=1.0, unknown=True)
    add_costs_per_distance(model, settings, ocp, symbols, v1 * ocp.tf - (v1 - v0) * ramp_time / 2, -belt_velocity)
    method = Method(settings.scheme, (intervals or settings.intervals) * steps)
    return TransitionProblem(ocp, Transcription(ocp, method), steps)


def shared_transition_problem(predictor) -> TransitionProblem:
    """A small transition problem (one interval a step, the reference motion at both ends):
    its point function is every transition's of the predictor's model and settings, so
    compiling it (`treadgait compile --transitions`) compiles theirs."""
    reference = reference_guess(predictor.model, predictor.reference, predictor.structure, treadmill=True)
    return transition_problem(predictor.model, predictor.settings, SpeedRamp(1.0, 1.0, 1.0), reference, reference,
                              2, intervals=1)


def transition_guess(model, structure: GaitStructure, start_gait: Solution, end_gait: Solution,
                     steps: int) -> Solution:
    """The old gait's half cycles for the first half of the steps, then the new gait's, each
    step mirrored from the last (gait_cycle.chain_steps)."""
    first = steps // 2
    return chain_steps(model, structure, [start_gait] * first + [end_gait] * (steps - first))


@dataclass
class TransitionResult:
    """A solved transition: the ramp, the two periodic gaits it joins (GaitResults), the
    solution, outputs on its points (problems.gait_prediction.stride_outputs under the ramp's
    belt speeds) and measures."""

    ramp: SpeedRamp
    start: object
    end: object
    solution: Solution
    outputs: dict
    measures: dict


def transition_measures(model, structure: GaitStructure, ramp: SpeedRamp, solution: Solution, outputs: dict,
                        start_gait: Solution, end_gait: Solution, steps: int) -> dict:
    """State gaps to both periodic gaits (largest |difference| of the coordinates, rad or m, the
    end's forward translation aside), and the momentum balance over the transition: the change
    of the centre of mass's momentum against the impulse of the GRFs and gravity (N s, x and y;
    trapezoids on the solution's points), with its residual relative to m g T."""
    coords = list(model.coordinate_names)
    first = end_state(model, structure, start_gait, mirrored=False)
    last = end_state(model, structure, end_gait, mirrored=steps % 2 == 1)
    forward = value_path(model, structure.forward_coordinate)
    gap_start = max(abs(solution.states[value_path(model, c)][0] - first[value_path(model, c)]) for c in coords)
    gap_end = max(abs(solution.states[value_path(model, c)][-1] - last[value_path(model, c)]) for c in coords
                  if value_path(model, c) != forward)
    q, qd = coordinate_series(model, solution)
    velocity = np.asarray(model.com_velocity.map(q.shape[1])(q, qd))
    momentum = model.total_mass * (velocity[:2, -1] - velocity[:2, 0])
    gravity = graded_gravity(model.gravity, float(np.deg2rad(ramp.grade_deg)))
    grf = outputs["grf_r"] + outputs["grf_l"]
    impulse = np.trapezoid(grf[:, :2], solution.time, axis=0) + model.total_mass * gravity[:2] * solution.duration
    scale = model.weight * solution.duration
    return {
        "converged": bool(solution.success), "status": solution.status, "iterations": int(solution.iterations),
        "solve_time_s": float(solution.solve_time_s), "objective": float(solution.objective),
        "start_speed_mps": ramp.start, "end_speed_mps": ramp.end, "ramp_s": ramp.ramp, "grade_deg": ramp.grade_deg,
        "duration_s": float(solution.duration), "steps": steps,
        "intervals": int(solution.meta.get("intervals", 0)),
        "start_state_gap": float(gap_start), "end_state_gap": float(gap_end),
        "momentum_change_ns": momentum.tolist(), "grf_gravity_impulse_ns": impulse.tolist(),
        "momentum_residual_of_mgt": float(np.max(np.abs(momentum - impulse)) / scale),
    }


def predict_transition(predictor, ramp: SpeedRamp, start=None, end=None, progress=None,
                       resume: Solution | None = None) -> TransitionResult:
    """The transition under `ramp` between the periodic treadmill gaits at ramp.start and
    ramp.end (GaitResults; predicted here when not given: the old one by the strategy, the
    new one warm from it). Its descent: the strategy's warm start kind (settings.warm_starts[0])
    from transition_guess, the first barrier parameter settings.transition_mu_init; or from
    `resume`, the last iterate of a stopped solve of the same transition (its multipliers kept:
    the descent goes on from its primal-dual point)."""
    model, settings, structure = predictor.model, predictor.settings, predictor.structure
    if start is None:
        start = predictor.predict(Surface(SurfaceKind.TREADMILL, ramp.start, grade_deg=ramp.grade_deg),
                                  progress=progress)
    if end is None:
        end = predictor.predict(Surface(SurfaceKind.TREADMILL, ramp.end, grade_deg=ramp.grade_deg),
                                guess=start.half, progress=progress)
    steps = steps_for(ramp, start.half.duration, end.half.duration)
    problem = transition_problem(model, settings, ramp, start.half, end.half, steps)
    if resume is not None:
        guess = resume
    else:
        guess = transition_guess(model, structure, start.half, end.half, steps)
        guess.multipliers = {}
    report = (lambda stage: (lambda info: progress(stage, info))) if progress else (lambda stage: None)
    # a small first barrier keeps the descent near its guess (a resumed one, with multipliers,
    # starts at polish_mu_init as every exact descent from a primal-dual point does); a stalled
    # convexified descent hands over to the exact finish, as a warm start's does
    options = replace(barrier_from(predictor.options, settings.transition_mu_init), finish_stall=settings.warm_stall)
    outcome = descend(problem, ramp, guess, settings.warm_starts[0], options, report,
                      settings.limited_memory_iterations, settings.polish_mu_init)
    solution = outcome.solution
    outputs = stride_outputs(model, structure, solution, Surface(SurfaceKind.TREADMILL, ramp.end),
                             belt_speeds=ramp.speed(solution.time))
    measures = transition_measures(model, structure, ramp, solution, outputs, start.half, end.half, steps)
    measures["phases"] = phase_summaries(outcome.phases)
    return TransitionResult(ramp, start, end, solution, outputs, measures)
