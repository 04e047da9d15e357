"""Compare a Model with OpenSim at random states (used by `treadgait model-check` and tests).

Errors per quantity: max_abs = max |ours - OpenSim|; max_rel = max |ours - OpenSim| /
max(|OpenSim|, 1e-3 * max |OpenSim| over the batch) elementwise, so that entries near zero
(e.g. a muscle that does not cross a joint) do not dominate.  Muscle quantities are also
reported apart for (state, muscle) pairs near / away from conditional-point switches
(nearer than paths.FAR_WIDTHS ramp widths).  `contact_force_moving_belt` compares our force
with a belt moving at v_b to OpenSim's fixed-ground force at sphere velocities shifted by
-v_b along x (Galilean invariance). `metabolic_rate` is also reported away from both the
switches and the kinks of OpenSim's piecewise-linear maintenance-heat curve (nearer than
CORNER_WIDTH in normalized fiber length), where ours has smooth corners.
Compliant tendons: both sides get the same random normalized tendon forces ft and rates dft
[1/s] (settings' tendon_force_range, tendon_force_rate_range), so muscle_force is the tendon
force max_isometric_force x ft [N], metabolic_rate uses the fibers at that force, and
tendon_equilibrium_residual [max isometric forces] compares the fiber-tendon equilibrium, one
column a compliant muscle (`compliant_muscles` in the report).
"""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import yaml

from treadgait_ros.errors import InputError
from treadgait_ros.models.model import Model
from treadgait_ros.models.paths import FAR_WIDTHS
from treadgait_ros.oracle.runner import REPO, run_opensim

SETTINGS_FILE = REPO / "config" / "model_check.yaml"
QUANTITIES = ("generalized_forces", "spring_generalized_forces", "muscle_tendon_length", "muscle_tendon_velocity",
              "moment_arm", "muscle_force", "activation_rate", "metabolic_rate", "contact_force",
              "contact_torque", "com_position", "com_velocity")
MUSCLE_QUANTITIES = ("muscle_tendon_length", "muscle_tendon_velocity", "moment_arm",
                     "muscle_force", "metabolic_rate")
TENDON_QUANTITIES = ("tendon_equilibrium_residual",)   # compliant muscles only
REL_FLOOR = 1e-3
METABOLIC_CORNERS = (0.5, 1.0, 1.5)   # normalized fiber lengths of the maintenance heat's kinks
CORNER_WIDTH = 0.03


def load_settings(path: str | Path = SETTINGS_FILE) -> dict:
    """The `model_check` parameters of config/model_check.yaml."""
    data = yaml.safe_load(Path(path).read_text())
    return data["model_check"]["ros__parameters"]


def _translation_axis(model: Model, q: np.ndarray, axis: int) -> int | None:
    """Index of a coordinate that translates every contact sphere along ground `axis`."""
    if not model.n_contacts:
        return None
    centres = model.contact_sphere_centres(model.mb.q)
    jac = ca.Function("j", [model.mb.q], [ca.jacobian(ca.vec(centres), model.mb.q)])(q)
    jac = np.array(jac).reshape(3, model.n_contacts, model.nq, order="F")
    unit = np.zeros((3, 1))
    unit[axis] = 1.0
    for k in range(model.nq):
        if np.allclose(jac[:, :, k], unit, atol=1e-12):
            return k
    return None


