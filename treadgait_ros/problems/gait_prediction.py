"""Predict gait at one speed on one surface: tracking (when there is no guess), the
prediction by the solve strategy (gait_strategy), the full stride, and its measures.

    result = GaitPredictor(model, settings).predict(Surface(SurfaceKind.TREADMILL, 1.2))
    result.stride["/jointset/hip_r/hip_flexion_r/value"], result.measures["step_time_s"]

A guess solved on another surface or speed is moved into this problem's frame first
(gait_cycle.change_frame), so warm starts across speeds and surfaces work as they are.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from treadgait_ros.collocation import Solution, SolverOptions
from treadgait_ros.io.sto import read_sto
from treadgait_ros.errors import InputError, TreadgaitError
from treadgait_ros.metrics.asymmetry import fast_side, side_measures
from treadgait_ros.metrics.gait import GAIT_MEASURES, StrideData, gait_measures
from treadgait_ros.metrics.gait_cycle import ANGLES, curve_rmse
from treadgait_ros.problems.active_bounds import active_bounds
from treadgait_ros.problems.gait_cycle import (change_frame, full_stride, perturbed, reference_guess, time_scaled,
                                              with_tendon_forces)
from treadgait_ros.models.passive_torques import passive_generalized_forces_expr
from treadgait_ros.problems.gait_problem import predictive_problem, split_belt_problem, tracking_problem
from treadgait_ros.problems.surface import ProblemKind, Surface, SurfaceKind
from treadgait_ros.problems.gait_settings import GaitSettings
from treadgait_ros.problems.gait_strategy import (barrier_from, choose, converged, descend, near_start, origin, refine,
                                                  two_level_descend)
from treadgait_ros.problems.gait_structure import SIDES, GaitStructure, gait_structure
from treadgait_ros.models.metabolics import basal_rate
from treadgait_ros.models.naming import (activation_path, control_path, speed_path, tendon_force_path,
                                         tendon_force_rate_path, value_path)

JOINT_ANGLES = ("hip_flexion", "knee_angle", "ankle_angle")


@dataclass
class GaitResult:
    """Prediction on one surface: half-cycle solution, full stride, sampled outputs
    (per-foot GRF and centre of pressure, heels, COM on the stride points) and measures."""

    surface: Surface
    half: Solution
    stride: Solution
    outputs: dict
    measures: dict
    tracking: Solution | None = None
    stages: dict = field(default_factory=dict)


COMPLEMENTARITY_TOLERANCE = 1e-4   # IPOPT's compl_inf_tol (its default), which a full solve meets


def solver_options(settings: GaitSettings) -> SolverOptions:
    """IPOPT options of the gait problems: settings.tolerance on the NLP error and
    constraint_tolerance on the constraints; with acceptable_tolerance on, IPOPT also stops
    ("Solved_To_Acceptable_Level", a success) once the NLP error has stayed under it for
    acceptable_iterations iterations in a row with the constraints and complementarity within
    the same tolerances as a full solve (IPOPT's acceptable_* options). With
    strategy.exact_finish_tolerance on, descents with convexified cost Hessians stop at that
    NLP error and finish with the exact Hessian, from polish_mu_init (SolverOptions)."""
    extra = {"constr_viol_tol": settings.constraint_tolerance}
    if settings.acceptable_tolerance:
        extra.update(acceptable_tol=settings.acceptable_tolerance, acceptable_iter=settings.acceptable_iterations,
                     acceptable_constr_viol_tol=settings.constraint_tolerance,
                     acceptable_compl_inf_tol=COMPLEMENTARITY_TOLERANCE)
    return SolverOptions(tol=settings.tolerance, max_iter=settings.max_iterations, extra=extra,
                         exact_finish_tol=settings.exact_finish_tolerance, exact_finish_mu_init=settings.polish_mu_init)


def half_cycle(solution: Solution) -> Solution:
    """The first half of a full-stride solution; a half-cycle solution as it is."""
    if not solution.meta.get("full_stride"):
        return solution
    mid = solution.time[0] + solution.duration / 2
    keep = solution.time <= mid + 1e-12
    half = solution.interpolate(solution.time[keep])
    half.meta = {k: v for k, v in solution.meta.items() if k != "full_stride"}
    return half


def to_surface(guess: Solution, model, structure: GaitStructure, surface: Surface) -> Solution:
    """A guess moved onto `surface` (from the speed and belt velocity it was solved at, meta
    'speed_mps' and 'belt_velocity_mps'; belt velocity 0 when absent); its meta then names
    `surface`.

    A guess solved at another walking speed v0 is first time-scaled to surface.speed v1
    (gait_cycle.time_scaled, factor v0 / v1: same foot placement, on a belt the stance foot
    moving with the new belt), then its frame changed. At 50 intervals, 1.2 -> 1.3 m/s, the
    exact descent from the scaled optimum took 30 iterations to the cold optimum (0.0155648
    against 0.0155645), where the unscaled optimum's took 129; unscaled, on a belt the stance
    foot slips at the new speed (infeasibility 4.9 at the first iterate). The multipliers
    travel with it (the scaled point is near the new optimum)."""
    guess = with_tendon_forces(half_cycle(guess), model)
    old = float(guess.meta.get("belt_velocity_mps", 0.0))
    v0 = guess.meta.get("speed_mps")
    moved = guess.interpolate(guess.time)
    if v0 is not None and float(v0) > 0 and float(v0) != surface.speed:
        factor = float(v0) / surface.speed
        moved, old = time_scaled(guess, model, factor), old / factor
    shift = surface.belt_velocity - old
    if shift:
        moved = change_frame(moved, model, structure, shift)
    moved.meta.update({"surface": surface.kind, "speed_mps": surface.speed,
                       "belt_velocity_mps": surface.belt_velocity, "grade_deg": surface.grade_deg})
    return moved


def stacked(solution: Solution, names) -> np.ndarray:
    """(len(names), n) array of a solution's series by name, one row a series."""
    return np.array([solution[name] for name in names])


def coordinate_series(model, solution: Solution) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd), each (nq, n) [rad or m, rad/s or m/s], of a solution's points."""
    return (stacked(solution, [value_path(model, c) for c in model.coordinate_names]),
            stacked(solution, [speed_path(model, c) for c in model.coordinate_names]))


