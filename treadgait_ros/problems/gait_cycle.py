"""Gait trajectories as data: guesses from reference files, changes of frame, full strides.

Frames: OpenSim ground (x forward, y up). The forward coordinate (pelvis_tx) is the only one
a change of frame touches.
"""
from __future__ import annotations

import numpy as np

from treadgait_ros.collocation import Solution
from treadgait_ros.collocation.solution import der_name
from treadgait_ros.errors import InputError
from treadgait_ros.io.sto import StoTable
from treadgait_ros.problems.gait_structure import GaitStructure
from treadgait_ros.models.muscle import MAX_NORM_TENDON_FORCE
from treadgait_ros.models.naming import (activation_path, control_path, coordinate_kinds, speed_path,
                                         tendon_force_path, tendon_force_rate_path, value_path)


def reference_coordinates(model, reference: StoTable, structure: GaitStructure, *,
                          treadmill: bool) -> dict[str, np.ndarray]:
    """Every coordinate of the model in the reference motion [rad or m], by name: the forward
    translation zeroed on a treadmill, starting at 0 overground. InputError naming the columns
    the reference lacks."""
    missing = [value_path(model, n) for n in model.coordinate_names if value_path(model, n) not in reference.columns]
    if missing:
        toes = any("mtp" in path for path in missing)   # the bundled toes model's joints
        raise InputError(f"the reference motion lacks the column(s) {', '.join(map(repr, missing))} of the "
                         f"model's coordinates: set reference_file to a motion of this model"
                         + (" (the toes model's: moco2d_toes/referenceCoordinates.sto)" if toes else ""))
    kinds, out = coordinate_kinds(model), {}
    for name in model.coordinate_names:
        values = np.asarray(reference.columns[value_path(model, name)], dtype=float)
        if reference.in_degrees and kinds[name] == "rotational":
            values = np.deg2rad(values)
        if name == structure.forward_coordinate:
            values = np.zeros_like(values) if treadmill else values - values[0]
        out[name] = values
    return out


def reference_guess(model, reference: StoTable, structure: GaitStructure, *, treadmill: bool,
                    activation: float = 0.1) -> Solution:
    """The reference coordinates as a Solution: speeds by differentiation, constant
    activations and excitations, no lumbar torque; forward translation zeroed on a treadmill."""
    time = reference.time - reference.time[0]
    states, controls = {}, {}
    for name, values in reference_coordinates(model, reference, structure, treadmill=treadmill).items():
        states[value_path(model, name)] = values
        states[speed_path(model, name)] = np.gradient(values, time)
    for m in model.muscle_names:
        states[activation_path(m)] = np.full(time.size, activation)
        controls[control_path(m)] = np.full(time.size, activation)
    for n in model.actuator_names:
        controls[control_path(n)] = np.zeros(time.size)
    return with_tendon_forces(Solution(time=time, states=states, controls=controls), model)


def with_tendon_forces(solution: Solution, model) -> Solution:
    """The solution with a normalized tendon force state (and its rate control, 1/s) for each
    compliant muscle it lacks (a rigid-tendon solution, the reference): the rigid tendon's
    normalized force at its activations and coordinates, within [0.001, 5]; itself when none
    is missing."""
    missing = [i for i, m in zip(model.compliant, model.compliant_names)
               if tendon_force_path(m) not in solution.states]
    if not missing:
        return solution
    out = solution.interpolate(solution.time)
    n = solution.time.size
    q = np.array([solution[value_path(model, c)] for c in model.coordinate_names])
    qd = np.array([solution[speed_path(model, c)] for c in model.coordinate_names])
    a = np.array([solution[activation_path(m)] for m in model.muscle_names])
    ft = np.clip(np.asarray(model.rigid_normalized_tendon_forces.map(n)(a, q, qd)), 1e-3, MAX_NORM_TENDON_FORCE)
    for j, (i, name) in enumerate(zip(model.compliant, model.compliant_names)):
        if i in missing:
            out.states[tendon_force_path(name)] = ft[j]
            out.controls[tendon_force_rate_path(name)] = np.gradient(ft[j], solution.time) if n > 1 else np.zeros(n)
    return out


def perturbed(guess: Solution, model, structure: GaitStructure, rng: np.random.Generator,
              amplitude: float) -> Solution:
    """The guess with each rotational coordinate (rad) offset by c + a sin(2 pi t / T) +
    b cos(2 pi t / T), T its duration, c, a, b drawn from N(0, amplitude^2 / 3) (so each
    offset's rms is about `amplitude`, rad), and its speed by that offset's derivative."""
    out = guess.interpolate(guess.time)
    out.multipliers = {}
    t = guess.time - guess.time[0]
    w = 2.0 * np.pi / guess.duration
    kinds = coordinate_kinds(model)
    for name in model.coordinate_names:
        if kinds[name] != "rotational" or name == structure.forward_coordinate:
            continue
        c, a, b = rng.normal(0.0, amplitude / np.sqrt(3.0), 3)
        out.states[value_path(model, name)] = guess[value_path(model, name)] + c + a * np.sin(w * t) + b * np.cos(w * t)
        out.states[speed_path(model, name)] = guess[speed_path(model, name)] + w * (a * np.cos(w * t) - b * np.sin(w * t))
    return out


