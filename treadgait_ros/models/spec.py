"""Plain data read from an .osim file (no CasADi): what a planar model is made of.

Frames: every pose is a translation (3,) [m] in the parent frame plus a rotation about
the common z axis [rad]; the reader rejects anything else (planar models only).
Frame names are body names or "ground".
"""
from __future__ import annotations

from dataclasses import dataclass

GROUND = "ground"


@dataclass(frozen=True)
class Offset:
    """A fixed frame in a body (or ground): origin `translation` [m] and angle `angle_z` [rad]."""

    frame: str
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angle_z: float = 0.0


@dataclass(frozen=True)
class BodySpec:
    """Rigid body: mass [kg], centre of mass in the body frame [m], inertia about the COM
    in the body frame [kg m^2] as (xx, yy, zz, xy, xz, yz)."""

    name: str
    mass: float
    mass_center: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class CoordinateSpec:
    """Generalized coordinate: `kind` is "rotational" [rad] or "translational" [m]."""

    name: str
    kind: str
    range: tuple[float, float]
    default_value: float = 0.0
    default_speed: float = 0.0


@dataclass(frozen=True)
class JointSpec:
    """Joint between a parent and a child frame.

    kind "planar": coordinates (rotation about z, translation x, translation y), the
    translation expressed in the parent frame; "pin": one rotation about z; "weld": none.
    """

    name: str
    kind: str
    parent: Offset
    child: Offset
    coordinates: tuple[CoordinateSpec, ...]


@dataclass(frozen=True)
class FunctionSpec:
    """A scalar function of one coordinate, times `scale`.

    kind "simm_spline" (knots x, values y), "constant" (y = (value,)) or "linear"
    (y = (slope, intercept)).
    """

    kind: str
    x: tuple[float, ...] = ()
    y: tuple[float, ...] = ()
    scale: float = 1.0


@dataclass(frozen=True)
class PathPointSpec:
    """A muscle path point fixed in `frame` at `location` [m].

    Conditional points carry `coordinate` and `active_range` (active while the coordinate
    is inside it). Moving points carry one (function, coordinate) pair per axis in
    `moving`; their location is (fx(qx), fy(qy), fz(qz)).
    """

    name: str
    frame: str
    location: tuple[float, float, float] = (0.0, 0.0, 0.0)
    coordinate: str | None = None
    active_range: tuple[float, float] | None = None
    moving: tuple[tuple[FunctionSpec, str], ...] | None = None

    @property
    def kind(self) -> str:
        """"fixed", "conditional" or "moving"."""
        if self.moving is not None:
            return "moving"
        return "fixed" if self.active_range is None else "conditional"


@dataclass(frozen=True)
class MuscleSpec:
    """DeGrooteFregly2016Muscle (forces in N, lengths in m, times in s;
    max_contraction_velocity in optimal fiber lengths per second). Rigid tendon unless
    ignore_tendon_compliance is False: then the tendon stretches by
    tendon_strain_at_one_norm_force (of its slack length) at max_isometric_force, and the
    muscle has a normalized tendon force state (models/muscle.py)."""

    name: str
    path: tuple[PathPointSpec, ...]
    max_isometric_force: float
    optimal_fiber_length: float
    tendon_slack_length: float
    pennation_angle_at_optimal: float
    max_contraction_velocity: float = 10.0
    activation_time_constant: float = 0.015
    deactivation_time_constant: float = 0.060
    default_activation: float = 0.5
    active_force_width_scale: float = 1.0
    fiber_damping: float = 0.0
    passive_fiber_strain_at_one_norm_force: float = 0.6
    ignore_passive_fiber_force: bool = False
    ignore_tendon_compliance: bool = True
    tendon_strain_at_one_norm_force: float = 0.049
    activation_dynamics_smoothing: float = 0.1
    min_control: float = 0.0
    max_control: float = 1.0


@dataclass(frozen=True)
class CoordinateActuatorSpec:
    """Generalized force optimal_force * u on `coordinate` [N m or N]."""

    name: str
    coordinate: str
    optimal_force: float = 1.0
    min_control: float = float("-inf")
    max_control: float = float("inf")


@dataclass(frozen=True)
class CoordinateSpringSpec:
    """OpenSim's SpringGeneralizedForce: generalized force -stiffness (q - rest_length) -
    viscosity qd on `coordinate` [N m, stiffness N m/rad, viscosity N m s/rad; N, N/m, N s/m
    for a translation]."""

    name: str
    coordinate: str
    stiffness: float = 0.0
    rest_length: float = 0.0
    viscosity: float = 0.0


@dataclass(frozen=True)
class SphereSpec:
    """Contact sphere of `radius` [m], centre at `location` in `frame`."""

    name: str
    frame: str
    location: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class HalfSpaceSpec:
    """Contact half-space x > 0 of its own frame (OpenSim's convention), that frame given
    by `offset`; the outward normal is minus its x axis."""

    name: str
    offset: Offset


@dataclass(frozen=True)
class SmoothContactSpec:
    """SmoothSphereHalfSpaceForce parameters (OpenSim names and units)."""

    name: str
    sphere: str
    half_space: str
    stiffness: float = 1.0
    dissipation: float = 0.0
    static_friction: float = 0.0
    dynamic_friction: float = 0.0
    viscous_friction: float = 0.0
    transition_velocity: float = 0.01
    constant_contact_force: float = 1e-5
    hertz_smoothing: float = 300.0
    hunt_crossley_smoothing: float = 50.0


@dataclass(frozen=True)
class ModelSpec:
    """Everything the CasADi model needs, in the .osim file's order."""

    name: str
    source: str
    gravity: tuple[float, float, float]
    bodies: tuple[BodySpec, ...]
    joints: tuple[JointSpec, ...]
    muscles: tuple[MuscleSpec, ...] = ()
    actuators: tuple[CoordinateActuatorSpec, ...] = ()
    spheres: tuple[SphereSpec, ...] = ()
    half_spaces: tuple[HalfSpaceSpec, ...] = ()
    contacts: tuple[SmoothContactSpec, ...] = ()
    springs: tuple[CoordinateSpringSpec, ...] = ()

    @property
    def coordinates(self) -> tuple[CoordinateSpec, ...]:
        """All coordinates, in joint order (OpenSim's order)."""
        return tuple(c for j in self.joints for c in j.coordinates)
