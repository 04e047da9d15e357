"""Planar OpenSim models as CasADi functions: read from .osim files, verified against OpenSim.

Public API (SI units, angles in rad, OpenSim frames: ground y up, x forward, z to the right)::

    from treadgait_ros.models import load_model, ModelEdits
    model = load_model(path, edits=None, switch_width=paths.SWITCH_WIDTH)   # -> Model; raises ModelError / InputError
    GAIT_MODEL: Path of the bundled 2D_gait.osim (treadgait_ros/data/moco2d/)
    TOES_MODEL: Path of the bundled 2D_gait_toes.osim (treadgait_ros/data/moco2d_toes/)
    edits = ModelEdits(muscle_force_scale={"soleus_r": 0.5}, mass_scale=1.1,
                       compliant_tendons=("soleus_r", "soleus_l"))   # or ("all",)
    edits = ModelEdits.from_yaml(path)            # see config/model_edits_example.yaml

Names and sizes, in the .osim's order:
    model.name, model.coordinate_names, model.body_names, model.muscle_names,
    model.actuator_names, model.contact_names; model.nq, model.n_muscles,
    model.n_actuators, model.n_contacts
    model.coordinate_range(name) -> (lo, hi)   [rad or m]
    model.coordinate_default(name) -> float    [rad or m]
    model.total_mass [kg]; model.gravity: numpy (3,) [m/s^2, ground]
    model.actuator_optimal_force: numpy (n_actuators,) [N or N m per unit control]
    model.actuator_control_bounds -> (lo, hi) numpy arrays
    model.muscle_control_bounds -> (lo, hi) numpy arrays (excitation / activation)
    model.muscles: tuple of spec.MuscleSpec (max_isometric_force already scaled by edits,
        optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal,
        max_contraction_velocity, activation/deactivation time constants, ...)
    model.spec: the plain-data ModelSpec the Model was built from (after edits)
    model.compliant: indices of the muscles with a compliant tendon (ignore_tendon_compliance
        false in the file, or ModelEdits(compliant_tendons=...)); model.compliant_names,
        model.n_compliant

CasADi functions (casadi.Function built from SX: call them on numbers, SX or MX, or
`.map(N)` them over a mesh).  Column vectors: q, qd, qdd (nq,), a and e (n_muscles,),
ft (n_compliant,) the compliant muscles' normalized tendon forces [max isometric forces] and
dft their time derivatives [1/s] (both empty, size 0, when every tendon is rigid),
u (n_actuators,), belt_velocity (n_contacts,) [m/s] = velocity of each contact's half-space
along ground x (0: fixed ground; < 0: belt moving backwards; a scalar serves every contact,
a vector puts the feet on belts of their own: split belts):
    model.generalized_forces(q, qd, qdd) -> tau (nq,)  [N m or N]
        generalized forces needed for the motion (gravity included; no muscle, contact or
        actuator forces): M(q) qdd + c(q, qd) - g(q).
    model.contact_forces(q, qd, belt_velocity) -> (force (3, n_contacts), point (3, n_contacts))
        force on the sphere's body, in ground [N]; point of application in ground [m].
    model.contact_generalized_forces(q, qd, belt_velocity) -> (nq,)
    model.muscle_tendon_lengths(q) -> (n_muscles,) [m]
    model.muscle_tendon_velocities(q, qd) -> (n_muscles,) [m/s] (lengthening positive)
    model.moment_arms(q) -> (n_muscles, nq) [m or dimensionless], = -d length / d q
    model.muscle_forces(a, ft, q, qd) -> (n_muscles,) tendon force [N]: max_isometric_force x ft
        for the compliant muscles, the rigid tendon's for the others
    model.activation_rate(e, a) -> da/dt (n_muscles,) [1/s]
    model.muscle_generalized_forces(a, ft, q, qd) -> (nq,)
    model.metabolic_rates(e, a, ft, dft, q, qd) -> (n_muscles,) [W] (models/metabolics.py;
        compliant muscles at their fibers' length and speed)
    model.normalized_fiber_lengths(q) -> (n_muscles,) rigid tendons' [optimal fiber lengths]
    model.tendon_equilibrium(a, ft, dft, q, qd) -> (n_compliant,) fiber-tendon equilibrium
        residual [max isometric forces]: ft minus the fiber force along the tendon
    model.compliant_fibers(ft, dft, q, qd) -> (lm_norm, vm_norm, tendon_length [m]), each
        (n_compliant,): normalized fiber length and speed [max contraction velocities]
    model.rigid_normalized_tendon_forces(a, q, qd) -> (n_compliant,): the rigid tendon's ft
        (a guess)
    model.actuator_generalized_forces(u) -> (nq,)
    model.spring_generalized_forces(q, qd) -> (nq,): the file's SpringGeneralizedForces,
        -stiffness (q - rest_length) - viscosity qd on their coordinates
    model.dynamics_residual(q, qd, qdd, a, ft, u, belt_velocity) -> (nq,)
        muscles + actuators + contacts + springs - generalized_forces: zero when the motion is
        dynamically consistent (implicit dynamics).
    model.dynamics_residual_in(q, qd, qdd, a, ft, u, belt_velocity, gravity) -> (nq,)
        the same in a gravity field `gravity` (3,) [m/s^2, ground] of the call's (a grade's:
        problems/surface.graded_gravity); with model.gravity, dynamics_residual.
    model.point_position(body, point_in_body) -> Function q -> (3,) in ground [m]
    model.point_velocity(body, point_in_body) -> Function (q, qd) -> (3,) [m/s]
    model.com_position(q) -> (3,); model.com_velocity(q, qd) -> (3,)
    model.contact_sphere_centres(q) -> (3, n_contacts)
    model.body_poses(q) -> (3, n_bodies): rows x, y [m], angle about ground z [rad]
    model.body_origins(q) -> (3, n_bodies): body origins in ground [m]
    model.contact_spheres: tuple of spec.SphereSpec, one per contact (body, centre, radius)
    model.kinetic_energy(q, qd), model.potential_energy(q)  [J]

Smoothing (documented where it is done, measured in test/test_model_vs_opensim.py):
conditional path points are blended with logistic (tanh) ramps at the ends of their
coordinate range, moment arms (the geometric ones of the active path) blended alike
(models/paths.py);
model.conditional_switches() lists them, model.exact_muscle_tendon_lengths() gives OpenSim's
non-smooth lengths.  Moving path points use OpenSim's SimmSpline exactly (piecewise cubic,
C2 inside its knots).

Reading: `osim_reader.read_osim(path) -> spec.ModelSpec` (no CasADi).  Supported: Ground,
Body, PlanarJoint / PinJoint / WeldJoint with PhysicalOffsetFrames, Coordinate,
PathPoint / ConditionalPathPoint / MovingPathPoint (SimmSpline, MultiplierFunction,
Constant, LinearFunction), DeGrooteFregly2016Muscle, CoordinateActuator,
ContactSphere, ContactHalfSpace, SmoothSphereHalfSpaceForce.  Any other element raises
ModelError naming its type and name; models that move out of the x-y plane raise
ModelError ("planar models only").

OpenSim oracle (treadgait_ros.oracle): `runner.run_opensim(model_path, coordinate_names,
muscle_names, contact_names, quantities, q, qd, qdd, a, e, contact_qd=None, edits=None)`
evaluates the same quantities with OpenSim 4.6 in `.venv-opensim` (one separate process per
batch); `compare.compare(model, model_path, n, seed) -> {"states", "quantities"}` is what
`treadgait model-check` prints.
"""
from treadgait_ros.models.edits import ModelEdits
from treadgait_ros.models.model import GAIT_MODEL, TOES_MODEL, Model, load_model

__all__ = ["GAIT_MODEL", "TOES_MODEL", "Model", "ModelEdits", "load_model"]