def change_frame(solution: Solution, model, structure: GaitStructure, velocity: float) -> Solution:
    """The same motion seen from a frame moving at -velocity along x (m/s): forward value
    gains velocity * t, its speed gains velocity, its acceleration is unchanged. Overground ->
    belt frame of a treadmill at belt velocity vb: velocity = vb."""
    out = solution.interpolate(solution.time)
    value = value_path(model, structure.forward_coordinate)
    speed = speed_path(model, structure.forward_coordinate)
    out.states[value] = solution.states[value] + velocity * (solution.time - solution.time[0])
    out.states[speed] = solution.states[speed] + velocity
    return out


def time_scaled(solution: Solution, model, factor: float) -> Solution:
    """The same path walked in `factor` times the time (factor < 1: faster): every series at
    time t moves to factor * t, coordinate speeds divide by factor, each implicit derivative by
    factor times its state's scale. Positions, and so foot placement and step length, are kept:
    the guess of a neighbouring speed v1 from a gait at v0 is time_scaled(gait, model, v0 / v1)
    (overground: average speed v1; on a belt: the stance foot moves with the belt at v1)."""
    out = solution.interpolate(solution.time)
    out.time = solution.time[0] + factor * (solution.time - solution.time[0])
    speeds = {speed_path(model, c) for c in model.coordinate_names}
    accelerations = {der_name(s) for s in speeds}
    for name in speeds & set(out.states):
        out.states[name] = solution.states[name] / factor
    for name in {tendon_force_rate_path(m) for m in model.compliant_names} & set(out.controls):
        out.controls[name] = solution.controls[name] / factor
    for name, values in solution.derivatives.items():
        out.derivatives[name] = values / factor ** (2 if name in accelerations else 1)
    return out


def mirrored_name(model, structure: GaitStructure, name: str) -> str:
    """The series name of the contralateral side of a state, control or implicit derivative
    (itself when central)."""
    before, after = der_name("|").split("|")
    if name.startswith(before) and name.endswith(after):   # an implicit derivative
        return der_name(mirrored_name(model, structure, name[len(before):-len(after)]))
    for path in (value_path, speed_path):
        for coord in model.coordinate_names:
            if name == path(model, coord):
                return path(model, structure.mirror(coord))
    for muscle in model.muscle_names:
        if name == activation_path(muscle):
            return activation_path(structure.mirror(muscle))
        if name == control_path(muscle):
            return control_path(structure.mirror(muscle))
        for path in (tendon_force_path, tendon_force_rate_path):
            if name == path(muscle):
                return path(structure.mirror(muscle))
    return name


def chain_steps(model, structure: GaitStructure, halves: list[Solution]) -> Solution:
    """Half cycles one after the other, each step mirrored from the one before (the first as
    it is, the second with left and right swapped, ...) and the forward translation continued
    (states, controls and the implicit derivatives). Time runs over all of them (s, from the
    first's start); the joins are not repeated. The meta and facts are the first half's."""
    forward = value_path(model, structure.forward_coordinate)
    first = halves[0]
    times, groups = [first.time - first.time[0]], {"states": [], "controls": [], "derivatives": []}
    # each name's contralateral series, looked up once (not per step)
    mirror = {kind: {name: mirrored_name(model, structure, name) for name in getattr(first, kind)} for kind in groups}
    for k, half in enumerate(halves):
        for kind in groups:
            group = getattr(half, kind)
            series = {name: np.asarray(group.get(other, group[name]) if k % 2 else group[name])
                      for name, other in mirror[kind].items()}
            groups[kind].append(series)
        if k:
            times.append(times[-1][-1] + (half.time[1:] - half.time[0]))
    out = {}
    for kind, parts in groups.items():
        merged = {}
        for name in parts[0]:
            pieces = [parts[0][name]]
            for part in parts[1:]:
                values = part[name]
                # the forward translation continues from where the last step ended
                offset = pieces[-1][-1] - values[0] if name == forward else 0.0
                pieces.append(values[1:] + offset)
            merged[name] = np.concatenate(pieces)
        out[kind] = merged
    return Solution(
        time=np.concatenate(times), states=out["states"], controls=out["controls"],
        derivatives=out["derivatives"], parameters=dict(first.parameters), objective=first.objective,
        costs=dict(first.costs), iterations=first.iterations, status=first.status,
        success=first.success, solve_time_s=first.solve_time_s, meta=dict(first.meta),
    )


def full_stride(solution: Solution, model, structure: GaitStructure) -> Solution:
    """Two half cycles: the second is the first with left and right swapped and the forward
    translation continued (chain_steps). Time runs over the whole stride (s); the midpoint is
    not repeated."""
    stride = chain_steps(model, structure, [solution, solution])
    stride.meta["full_stride"] = True
    return stride
