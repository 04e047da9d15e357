"""class Model: a planar OpenSim model as CasADi functions (API in models/__init__.py)."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from treadgait_ros.errors import InputError
from treadgait_ros.models import contact, metabolics, muscle, paths
from treadgait_ros.models.edits import ModelEdits
from treadgait_ros.models.multibody import Multibody
from treadgait_ros.models.osim_reader import read_osim
from treadgait_ros.models.spec import GROUND, ModelSpec

# Common-subexpression elimination: about 25 % fewer SX instructions for the residual.
FUNCTION_OPTIONS = {"cse": True}
# The Moco 2D walking model bundled with the package (Apache-2.0, see its NOTICE).
GAIT_MODEL = Path(__file__).resolve().parents[1] / "data" / "moco2d" / "2D_gait.osim"
# The same with toes: pin mtp joints with springs, a toe sphere per foot (scripts/make_toes_model.py).
TOES_MODEL = GAIT_MODEL.parents[1] / "moco2d_toes" / "2D_gait_toes.osim"


def load_model(path: str | Path, edits: ModelEdits | None = None,
               switch_width: float = paths.SWITCH_WIDTH) -> Model:
    """Read an .osim file, apply `edits`, and build its CasADi functions, conditional path
    points ramped over switch_width [rad or m] (models/paths.py)."""
    spec = read_osim(path)
    return Model(edits.apply(spec) if edits is not None else spec, edits or ModelEdits(), switch_width)


class Model:
    """CasADi functions of one planar model (SX inside; call on numbers, SX or MX)."""

    def __init__(self, spec: ModelSpec, edits: ModelEdits | None = None,
                 switch_width: float = paths.SWITCH_WIDTH):
        if not (np.isfinite(switch_width) and switch_width > 0):
            raise InputError(f"conditional_switch_width must be positive, got {switch_width!r}")
        self.spec = spec
        self.edits = edits or ModelEdits()
        self.switch_width = float(switch_width)   # rad or m: ramp of every conditional path point
        self.name = spec.name
        self.mb = mb = Multibody(spec)
        self.coordinate_names = list(mb.coordinate_names)
        self.body_names = [b.name for b in spec.bodies]
        self.muscles = spec.muscles
        self.muscle_names = [m.name for m in spec.muscles]
        self.actuator_names = [a.name for a in spec.actuators]
        self.contact_names = [c.name for c in spec.contacts]
        self.nq, self.n_muscles = mb.nq, len(self.muscle_names)
        self.n_actuators, self.n_contacts = len(self.actuator_names), len(self.contact_names)
        self.total_mass = mb.total_mass
        self.gravity = mb.gravity.copy()
        self.weight = self.total_mass * -self.gravity[1]   # N, the body weight (gravity along -y)
        self.actuator_optimal_force = np.array([a.optimal_force for a in spec.actuators])
        self.actuator_control_bounds = (np.array([a.min_control for a in spec.actuators]),
                                        np.array([a.max_control for a in spec.actuators]))
        self.muscle_control_bounds = (np.array([m.min_control for m in spec.muscles]),
                                      np.array([m.max_control for m in spec.muscles]))
        # muscles with a compliant tendon (ignore_tendon_compliance false), in model order: each
        # has a normalized tendon force state (models/muscle.py)
        self.compliant = tuple(i for i, m in enumerate(spec.muscles) if not m.ignore_tendon_compliance)
        self.compliant_names = [self.muscle_names[i] for i in self.compliant]
        self.n_compliant = len(self.compliant)
        self._build()

    # --- lookups ---------------------------------------------------------------------
    def _coordinate(self, name: str):
        for c in self.spec.coordinates:
            if c.name == name:
                return c
        raise InputError(f"unknown coordinate {name!r} in model '{self.name}' "
                         f"(coordinates: {', '.join(self.coordinate_names)})")

    def coordinate_range(self, name: str) -> tuple[float, float]:
        """(lo, hi) of a coordinate [rad or m], as in the .osim file."""
        return self._coordinate(name).range

    def coordinate_default(self, name: str) -> float:
        """Default value of a coordinate [rad or m]."""
        return self._coordinate(name).default_value

    def _check_body(self, body: str, ground: bool = True) -> None:
        """InputError unless `body` is one of the model's bodies (or ground, when `ground`)."""
        if not (ground and body == GROUND) and body not in self.body_names:
            raise InputError(f"unknown body {body!r} in model '{self.name}' "
                             f"(bodies: {', '.join(self.body_names)})")

    # --- functions -------------------------------------------------------------------
    def point_position(self, body: str, point_in_body) -> ca.Function:
        """Function q -> ground position (3,) [m] of a point fixed in `body`."""
        self._check_body(body)
        p = self.mb.point_expr(body, point_in_body)
        return ca.Function("point_position", [self.mb.q], [p], ["q"], ["position"])

    def point_velocity(self, body: str, point_in_body) -> ca.Function:
        """Function (q, qd) -> ground velocity (3,) [m/s] of a point fixed in `body`."""
        self._check_body(body)
        v = self.mb.velocity_expr(self.mb.point_expr(body, point_in_body))
        return ca.Function("point_velocity", [self.mb.q, self.mb.qd], [v], ["q", "qd"],
                           ["velocity"])

    def body_com_acceleration(self, body: str) -> ca.Function:
        """Function (q, qd, qdd) -> ground acceleration (3,) [m/s^2] of a body's centre of mass."""
        self._check_body(body, ground=False)   # ground has no centre of mass
        acc = self.mb.acceleration_expr(self.mb.com_expr(body))
        return ca.Function("body_com_acceleration", [self.mb.q, self.mb.qd, self.mb.qdd], [acc],
                           ["q", "qd", "qdd"], ["acceleration"])

    def _build(self) -> None:
        mb, spec = self.mb, self.spec
        q, qd, qdd = mb.q, mb.qd, mb.qdd
        a = ca.SX.sym("a", self.n_muscles)
        e = ca.SX.sym("e", self.n_muscles)
        u = ca.SX.sym("u", self.n_actuators)
        vb = ca.SX.sym("belt_velocity", self.n_contacts)   # one per contact: split belts

        def fn(name, inputs, outputs, names_in, names_out):
            return ca.Function(name, inputs, outputs, names_in, names_out, FUNCTION_OPTIONS)

        tau = mb.inverse_dynamics_expr()
        self.generalized_forces = fn("generalized_forces", [q, qd, qdd], [tau],
                                     ["q", "qd", "qdd"], ["tau"])
        com = mb.system_com_expr()
        self.com_position = fn("com_position", [q], [com], ["q"], ["com"])
        self.com_velocity = fn("com_velocity", [q, qd], [mb.velocity_expr(com)], ["q", "qd"],
                               ["com_velocity"])
        self.body_poses = fn("body_poses", [q], [mb.body_pose_expr()], ["q"], ["poses"])
        self.body_origins = fn("body_origins", [q], [ca.horzcat(*[
            mb.poses[b].origin for b in self.body_names])], ["q"], ["origins"])
        self.kinetic_energy = fn("kinetic_energy", [q, qd], [mb.kinetic_energy_expr()],
                                 ["q", "qd"], ["energy"])
        self.potential_energy = fn("potential_energy", [q], [mb.potential_energy_expr()],
                                   ["q"], ["energy"])

        # Muscles.
        self.path_widths = [paths.switch_widths(mb, m.path, self.switch_width) for m in spec.muscles]
        pairs = [paths.smoothed_path_expr(mb, m.path, w)
                 for m, w in zip(spec.muscles, self.path_widths)]
        lengths = ca.vertcat(*[pair[0] for pair in pairs]) if pairs else ca.SX(0, 1)
        arms = ca.vertcat(*[pair[1] for pair in pairs]) if pairs else ca.SX(0, self.nq)
        speeds = -ca.mtimes(arms, qd)
        forces = ca.vertcat(*[muscle.tendon_force_expr(m, a[i], lengths[i], speeds[i])
                              for i, m in enumerate(spec.muscles)]) if spec.muscles else ca.SX(0, 1)
        rates = ca.vertcat(*[muscle.activation_rate_expr(m, e[i], a[i])
                             for i, m in enumerate(spec.muscles)]) if spec.muscles else ca.SX(0, 1)
        self.muscle_tendon_lengths = fn("muscle_tendon_lengths", [q], [lengths], ["q"], ["lmt"])
        self.muscle_tendon_velocities = fn("muscle_tendon_velocities", [q, qd], [speeds],
                                           ["q", "qd"], ["vmt"])
        self.moment_arms = fn("moment_arms", [q], [arms], ["q"], ["moment_arms"])
        self.activation_rate = fn("activation_rate", [e, a], [rates], ["e", "a"], ["adot"])
        fibers = ca.vertcat(*[muscle.fiber_kinematics(m, lengths[i], speeds[i])[0]
                              for i, m in enumerate(spec.muscles)]) if spec.muscles else ca.SX(0, 1)
        self.normalized_fiber_lengths = fn("normalized_fiber_lengths", [q], [fibers], ["q"], ["lm_norm"])
        energy = ca.vertcat(*[metabolics.metabolic_rate_expr(m, e[i], a[i], lengths[i], speeds[i])
                              for i, m in enumerate(spec.muscles)]) if spec.muscles else ca.SX(0, 1)

        # Compliant tendons: ft (n_compliant,) normalized tendon forces (states), dft their time
        # derivatives [1/s]. The tendon force of such a muscle is max_isometric_force * ft; the
        # others keep the rigid-tendon force. Empty ft, dft: every tendon rigid.
        ft = ca.SX.sym("ft", self.n_compliant)
        dft = ca.SX.sym("dft", self.n_compliant)
        equilibrium, lm_c, vm_c, lt_c = [], [], [], []
        forces_t, energy_c = ca.SX(forces), ca.SX(energy)
        for j, i in enumerate(self.compliant):
            m = spec.muscles[i]
            forces_t[i] = m.max_isometric_force * ft[j]
            equilibrium.append(muscle.tendon_equilibrium_residual(m, a[i], lengths[i], speeds[i], ft[j], dft[j]))
            lm, _, vm, lt = muscle.compliant_fiber_kinematics(m, lengths[i], speeds[i], ft[j], dft[j])
            lm_c.append(lm)
            vm_c.append(vm)
            lt_c.append(lt)
            energy_c[i] = metabolics.metabolic_rate_expr(m, e[i], a[i], lengths[i], speeds[i], (lm, vm))
        tau_muscles = ca.mtimes(arms.T, forces_t) if spec.muscles else ca.SX.zeros(self.nq)
        column = (lambda items: ca.vertcat(*items)) if self.compliant else (lambda items: ca.SX(0, 1))
        self.muscle_forces = fn("muscle_forces", [a, ft, q, qd], [forces_t], ["a", "ft", "q", "qd"],
                                ["tendon_force"])
        self.muscle_generalized_forces = fn("muscle_generalized_forces", [a, ft, q, qd], [tau_muscles],
                                            ["a", "ft", "q", "qd"], ["tau"])
        self.metabolic_rates = fn("metabolic_rates", [e, a, ft, dft, q, qd], [energy_c],
                                  ["e", "a", "ft", "dft", "q", "qd"], ["edot"])
        self.tendon_equilibrium = fn("tendon_equilibrium", [a, ft, dft, q, qd], [column(equilibrium)],
                                     ["a", "ft", "dft", "q", "qd"], ["residual"])
        self.compliant_fibers = fn("compliant_fibers", [ft, dft, q, qd], [column(lm_c), column(vm_c), column(lt_c)],
                                   ["ft", "dft", "q", "qd"], ["lm_norm", "vm_norm", "tendon_length"])
        self.rigid_normalized_tendon_forces = fn(
            "rigid_normalized_tendon_forces", [a, q, qd],
            [column([forces[i] / spec.muscles[i].max_isometric_force for i in self.compliant])],
            ["a", "q", "qd"], ["ft"])

        # Actuators.
        tau_act = ca.SX.zeros(self.nq)
        for i, act in enumerate(spec.actuators):
            k = mb.coordinate_index(act.coordinate)
            tau_act[k] += act.optimal_force * u[i]
        self.actuator_generalized_forces = fn("actuator_generalized_forces", [u], [tau_act],
                                              ["u"], ["tau"])

        # Coordinate springs (SpringGeneralizedForce).
        tau_spring = ca.SX.zeros(self.nq)
        for s in spec.springs:
            k = mb.coordinate_index(s.coordinate)
            tau_spring[k] += -s.stiffness * (q[k] - s.rest_length) - s.viscosity * qd[k]
        self.spring_generalized_forces = fn("spring_generalized_forces", [q, qd], [tau_spring],
                                            ["q", "qd"], ["tau"])

        # Contacts.
        spheres = {s.name: s for s in spec.spheres}
        half_spaces = {h.name: h for h in spec.half_spaces}
        self.contact_spheres = tuple(spheres[c.sphere] for c in spec.contacts)
        c_forces, c_points, centres = [], [], []
        tau_contact = ca.SX.zeros(self.nq)
        for i, c in enumerate(spec.contacts):
            sphere = spheres[c.sphere]
            force, point = contact.contact_expr(mb, c, sphere, half_spaces[c.half_space], vb[i])
            c_forces.append(force)
            c_points.append(point)
            centres.append(mb.point_expr(sphere.frame, sphere.location))
            tau_contact += mb.wrench_generalized_forces(sphere.frame, force, point)
            hs_frame = half_spaces[c.half_space].offset.frame
            if hs_frame != GROUND:
                tau_contact += mb.wrench_generalized_forces(hs_frame, -force, point)
        stack = (lambda cols: ca.horzcat(*cols)) if spec.contacts else (lambda cols: ca.SX(3, 0))
        self.contact_forces = fn("contact_forces", [q, qd, vb], [stack(c_forces), stack(c_points)],
                                 ["q", "qd", "belt_velocity"], ["force", "point"])
        self.contact_sphere_centres = fn("contact_sphere_centres", [q], [stack(centres)], ["q"],
                                         ["centres"])
        self.contact_generalized_forces = fn("contact_generalized_forces", [q, qd, vb],
                                             [tau_contact], ["q", "qd", "belt_velocity"], ["tau"])

        residual = tau_muscles + tau_act + tau_contact + tau_spring - tau
        self.dynamics_residual = fn("dynamics_residual", [q, qd, qdd, a, ft, u, vb], [residual],
                                    ["q", "qd", "qdd", "a", "ft", "u", "belt_velocity"], ["residual"])
        g = ca.SX.sym("gravity", 3)
        graded = tau_muscles + tau_act + tau_contact + tau_spring - mb.inverse_dynamics_expr(g)
        self.dynamics_residual_in = fn("dynamics_residual_in", [q, qd, qdd, a, ft, u, vb, g], [graded],
                                       ["q", "qd", "qdd", "a", "ft", "u", "belt_velocity", "gravity"],
                                       ["residual"])

    def exact_muscle_tendon_lengths(self) -> ca.Function:
        """Function q -> OpenSim's non-smooth lengths (hard conditional-point switches),
        to measure the smoothing error of muscle_tendon_lengths."""
        lengths = [paths.exact_path_length_expr(self.mb, m.path) for m in self.spec.muscles]
        out = ca.vertcat(*lengths) if lengths else ca.SX(0, 1)
        return ca.Function("exact_muscle_tendon_lengths", [self.mb.q], [out], ["q"], ["lmt"])

    def conditional_switches(self) -> list[tuple[str, str, float, float]]:
        """(muscle, coordinate, value, ramp width) of every smoothed end of a conditional
        point's range (ends outside the coordinate's range are not smoothed, see
        models/paths.py)."""
        return [(m.name, p.coordinate, bound, width)
                for m, widths in zip(self.spec.muscles, self.path_widths)
                for p, w in zip(m.path, widths) if p.kind == "conditional"
                for bound, width in zip(p.active_range, w) if width is not None]