def sample_states(model: Model, n: int, seed: int, settings: dict) -> dict[str, np.ndarray]:
    """n random states: q, qd, qdd (n, nq), a, e, normalized tendon forces ft and their rates
    dft [1/s] (n, n_muscles; used for the compliant muscles only), belt_velocity (n,)."""
    if n < 1:
        raise InputError(f"number of states must be at least 1, got {n}")
    rng = np.random.default_rng(seed)
    ranges = settings.get("coordinate_ranges", {})
    lo, hi, vmax, amax = (np.zeros(model.nq) for _ in range(4))
    for k, c in enumerate(model.spec.coordinates):
        lo[k], hi[k] = ranges.get(c.name, c.range)
        rot = c.kind == "rotational"
        vmax[k] = settings["max_rotational_speed" if rot else "max_translational_speed"]
        amax[k] = settings["max_rotational_acceleration" if rot
                           else "max_translational_acceleration"]
    q = rng.uniform(lo, hi, (n, model.nq))
    qd = rng.uniform(-vmax, vmax, (n, model.nq))
    qdd = rng.uniform(-amax, amax, (n, model.nq))
    a = rng.uniform(*settings["activation_range"], (n, model.n_muscles))
    e = rng.uniform(*settings["activation_range"], (n, model.n_muscles))
    vb = rng.uniform(*settings["belt_velocity_range"], n)
    vertical = _translation_axis(model, q[0], 1)
    if vertical is not None:  # put the lowest sphere at a random indentation
        radii = np.array([sp.radius for sp in model.contact_spheres])
        for i in range(n):
            heights = np.array(model.contact_sphere_centres(q[i]))[1] - radii
            target = rng.uniform(*settings["indentation_range"])
            q[i, vertical] -= heights.min() + target
    # drawn last, so that the other samples do not depend on them
    ft = rng.uniform(*settings["tendon_force_range"], (n, model.n_muscles))
    dft = rng.uniform(*settings["tendon_force_rate_range"], (n, model.n_muscles))
    return {"q": q, "qd": qd, "qdd": qdd, "a": a, "e": e, "ft": ft, "dft": dft, "belt_velocity": vb}