def tendon_series(model, solution: Solution) -> tuple[np.ndarray, np.ndarray]:
    """(ft, dft), each (n_compliant, n): the compliant muscles' normalized tendon forces and
    their rates [1/s] on a solution's points (0 rows when every tendon is rigid)."""
    n = solution.time.size
    return tuple(stacked(solution, [path(m) for m in model.compliant_names]).reshape(model.n_compliant, n)
                 for path in (tendon_force_path, tendon_force_rate_path))


def contact_belt_velocities(model, structure: GaitStructure, surface: Surface) -> np.ndarray:
    """(n_contacts,) velocity along ground x (m/s) of the surface under each contact."""
    side = {i: s for s in SIDES for i in structure.foot_contacts[s]}
    return np.array([surface.side_belt_velocity(side[i]) for i in range(model.n_contacts)])


def stride_outputs(model, structure: GaitStructure, stride: Solution, surface: Surface,
                   belt_speeds: np.ndarray | None = None) -> dict:
    """Per-foot GRF (n, 3) N and centre of pressure (n, 3) m, heel centres (n, 3) m, COM
    (n, 3) m on the points of a stride walked on `surface` (or, given `belt_speeds` (n,) m/s,
    on tied belts running at those speeds: a speed change), ground frame, from the model's
    functions."""
    n = stride.time.size
    belts = np.tile(contact_belt_velocities(model, structure, surface)[:, None], (1, n)) if belt_speeds is None \
        else -np.tile(np.asarray(belt_speeds, dtype=float)[None, :], (model.n_contacts, 1))
    q, qd = coordinate_series(model, stride)

    def per_point(mapped):
        """(3, n * nc) mapped output, one block of nc columns a point -> (3, n, nc)."""
        return np.asarray(mapped).reshape(3, n, model.n_contacts)

    force, point = (per_point(v) for v in model.contact_forces.map(n)(q, qd, belts))
    centres = per_point(model.contact_sphere_centres.map(n)(q))
    out = {"com": np.asarray(model.com_position.map(n)(q)).T}
    for side in SIDES:
        idx = list(structure.foot_contacts[side])
        f = force[:, :, idx]
        out[f"grf_{side}"] = f.sum(axis=2).T
        fy = np.maximum(f[1], 0.0)
        w = fy / np.maximum(fy.sum(axis=1, keepdims=True), 1e-9)
        out[f"cop_{side}"] = np.einsum("cnk,nk->nc", point[:, :, idx], w)
        out[f"heel_{side}"] = centres[:, :, structure.heel_contacts[side]].T
    return out


