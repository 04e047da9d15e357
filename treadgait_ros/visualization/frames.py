"""OpenSim ground axes (x forward, y up, z right) to ROS axes (REP 103: x forward, y left, z up).

The map is the rotation v_ros = OPENSIM_TO_ROS v_opensim = (x, -z, y): a rotation by an angle
about OpenSim +z (the only rotation of a planar model) is a rotation by the same angle about
ROS -y.  Torques are vectors under this proper rotation and map like forces.  Quaternions are
(x, y, z, w).  Every function takes arrays whose last axis holds the components, so it maps one
vector or many at once.
"""
from __future__ import annotations

import numpy as np

from treadgait_ros.errors import InputError

OPENSIM_TO_ROS = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _components(value, n: int, what: str) -> np.ndarray:
    """`value` as a float array whose last axis has `n` finite entries."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0 or array.shape[-1] != n:
        raise InputError(f"{what} must have {n} components on its last axis, got shape "
                         f"{array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{what} has non-finite entries: {array.tolist()}")
    return array


def vector_to_ros(vector) -> np.ndarray:
    """(..., 3) vectors in OpenSim axes (any unit) -> (..., 3) in ROS axes: (x, -z, y)."""
    v = _components(vector, 3, "vector")
    return np.stack([v[..., 0], -v[..., 2], v[..., 1]], axis=-1)


def rotation_to_ros(angle) -> np.ndarray:
    """Rotation by `angle` [rad] about OpenSim +z -> unit quaternion (..., 4) (x, y, z, w) in
    ROS axes, i.e. a rotation by `angle` about ROS -y."""
    half = 0.5 * _components(np.expand_dims(angle, -1), 1, "angle")[..., 0]
    zero = np.zeros_like(half)
    return np.stack([zero, -np.sin(half), zero, np.cos(half)], axis=-1)


def pose_to_ros(pose, z=0.0) -> tuple[np.ndarray, np.ndarray]:
    """Planar pose(s) (..., 3) = (x [m], y [m], angle about z [rad]) in OpenSim ground, with the
    frame origin at OpenSim `z` [m], -> (translation (..., 3) [m], quaternion (..., 4)) in ROS."""
    p = _components(pose, 3, "planar pose (x, y, angle)")
    depth = np.broadcast_to(np.asarray(z, dtype=float), p.shape[:-1])
    translation = vector_to_ros(np.stack([p[..., 0], p[..., 1], depth], axis=-1))
    return translation, rotation_to_ros(p[..., 2])


def inertia_to_ros(inertia) -> np.ndarray:
    """OpenSim inertia (xx, yy, zz, xy, xz, yz) [kg m^2] -> the 3x3 tensor in ROS axes."""
    xx, yy, zz, xy, xz, yz = _components(inertia, 6, "inertia (xx, yy, zz, xy, xz, yz)")
    tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    return OPENSIM_TO_ROS @ tensor @ OPENSIM_TO_ROS.T


def wrench_to_ros(force, point, reference=(0.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """A force (..., 3) [N] acting at `point` (..., 3) [m], both in OpenSim ground, as the
    wrench about `reference` (3,) [m, OpenSim ground] in ROS axes: (force [N], torque [N m])
    with torque = (point - reference) x force, for geometry_msgs/Wrench.  With the default
    reference the wrench is about the origin of the treadmill frame (= OpenSim ground)."""
    f = _components(force, 3, "force")
    arm = _components(point, 3, "point") - _components(reference, 3, "reference")
    return vector_to_ros(f), vector_to_ros(np.cross(arm, f))
