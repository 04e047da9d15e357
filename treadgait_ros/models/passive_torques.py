"""Passive joint torques: ligaments and capsules stiffening at a range's ends, plus damping.

Anderson 1999 (PhD thesis, table G.2), as used by Falisse et al. 2019 (J R Soc Interface
16:20190402). Per coordinate, q in rad and qd in rad/s:

    tau = k1 exp(k2 (q - upper)) + k3 exp(k4 (q - lower)) - damping qd      [N m]

with k1 < 0 < k2 (a torque against going past `upper`) and k3 > 0 > k4 (against going past
`lower`). Parameters come from config/gait.yaml (`passive_torques`); a joint's parameters apply to
every coordinate named `<joint>_l` / `<joint>_r` (or `<joint>` itself).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from treadgait_ros.errors import InputError


@dataclass(frozen=True)
class PassiveJoint:
    """One joint's exponential stiffness: k = (k1 N m, k2 1/rad, k3 N m, k4 1/rad), range =
    (lower, upper) rad, where each exponential reaches |k1| or k3."""

    k: tuple[float, float, float, float]
    range: tuple[float, float]

    @classmethod
    def parse(cls, name: str, value) -> PassiveJoint:
        """From {k: [4 numbers], range: [lower, upper]}; InputError naming the bad value."""
        what = f"passive_torques.joints.{name}"
        if not isinstance(value, dict) or set(value) != {"k", "range"}:
            raise InputError(f"{what} must be {{k: [k1, k2, k3, k4], range: [lower, upper]}}, got {value!r}")
        k, limits = value["k"], value["range"]
        if not isinstance(k, (list, tuple)) or len(k) != 4 or not all(np.isfinite(float(v)) for v in k):
            raise InputError(f"{what}.k must be 4 finite numbers, got {k!r}")
        if not isinstance(limits, (list, tuple)) or len(limits) != 2 or not float(limits[0]) < float(limits[1]):
            raise InputError(f"{what}.range must be [lower, upper] rad with lower < upper, got {limits!r}")
        k1, k2, k3, k4 = (float(v) for v in k)
        if not (k1 < 0 < k2 and k4 < 0 < k3):
            raise InputError(f"{what}.k must resist both ends (k1 < 0 < k2, k4 < 0 < k3), got {k!r}")
        return cls((k1, k2, k3, k4), (float(limits[0]), float(limits[1])))

    def torque_expr(self, q, qd, damping: float):
        """The torque [N m] at angle q [rad] and speed qd [rad/s]."""
        k1, k2, k3, k4 = self.k
        lower, upper = self.range
        return k1 * ca.exp(k2 * (q - upper)) + k3 * ca.exp(k4 * (q - lower)) - damping * qd


def coordinates_of(joint: str, coordinate_names) -> list[str]:
    """The coordinates a joint's parameters apply to: `<joint>`, `<joint>_l`, `<joint>_r`."""
    return [n for n in coordinate_names if n in (joint, f"{joint}_l", f"{joint}_r")]


def passive_generalized_forces_expr(coordinate_names, joints: dict[str, PassiveJoint], damping: float,
                                    q, qd) -> ca.SX:
    """The generalized forces (nq,) of the passive torques; 0 for coordinates without
    parameters. InputError when a joint names no coordinate of the model."""
    names = list(coordinate_names)
    tau = ca.SX.zeros(len(names))
    for joint, params in joints.items():
        targets = coordinates_of(joint, names)
        if not targets:
            raise InputError(f"passive_torques.joints: {joint!r} names no coordinate of the model "
                             f"(coordinates: {', '.join(names)})")
        for name in targets:
            i = names.index(name)
            tau[i] = params.torque_expr(q[i], qd[i], damping)
    return tau