def evaluate(model: Model, s: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Our values of QUANTITIES (worker layout), the moving-belt contact force, the compliant
    muscles' tendon_equilibrium_residual (n, n_compliant) and every muscle's normalized fiber
    length (n, n_muscles; at ft for the compliant ones)."""
    n = len(s["q"])
    q, qd, qdd, a, e, vb = (s[k].T for k in ("q", "qd", "qdd", "a", "e", "belt_velocity"))
    cols = list(model.compliant)
    ft, dft = (s[k][:, cols].T if k in s else np.zeros((model.n_compliant, n)) for k in ("ft", "dft"))
    lm_norm = np.array(model.normalized_fiber_lengths.map(n)(q)).T
    lm_norm[:, cols] = np.array(model.compliant_fibers.map(n)(ft, dft, q, qd)[0]).T
    out = {"generalized_forces": np.array(model.generalized_forces.map(n)(q, qd, qdd)).T,
           "spring_generalized_forces": np.array(model.spring_generalized_forces.map(n)(q, qd)).T,
           "muscle_tendon_length": np.array(model.muscle_tendon_lengths.map(n)(q)).T,
           "muscle_tendon_velocity": np.array(model.muscle_tendon_velocities.map(n)(q, qd)).T,
           "muscle_force": np.array(model.muscle_forces.map(n)(a, ft, q, qd)).T,
           "activation_rate": np.array(model.activation_rate.map(n)(e, a)).T,
           "metabolic_rate": np.array(model.metabolic_rates.map(n)(e, a, ft, dft, q, qd)).T,
           "tendon_equilibrium_residual": np.array(model.tendon_equilibrium.map(n)(a, ft, dft, q, qd)).T,
           "normalized_fiber_length": lm_norm,
           "com_position": np.array(model.com_position.map(n)(q)).T,
           "com_velocity": np.array(model.com_velocity.map(n)(q, qd)).T}
    out["moment_arm"] = np.stack([np.array(model.moment_arms(s["q"][k])) for k in range(n)]) \
        if model.n_muscles else np.zeros((n, 0, model.nq))
    forces, torques, moving = (np.zeros((n, model.n_contacts, 3)) for _ in range(3))
    frames = [model.body_names.index(sp.frame) for sp in model.contact_spheres]
    for k in range(n if model.n_contacts else 0):
        f, p = (np.array(x) for x in model.contact_forces(s["q"][k], s["qd"][k], 0.0))
        o = np.array(model.body_origins(s["q"][k]))[:, frames]
        forces[k] = f.T
        torques[k] = np.cross((p - o).T, f.T)
        moving[k] = np.array(model.contact_forces(s["q"][k], s["qd"][k], vb[k])[0]).T
    out.update(contact_force=forces, contact_torque=torques, contact_force_moving_belt=moving)
    return out


def _errors(ours: np.ndarray, ref: np.ndarray, mask: np.ndarray | None = None) -> dict:
    diff = np.abs(ours - ref)
    scale = np.abs(ref).max() if ref.size else 0.0
    rel = diff / np.maximum(np.abs(ref), REL_FLOOR * scale) if scale > 0 else diff
    if mask is not None:
        diff, rel = diff[mask], rel[mask]
    if diff.size == 0:
        return {"max_abs": 0.0, "max_rel": 0.0, "count": 0}
    return {"max_abs": float(diff.max()), "max_rel": float(np.nan_to_num(rel).max()),
            "count": int(diff.size)}


def near_switch_mask(model: Model, q: np.ndarray) -> np.ndarray:
    """(n, n_muscles) True where a muscle is within FAR_WIDTHS ramp widths of a switch."""
    near = np.zeros((len(q), model.n_muscles), bool)
    for muscle, coord, value, width in model.conditional_switches():
        j, k = model.muscle_names.index(muscle), model.coordinate_names.index(coord)
        near[:, j] |= np.abs(q[:, k] - value) < FAR_WIDTHS * width
    return near


def compare(model: Model, model_path: str | Path, n: int, seed: int,
            settings: dict | None = None) -> dict:
    """{"states": n, "compliant_muscles": [names], "quantities": {name: {"max_abs", "max_rel",
    "count"}}} against OpenSim."""
    settings = settings or load_settings()
    s = sample_states(model, n, seed, settings)
    ours = evaluate(model, s)
    x_axis = _translation_axis(model, s["q"][0], 0)
    shifted = None
    if x_axis is not None:
        shifted = s["qd"].copy()
        shifted[:, x_axis] -= s["belt_velocity"]
    quantities = QUANTITIES + (("tendon_equilibrium",) if model.n_compliant else ())
    ref = run_opensim(model_path, model.coordinate_names, model.muscle_names,
                      model.contact_names, quantities, s["q"], s["qd"], s["qdd"], s["a"],
                      s["e"], contact_qd=shifted, edits=model.edits.as_dict(), ft=s["ft"], dft=s["dft"])
    cols = list(model.compliant)
    for name in TENDON_QUANTITIES:
        ref[name] = ref[name][:, cols] if model.n_compliant else np.zeros((n, 0))
    report = {name: _errors(ours[name], ref[name]) for name in QUANTITIES + TENDON_QUANTITIES}
    report["total_mass"] = _errors(np.array([model.total_mass]), np.array([ref["total_mass"]]))
    if shifted is not None:
        report["contact_force_moving_belt"] = _errors(ours["contact_force_moving_belt"],
                                                      ref["contact_force_shifted"])
    near = near_switch_mask(model, s["q"])
    for name in MUSCLE_QUANTITIES:
        mask = near if name != "moment_arm" else np.repeat(near[:, :, None], model.nq, axis=2)
        report[f"{name}_near_switch"] = _errors(ours[name], ref[name], mask)
        report[f"{name}_far_from_switch"] = _errors(ours[name], ref[name], ~mask)
    for name in TENDON_QUANTITIES:
        report[f"{name}_near_switch"] = _errors(ours[name], ref[name], near[:, cols])
        report[f"{name}_far_from_switch"] = _errors(ours[name], ref[name], ~near[:, cols])
    # our maintenance heat's fiber-length dependence has smooth corners where OpenSim's is
    # piecewise linear
    lm_norm = ours["normalized_fiber_length"]
    corner = np.min(np.abs(lm_norm[..., None] - np.array(METABOLIC_CORNERS)), axis=-1) < CORNER_WIDTH
    report["metabolic_rate_far_from_switch_and_corner"] = _errors(
        ours["metabolic_rate"], ref["metabolic_rate"], ~near & ~corner)
    return {"states": n, "compliant_muscles": list(model.compliant_names), "quantities": report}