def stride_data(model, structure: GaitStructure, stride: Solution, outputs: dict,
                belt_velocity: float) -> StrideData:
    """The inputs of metrics.gait from a stride and its outputs."""
    angles = {}
    for joint in JOINT_ANGLES:
        for side in SIDES:
            name = f"{joint}_{side}"
            if name in model.coordinate_names:
                angles[name] = np.rad2deg(stride[value_path(model, name)])
    # the femur's angle to the vertical (ground frame): the root rotation plus hip flexion
    root = [c.name for c in model.spec.joints[0].coordinates if c.kind == "rotational"]
    if root:
        tilt = np.rad2deg(stride[value_path(model, root[0])])
        for side in SIDES:
            if f"hip_flexion_{side}" in angles:
                angles[f"thigh_{side}"] = tilt + angles[f"hip_flexion_{side}"]
    return StrideData(
        time=stride.time - stride.time[0],
        grf={s: outputs[f"grf_{s}"] for s in SIDES},
        heel={s: outputs[f"heel_{s}"] for s in SIDES},
        com=outputs["com"], angles_deg=angles,
        body_weight=model.weight, belt_velocity=belt_velocity,
    )


def metabolic_cost_of_transport(model, half: Solution, speed: float) -> float:
    """Gross metabolic cost of transport [J/(kg m)] of a half cycle walked at `speed` [m/s]
    relative to its surface: the muscles' metabolic energy (models/metabolics.py, trapezoids on
    the solution's points) plus the basal rate, per body mass and distance."""
    n = half.time.size
    q, qd = coordinate_series(model, half)
    a = stacked(half, [activation_path(m) for m in model.muscle_names])
    e = stacked(half, [control_path(m) for m in model.muscle_names])
    ft, dft = tendon_series(model, half)
    rate = np.asarray(model.metabolic_rates.map(n)(e, a, ft, dft, q, qd)).sum(axis=0) + basal_rate(model.total_mass)
    return float(np.trapezoid(rate, half.time) / (model.total_mass * speed * half.duration))


