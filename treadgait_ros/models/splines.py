"""OpenSim's SimmSpline (and the other path-point functions) as CasADi expressions.

SimmSpline is *not* a natural spline: opensim-core's SimmSpline::calcCoefficients
(Forsythe, Malcolm & Moler) takes the third derivatives at both ends from divided
differences of the knots (for n > 3; for n == 3 they are zero, for n == 2 it is a line),
and outside [x0, xn] it extrapolates linearly with the end slopes.  This module repeats
that exactly: C2 inside the knots, C1 at the ends.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from treadgait_ros.models.spec import FunctionSpec

TINY_NUMBER = 1e-7  # SimmMacros.h: TINY_NUMBER


def simm_spline_coefficients(x, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients (b, c, d) of y_k + b_k dx + c_k dx^2 + d_k dx^3 on [x_k, x_k+1]."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = len(x)
    b, c, d = np.zeros(n), np.zeros(n), np.zeros(n)
    if n == 2:
        t = max(TINY_NUMBER, x[1] - x[0])
        b[:] = (y[1] - y[0]) / t
        return b, c, d
    nm1, nm2 = n - 1, n - 2
    d[0] = max(TINY_NUMBER, x[1] - x[0])
    c[1] = (y[1] - y[0]) / d[0]
    for i in range(1, nm1):
        d[i] = max(TINY_NUMBER, x[i + 1] - x[i])
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (y[i + 1] - y[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0] = -d[0]
    b[nm1] = -d[nm2]
    c[0] = 0.0
    c[nm1] = 0.0
    if n > 3:
        d31 = max(TINY_NUMBER, x[3] - x[1])
        d20 = max(TINY_NUMBER, x[2] - x[0])
        d1 = max(TINY_NUMBER, x[nm1] - x[n - 3])
        d2 = max(TINY_NUMBER, x[nm2] - x[n - 4])
        d30 = max(TINY_NUMBER, x[3] - x[0])
        d3 = max(TINY_NUMBER, x[nm1] - x[n - 4])
        c[0] = (c[2] / d31 - c[1] / d20) * d[0] * d[0] / d30
        c[nm1] = -(c[nm2] / d1 - c[n - 3] / d2) * d[nm2] * d[nm2] / d3
    for i in range(1, n):  # forward elimination
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[nm1] /= b[nm1]  # back substitution
    for i in range(nm2, -1, -1):
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1])
    for i in range(nm1):
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] *= 3.0
    c[nm1] *= 3.0
    d[nm1] = d[nm2]
    return b, c, d


def simm_spline_expr(x_knots, y_knots, q):
    """SimmSpline value at q (CasADi SX/MX or float), piecewise by if_else."""
    x = np.asarray(x_knots, float)
    y = np.asarray(y_knots, float)
    b, c, d = simm_spline_coefficients(x, y)
    n = len(x)
    value = y[0] + (q - x[0]) * b[0]  # left extrapolation
    for k in range(n - 1):
        dx = q - x[k]
        value = ca.if_else(q >= x[k], y[k] + dx * (b[k] + dx * (c[k] + dx * d[k])), value)
    return ca.if_else(q > x[-1], y[-1] + (q - x[-1]) * b[-1], value)


def function_expr(spec: FunctionSpec, q):
    """The value of a path-point function at coordinate value q."""
    if spec.kind == "simm_spline":
        return spec.scale * simm_spline_expr(spec.x, spec.y, q)
    if spec.kind == "constant":
        return spec.scale * spec.y[0] + 0 * q
    if spec.kind == "linear":
        return spec.scale * (spec.y[0] * q + spec.y[1])
    raise ValueError(f"unknown function kind {spec.kind!r}")
