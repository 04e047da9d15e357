"""SmoothSphereHalfSpaceForce (Serrancoli et al. 2019; Simbody's implementation) in CasADi,
with a half-space that may translate along ground x (a treadmill belt).

Notation of Simbody's SmoothSphereHalfSpaceForceImpl::calcForce: n = the half-space
frame's x axis in ground (pointing *into* the half-space), indentation
d = r - (c - o) . (-n) for sphere centre c, radius r and half-space origin o; contact point
P = c + r n - d n / 2; velocity of P on the sphere's body relative to the half-space
v = v_P - v_belt e_x, vn = v . n, vt = v - vn n;
  Hertz    fh  = 4/3 k sqrt(r k) (d^2 + cf)^(3/4) (1 + tanh(bd d)) / 2,  k = E^(2/3) / 2,
  Hunt-Crossley  fhc = fh (1 + 3/2 c vn) (1 + tanh(bv (vn + 2 / (3 c)))) / 2,
  friction  ff = fhc (min(vs / vtr, 1) (ud + 2 (us - ud) / (1 + (vs / vtr)^2)) + uv vs),
            vs = sqrt(|vt|^2 + cf),
  force on the half-space  F = fhc n + ff vt / vs; the sphere's body gets -F at P.
The min() is kept as in OpenSim (it is C0 where the slip speed equals vtr).
The belt moves in its own plane (meant for half-spaces whose surface contains x, such as
the floor), so only the slip velocity changes: the force at belt velocity vb equals the
fixed-ground force at sphere velocities shifted by -vb e_x.
"""
from __future__ import annotations

import casadi as ca

from treadgait_ros.models.multibody import Multibody, offset_pose
from treadgait_ros.models.spec import HalfSpaceSpec, SmoothContactSpec, SphereSpec


def contact_expr(mb: Multibody, contact: SmoothContactSpec, sphere: SphereSpec,
                 half_space: HalfSpaceSpec, belt_velocity):
    """(force on the sphere's body (3,) [N, ground], point of application (3,) [m, ground])
    as SX in mb.q, mb.qd and `belt_velocity` [m/s along ground x]."""
    hs = offset_pose(mb.poses[half_space.offset.frame], half_space.offset)
    normal = ca.vertcat(ca.cos(hs.angle), ca.sin(hs.angle), 0)
    centre = mb.point_expr(sphere.frame, sphere.location)
    radius = sphere.radius
    indentation = radius + ca.dot(centre - hs.origin, normal)
    point = centre + radius * normal - 0.5 * indentation * normal
    # Velocity of the sphere body's material point at P, minus the half-space's velocity.
    body = mb.poses[sphere.frame]
    omega = mb.velocity_expr(body.angle)
    r = point - body.origin
    v_body = mb.velocity_expr(body.origin) + ca.vertcat(-omega * r[1], omega * r[0], 0)
    r_hs = point - hs.origin
    omega_hs = mb.velocity_expr(hs.angle)
    v_hs = (mb.velocity_expr(hs.origin) + ca.vertcat(-omega_hs * r_hs[1], omega_hs * r_hs[0], 0)
            + ca.vertcat(belt_velocity, 0, 0))
    v = v_body - v_hs
    vn = ca.dot(v, normal)
    vt = v - vn * normal
    c = contact
    k = 0.5 * c.stiffness ** (2.0 / 3.0)
    fh_pos = (4.0 / 3.0) * k * ca.sqrt(radius * k) * (indentation ** 2 + c.constant_contact_force) ** 0.75
    fh = fh_pos * (0.5 + 0.5 * ca.tanh(c.hertz_smoothing * indentation))
    fhc_pos = fh * (1.0 + 1.5 * c.dissipation * vn)
    if c.dissipation > 0:
        fhc = fhc_pos * (0.5 + 0.5 * ca.tanh(c.hunt_crossley_smoothing
                                             * (vn + 2.0 / (3.0 * c.dissipation))))
    else:  # OpenSim's tanh(inf) = 1
        fhc = fhc_pos
    vslip = ca.sqrt(ca.sumsqr(vt) + c.constant_contact_force)
    vrel = vslip / c.transition_velocity
    ff = fhc * (ca.fmin(vrel, 1.0) * (c.dynamic_friction + 2 * (c.static_friction - c.dynamic_friction)
                                      / (1 + vrel ** 2)) + c.viscous_friction * vslip)
    force_on_half_space = fhc * normal + ff * vt / vslip
    return -force_on_half_space, point