def passive_power(model, settings: GaitSettings, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Power (W) of the model's coordinate springs and, when settings enable them, the passive
    joint torques, at each column of q, qd (nq, n; rad or m, per s): the generalized forces times
    the coordinate speeds. Over a periodic stride their elastic parts do no work; what is left
    is their damping's dissipation."""
    qs, qds = ca.SX.sym("q", model.nq), ca.SX.sym("qd", model.nq)
    tau = model.spring_generalized_forces(qs, qds)
    if settings.passive_torques:
        tau += passive_generalized_forces_expr(model.coordinate_names, settings.passive_joints,
                                               settings.passive_damping, qs, qds)
    power = ca.Function("passive_power", [qs, qds], [ca.dot(tau, qds)])
    return np.asarray(power.map(q.shape[1])(q, qd)).ravel()


def stride_powers(model, settings: GaitSettings, structure: GaitStructure, stride: Solution,
                  surface: Surface) -> dict:
    """Power (W) on the points of a stride: `actuator`, of the muscles and the actuators (their
    generalized forces times the coordinate speeds), `contact`, of the contact forces in the
    frame of the belts (force times the contact point's velocity relative to its belt: what the
    contacts store and dissipate), and `passive`, of the springs and passive torques
    (passive_power)."""
    n = stride.time.size
    q, qd = coordinate_series(model, stride)
    a = stacked(stride, [activation_path(m) for m in model.muscle_names])
    u = stacked(stride, [control_path(c) for c in model.actuator_names])
    vb = np.tile(contact_belt_velocities(model, structure, surface)[:, None], (1, n))
    ft, _ = tendon_series(model, stride)
    tau = np.asarray(model.muscle_generalized_forces.map(n)(a, ft, q, qd)) \
        + np.asarray(model.actuator_generalized_forces.map(n)(u))
    force_x = np.asarray(model.contact_forces.map(n)(q, qd, vb)[0])[0].reshape(n, -1)
    contact = (np.asarray(model.contact_generalized_forces.map(n)(q, qd, vb)) * qd).sum(axis=0) \
        - (force_x * vb.T).sum(axis=1)
    return {"actuator": (tau * qd).sum(axis=0), "contact": contact,
            "passive": passive_power(model, settings, q, qd)}


def measure(model, settings: GaitSettings, half: Solution, surface: Surface) -> tuple[Solution, dict, dict]:
    """(full stride, its outputs, measures) of a half-cycle solution (of a full-stride one
    on split belts). Measures of metrics.gait and metrics.asymmetry, the actuators' work per
    stride and, on a grade, the lift m g v sin(grade) x stride time it is compared with."""
    structure = gait_structure(model)
    stride = half if half.meta.get("full_stride") else full_stride(half, model, structure)
    outputs = stride_outputs(model, structure, stride, surface)
    try:
        data = stride_data(model, structure, stride, outputs, surface.belt_velocity)
        measures = gait_measures(data, settings.grf_threshold)
        measures.update(side_measures(data, settings.grf_threshold, fast_side(surface)))
    except TreadgaitError as err:
        if half.success:
            raise
        # the last iterate of a failed solve need not be a gait: say why, keep the rest
        measures = {key: None for key in GAIT_MEASURES}
        measures["measures_error"] = str(err)
    lift = model.total_mass * -model.gravity[1] * surface.mean_speed * np.sin(np.deg2rad(surface.grade_deg))
    measures.update({
        "converged": bool(half.success), "status": half.status, "iterations": int(half.iterations),
        "solve_time_s": float(half.solve_time_s), "objective": float(half.objective),
        "belt_speed_mps": surface.speed if surface.kind == SurfaceKind.TREADMILL else 0.0,
        "right_belt_speed_mps": surface.side_speed("r") if surface.kind == SurfaceKind.TREADMILL else 0.0,
        "split_belts": surface.split, "grade_deg": surface.grade_deg,
        **{f"{name}_work_per_stride_j": float(np.trapezoid(power, stride.time))
           for name, power in stride_powers(model, settings, structure, stride, surface).items()},
        "lift_work_per_stride_j": float(lift * stride.duration),
        "walking_speed_mps": surface.mean_speed, "surface": surface.kind,
        "intervals": int(half.meta.get("intervals", settings.intervals)),
        "active_bounds": active_bounds(model, settings, half, half.meta.get("kind", "predictive") != "tracking"),
        "metabolic_cot_j_per_kg_m": metabolic_cost_of_transport(model, half, surface.mean_speed),
    })
    return stride, outputs, measures


class GaitPredictor:
    """Predictions of one model with one set of settings. Each problem (tracking or
    predictive, per kind of surface) is built once, with its compiled solver, and serves
    every speed: only the first solve of each pays the build."""

    def __init__(self, model, settings: GaitSettings):
        if model.switch_width != settings.conditional_switch_width:
            raise InputError(f"the model's conditional path points ramp over {model.switch_width!r}, the settings' "
                             f"conditional_switch_width is {settings.conditional_switch_width!r}: load the model "
                             "with the settings' width (settings.load_model())")
        self.model, self.settings = model, settings
        self.structure = gait_structure(model)
        self.options = solver_options(settings)
        self._problems: dict = {}
        self._reference = None

    @property
    def reference(self):
        """The reference coordinates (read once)."""
        if self._reference is None:
            self._reference = read_sto(self.settings.reference_file)
        return self._reference

    def problem(self, kind: ProblemKind, surface_kind: SurfaceKind, split: bool = False, graded: bool = False,
                intervals: int | None = None):
        """The built problem of a kind for a kind of surface (split: the split-belt one;
        graded: the one with the grade as a parameter, gait_problem), on the settings' mesh or
        on one of `intervals`."""
        intervals = self.settings.intervals if intervals is None else int(intervals)
        key = (ProblemKind(kind), SurfaceKind.parse(surface_kind), bool(split), bool(graded), intervals)
        if key not in self._problems:
            settings = self.settings if intervals == self.settings.intervals else \
                self.settings.with_overrides(intervals=intervals)
            if split:
                self._problems[key] = split_belt_problem(self.model, settings, graded)
            elif key[0] == ProblemKind.TRACKING:
                self._problems[key] = tracking_problem(self.model, settings, surface_kind, self.reference, graded)
            else:
                self._problems[key] = predictive_problem(self.model, settings, surface_kind, graded)
        return self._problems[key]

    def build_time_s(self) -> float:
        """s spent so far building this predictor's problems, their derivatives and solvers."""
        return sum(p.build_time_s for p in self._problems.values())

    def track(self, surface: Surface, progress=None, intervals: int | None = None) -> Solution:
        """The tracking solution, solved in the frame of settings.solve_frame at surface.speed
        (on the settings' mesh or one of `intervals`) and moved onto `surface`."""
        frame = replace(surface, kind=self.settings.solve_frame)
        start = reference_guess(self.model, self.reference, self.structure,
                                treadmill=frame.kind == SurfaceKind.TREADMILL)
        tracking = self.problem(ProblemKind.TRACKING, frame.kind, graded=bool(frame.grade_deg),
                                intervals=intervals).solve(
            frame, start, self.options, progress)
        return tracking if frame.kind == surface.kind else \
            to_surface(tracking, self.model, self.structure, surface)

    def predict(self, surface: Surface, guess: Solution | None = None, progress=None) -> GaitResult:
        """The prediction at surface.speed by the strategy of the settings (gait_strategy):
        settings.starts without a guess, settings.warm_starts with one. The tracking (when a
        start begins there) and every start are solved in the frame of
        settings.solve_frame; the chosen optimum is then moved into the requested frame and
        polished there with the exact Hessian (a change of frame keeps an optimum optimal, so
        this takes 0 iterations when it is one), so treadmill and overground reach one optimum.
        Cold starts (and their tracking) are solved on settings.coarse_mesh when there is one, and
        each is refined on the full mesh (gait_strategy.refine); the result then carries no
        tracking solution. progress(stage, IterationInfo); the measures carry every start's outcome. The speed is
        taken as it is: requests are checked against the limits once, by planning.GaitService.
        Split belts: _predict_split."""
        if surface.split:
            return self._predict_split(surface, guess, progress)

        def report(stage):
            return (lambda info: progress(stage, info)) if progress else None

        built = self.build_time_s()
        frame = replace(surface, kind=self.settings.solve_frame)
        starts = self.settings.starts if guess is None else self.settings.warm_starts
        # cold starts look on the coarse mesh; each of their optima is refined on this one
        coarse = self.settings.coarse_mesh if guess is None else None
        tracking = None
        origins = {"guess": guess}
        if any(origin(name) == "tracking" for name in starts):
            tracking = origins["tracking"] = self.track(frame, report(f"tracking ({frame.kind})"), coarse)
        if any(origin(name) in ("reference", "perturbed") for name in starts):
            # walking over the ground (belt velocity 0, as its empty meta says): to_surface
            # moves it into the frame of the solve
            origins["reference"] = reference_guess(self.model, self.reference, self.structure,
                                                   treadmill=False)
        graded = bool(surface.grade_deg)
        problem = self.problem(ProblemKind.PREDICTIVE, frame.kind, graded=graded)
        search = self.problem(ProblemKind.PREDICTIVE, frame.kind, graded=graded, intervals=coarse)
        outcomes, drawn = [], 0
        for name in starts:
            begin, seed = origins.get(origin(name)), None
            if origin(name) == "perturbed":
                seed, drawn = self.settings.seed + drawn, drawn + 1
                begin = perturbed(origins["reference"], self.model, self.structure,
                                  np.random.default_rng(seed), np.deg2rad(self.settings.perturbation_deg))
            begin = to_surface(begin, self.model, self.structure, frame)
            options, two_level = self.options, None
            if origin(name) == "guess":
                options = replace(options, finish_stall=self.settings.warm_stall)
                if search.transcription.warm_multipliers(begin) is None:
                    options = near_start(options, self.settings.polish_mu_init)
                elif name == "guess":
                    two_level = self._coarse_start(guess, frame, graded)
            if two_level is None:
                outcome = descend(search, frame, begin, name, options, report,
                                  self.settings.limited_memory_iterations, self.settings.polish_mu_init,
                                  self.settings.coarse_stall if coarse else None)
            else:
                coarse_problem, coarse_begin = two_level
                outcome = two_level_descend(search, coarse_problem, frame, begin, coarse_begin, name, options,
                                            report, self.settings.polish_mu_init)
            if coarse:
                refine(outcome, problem, frame, self.options, self.settings.refine_mu_init, report)
            outcome.seed = seed
            outcomes.append(outcome)
        if coarse:
            tracking = None   # solved on the coarse mesh: not a result of this one
        chosen = choose(outcomes)
        half = solved = chosen.solution
        if frame.kind != surface.kind:
            # polished where it is, at polish_mu_init: with its multipliers when it converged, else
            # without (near_start). IPOPT's warm-start barrier (1e-6) or its defaults moved the
            # optima of the default costs off first: 1.2 -> 1.3 m/s warm, 267 polishing iterations against 6
            moved = to_surface(half, self.model, self.structure, surface)
            if not half.success:
                moved.multipliers = {}
            polish = (barrier_from if half.success else near_start)(self.options, self.settings.polish_mu_init)
            polished, phase = self.problem(ProblemKind.PREDICTIVE, surface.kind, graded=graded), f"{surface.kind} frame"
            # a converged optimum, moved: the exact Hessian's Newton steps polish it where the
            # convexified descent cycled (1.8 m/s, compliant tendons: 600+ iterations); the
            # convexified polish remains should they fail
            exact = half.success and polish.exact_finish_tol > 0 and polished.transcription.nlp.convexified
            if exact:
                half = chosen.run_phase(phase, polished, surface, moved, replace(polish, exact_hessian=True), report)
            if not exact or not half.success:
                half = chosen.run_phase(phase, polished, surface, moved, polish, report)
        half.coarse = self._coarse_counterpart(chosen.coarse, solved, frame, surface, graded, report)
        stride, outputs, measures = measure(self.model, self.settings, half, surface)
        if half.coarse is not None:
            measures["coarse_counterpart"] = {"intervals": self.settings.warm_coarse_mesh,
                                              "objective": float(half.coarse.objective),
                                              "iterations": int(half.coarse.iterations)}
        result = GaitResult(surface, half, stride, outputs, measures,
                            None if tracking is None else to_surface(tracking, self.model,
                                                                     self.structure, surface))
        measures.update(self._evidence(result, outcomes, chosen, frame))
        measures["solve_frame"] = frame.kind
        measures["solver_build_s"] = self.build_time_s() - built
        measures["evaluation"] = problem.transcription.nlp.evaluation   # compiled C or the VM, and why
        if tracking is not None:
            measures["tracking_converged"] = bool(tracking.success)
            measures["tracking_iterations"] = int(tracking.iterations)
            measures["tracking_solve_time_s"] = float(tracking.solve_time_s)
        return result

    def _coarse_start(self, guess: Solution, frame: Surface, graded: bool):
        """(coarse problem, coarse start on `frame`) of a two-level warm start from `guess`
        (gait_strategy.two_level_descend; the caller has checked that the guess's own
        multipliers fit): when settings.warm_coarse_intervals is on and the guess carries its
        coarse counterpart with multipliers that fit; else None."""
        mesh = self.settings.warm_coarse_mesh
        if mesh is None or guess.coarse is None:
            return None
        coarse = self.problem(ProblemKind.PREDICTIVE, frame.kind, graded=graded, intervals=mesh)
        start = to_surface(guess.coarse, self.model, self.structure, frame)
        return None if coarse.transcription.warm_multipliers(start) is None else (coarse, start)

    def _coarse_counterpart(self, found: Solution | None, solved: Solution, frame: Surface, surface: Surface,
                            graded: bool, report) -> Solution | None:
        """The result's optimum on settings.warm_coarse_intervals (None when off or when
        `solved` did not converge), moved onto `surface`, for the two-level warm starts it will
        seed: the coarse optimum of its own two-level descent (`found`), else `solved` (the
        chosen optimum, in `frame`) solved again on that mesh from where it is
        (gait_strategy.near_start; 17 IPOPT iterations at 1.2 m/s, 10 intervals)."""
        mesh = self.settings.warm_coarse_mesh
        if mesh is None or not solved.success:
            return None
        if found is None or not found.success:
            problem = self.problem(ProblemKind.PREDICTIVE, frame.kind, graded=graded, intervals=mesh)
            found = problem.solve(frame, solved, near_start(self.options, self.settings.polish_mu_init),
                                  report(f"coarse counterpart ({mesh} intervals)"))
            if not found.success:
                return None
        return found if frame.kind == surface.kind else to_surface(found, self.model, self.structure, surface)

    def _predict_split(self, surface: Surface, guess: Solution | None, progress) -> GaitResult:
        """Split belts: the full-stride problem solved from a split-belt guess as it is, else
        by continuation from the full stride of the tied prediction at the belts' mean speed
        (from `guess`, when given): settings.split_steps solves, the belts' speeds moved apart
        in equal steps to the requested ones, each descent (settings.split_start) from the
        last. At 50 intervals, 0.5 / 1.0 m/s (2026-12-18): in one step 0.0091 (stance slow / fast
        8.7: the fast foot barely lands), in two 0.0039 (stance ratio 1.47)."""
        built = self.build_time_s()
        tied, mean = None, surface.mean_speed
        if guess is not None and guess.meta.get("split_belts"):
            start, name, steps = guess, "guess", [surface]
        else:
            tied = self.predict(Surface(SurfaceKind.TREADMILL, mean, grade_deg=surface.grade_deg), guess, progress)
            start, name = tied.stride, self.settings.split_start
            n = self.settings.split_steps
            steps = [replace(surface, speed=mean + (surface.speed - mean) * k / n,
                             right_speed=mean + (surface.right_speed - mean) * k / n) for k in range(1, n + 1)]
        problem = self.problem(ProblemKind.PREDICTIVE, SurfaceKind.TREADMILL, split=True,
                               graded=bool(surface.grade_deg))
        # the tied stride is an optimum of the split problem at equal belts: a small barrier and
        # no push off the bounds keep the descent near it (IPOPT's defaults left it for another
        # gait); a stalled convexified descent hands over to the exact finish, as a warm start's does
        options = replace(near_start(self.options, self.settings.polish_mu_init), finish_stall=self.settings.warm_stall)
        phases, seconds = [], 0.0
        for k, step in enumerate(steps):
            start = start.interpolate(start.time)
            start.meta.update({"surface": step.kind, "speed_mps": step.speed,
                               "belt_velocity_mps": step.belt_velocity, "full_stride": True})
            outcome = descend(problem, step, start, name, options,
                              lambda stage, k=k: (lambda info: progress(f"{stage}, split step {k + 1} of "
                                                                        f"{len(steps)}", info)) if progress else None,
                              self.settings.limited_memory_iterations, self.settings.polish_mu_init)
            phases += outcome.phases
            seconds += outcome.solution.solve_time_s
            start = outcome.solution
        # the result accounts for every step's phases
        outcome.phases, outcome.solution.iterations = phases, sum(p[2] for p in phases)
        outcome.solution.solve_time_s = seconds
        stride, outputs, measures = measure(self.model, self.settings, outcome.solution, surface)
        result = GaitResult(surface, outcome.solution, stride, outputs, measures)
        measures.update(self._evidence(result, [outcome], outcome, surface))
        measures["solve_frame"] = surface.kind
        measures["solver_build_s"] = self.build_time_s() - built
        measures["evaluation"] = problem.transcription.nlp.evaluation
        if tied is not None:
            measures["tied_start"] = {k: tied.measures[k] for k in ("objective", "iterations", "converged")}
        return result

    def _evidence(self, result: GaitResult, outcomes, chosen, frame: Surface) -> dict:
        """How hard the strategy looked: every start, the chosen one, how many converged, the
        spread of the converged optima (objective range, largest joint-angle RMSE to the chosen
        one over the gait cycle, deg; the other starts measured in the frame they were solved in)."""
        done = converged(outcomes)
        rmse = 0.0
        for o in done:
            if o is not chosen:
                other = GaitResult(frame, o.solution,
                                   *measure(self.model, self.settings, o.solution, frame))
                d = curve_rmse(self.model, other, result)
                rmse = max(rmse, *(d[name] for name in ANGLES))
        objectives = [o.solution.objective for o in done]
        return {"starts": [o.summary() for o in outcomes], "chosen_start": chosen.start,
                "chosen_index": next(i for i, o in enumerate(outcomes) if o is chosen),
                "starts_tried": len(outcomes), "starts_converged": len(done),
                "objective_range": [min(objectives), max(objectives)] if objectives else None,
                "max_joint_rmse_to_chosen_deg": float(rmse)}
