"""Forward dynamics and simulation from the implicit residual (for physics checks).

The residual r(q, qd, qdd, a, ft, u, v_belt) of Model.dynamics_residual (rigid tendons: ft
empty) is affine in qdd, so
qdd = -(dr/dqdd)^-1 r(q, qd, 0, ...). Locked coordinates keep zero acceleration (their
residual is the constraint force that holds them and is dropped). `passive` leaves out
muscles, actuators and contacts: the bare skeleton under gravity. Simulation integrates q, qd
with CasADi's CVODES at constant activations a and controls u.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from treadgait_ros.errors import InputError


def forward_dynamics(model, locked: tuple[str, ...] = (), passive: bool = False) -> ca.Function:
    """Function (q, qd, a, u, belt_velocity) -> qdd [rad/s^2 or m/s^2]; `locked` names
    coordinates held at their current value; `passive`: skeleton only (a, u ignored). Rigid
    tendons only, unless passive."""
    if model.n_compliant and not passive:
        raise InputError(f"forward dynamics takes rigid tendons only; compliant: {model.compliant_names}")
    for name in locked:
        model.coordinate_range(name)  # raises for an unknown coordinate
    free = [i for i, n in enumerate(model.coordinate_names) if n not in locked]
    q, qd = ca.SX.sym("q", model.nq), ca.SX.sym("qd", model.nq)
    qdd_free = ca.SX.sym("qdd", len(free))
    qdd = ca.SX.zeros(model.nq)
    for k, i in enumerate(free):
        qdd[i] = qdd_free[k]
    a, u = ca.SX.sym("a", model.n_muscles), ca.SX.sym("u", model.n_actuators)
    vb = ca.SX.sym("belt_velocity")
    r = (-model.generalized_forces(q, qd, qdd) if passive
         else model.dynamics_residual(q, qd, qdd, a, ca.SX(0, 1), u, vb))[free]
    jac = ca.jacobian(r, qdd_free)
    r0 = ca.substitute(r, qdd_free, ca.DM.zeros(len(free)))
    qdd[free] = -ca.solve(jac, r0)
    return ca.Function("forward_dynamics", [q, qd, a, u, vb], [qdd],
                       ["q", "qd", "a", "u", "belt_velocity"], ["qdd"])


def simulate(model, q0, qd0, times, *, belt_velocity: float = 0.0, a=None, u=None,
             locked: tuple[str, ...] = (), passive: bool = False, rtol: float = 1e-10,
             atol: float = 1e-12) -> tuple[np.ndarray, np.ndarray]:
    """Integrate from (q0, qd0) and return q, qd at times (s, first = 0): two (n, nq) arrays.
    Locked coordinates should start with zero speed; `passive` as in forward_dynamics."""
    fd = forward_dynamics(model, locked, passive)
    a = np.zeros(model.n_muscles) if a is None else np.asarray(a, dtype=float)
    u = np.zeros(model.n_actuators) if u is None else np.asarray(u, dtype=float)
    x = ca.SX.sym("x", 2 * model.nq)
    q, qd = x[: model.nq], x[model.nq:]
    ode = {"x": x, "ode": ca.vertcat(qd, fd(q, qd, a, u, belt_velocity))}
    times = np.asarray(times, dtype=float)
    integ = ca.integrator("simulate", "cvodes", ode, 0.0, times[1:],
                          {"abstol": atol, "reltol": rtol, "max_num_steps": 200000})
    out = np.asarray(integ(x0=np.concatenate([q0, qd0]))["xf"])
    traj = np.column_stack([np.concatenate([q0, qd0]), out]).T
    return traj[:, : model.nq], traj[:, model.nq:]
