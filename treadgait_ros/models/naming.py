"""OpenSim names of the unknowns, so solutions open in OpenSim and Moco as they are, and the
kinds of the coordinates.

Coordinate values and speeds are `/jointset/<joint>/<coordinate>/value|speed`; controls of
actuators and muscles that the model owns directly are `/<name>`; muscle activations are
`/<muscle>/activation`.
"""
from __future__ import annotations

from treadgait_ros.errors import InputError


def coordinate_kinds(model) -> dict[str, str]:
    """Coordinate name -> 'rotational' (rad) or 'translational' (m)."""
    return {c.name: c.kind for c in model.spec.coordinates}


def coordinate_joints(model) -> dict[str, str]:
    """Coordinate name -> name of the joint that owns it."""
    return {c.name: j.name for j in model.spec.joints for c in j.coordinates}


def value_path(model, coordinate: str) -> str:
    """State name of a coordinate's value (rad or m)."""
    joints = coordinate_joints(model)
    if coordinate not in joints:
        raise InputError(f"model {model.name!r} has no coordinate {coordinate!r}")
    return f"/jointset/{joints[coordinate]}/{coordinate}/value"


def speed_path(model, coordinate: str) -> str:
    """State name of a coordinate's speed (rad/s or m/s)."""
    return value_path(model, coordinate)[: -len("value")] + "speed"


def control_path(name: str) -> str:
    """Control name of an actuator or muscle excitation."""
    return f"/{name}"


def activation_path(muscle: str) -> str:
    """State name of a muscle's activation."""
    return f"/{muscle}/activation"


def tendon_force_path(muscle: str) -> str:
    """State name of a compliant muscle's normalized tendon force (max isometric forces)."""
    return f"/{muscle}/normalized_tendon_force"


def tendon_force_rate_path(muscle: str) -> str:
    """Control name of the time derivative of a compliant muscle's normalized tendon force
    (1/s; Moco's implicitderiv_normalized_tendon_force)."""
    return f"/{muscle}/implicitderiv_normalized_tendon_force"
