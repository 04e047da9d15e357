"""Collocation schemes as data: where the points of one mesh interval lie and which linear
equations tie states to their derivatives there.

Every scheme is written in one form. On an interval of normalized length 1 (physical length
h) with points tau_0 = 0 < ... < tau_m = 1 holding states X (columns) and state derivatives F,
the defect equations are

    X @ A.T - h * F @ B.T = 0,

and the integral of a function g over the interval is h * (g @ weights). Trapezoidal,
Hermite–Simpson (separated form) and Radau IIA of any degree all fit this form, so one
transcription serves them all.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from treadgait_ros.errors import InputError


@dataclass(frozen=True)
class Scheme:
    """One interval of a collocation scheme (see the module docstring).

    name: scheme name; tau: (m+1,) interval points in [0, 1]; A, B: (n_defects, m+1) defect
    matrices; weights: (m+1,) quadrature weights; order: the convergence order it promises
    for smooth problems (global error of states, O(h^order)); control_points: indices of tau
    where the dynamics are evaluated (controls elsewhere are tied by extrapolation).
    """

    name: str
    tau: np.ndarray
    A: np.ndarray
    B: np.ndarray
    weights: np.ndarray
    order: int
    control_points: tuple[int, ...]

    def quadrature(self, h) -> np.ndarray:
        """Weights of the grid points of consecutive intervals of lengths h (shared end points
        counted once): the integral of g over the grid is weights @ g."""
        h = np.asarray(h, dtype=float)
        m = len(self.tau) - 1
        out = np.zeros(len(h) * m + 1)
        for k, hk in enumerate(h):
            out[k * m:(k + 1) * m + 1] += hk * self.weights
        return out


def trapezoidal() -> Scheme:
    """Trapezoidal rule: second order."""
    return Scheme(
        name="trapezoidal",
        tau=np.array([0.0, 1.0]),
        A=np.array([[-1.0, 1.0]]),
        B=np.array([[0.5, 0.5]]),
        weights=np.array([0.5, 0.5]),
        order=2,
        control_points=(0, 1),
    )


def hermite_simpson() -> Scheme:
    """Hermite–Simpson, separated form (midpoint states and controls are variables): fourth order."""
    return Scheme(
        name="hermite-simpson",
        tau=np.array([0.0, 0.5, 1.0]),
        A=np.array([[-0.5, 1.0, -0.5], [-1.0, 0.0, 1.0]]),
        B=np.array([[1.0 / 8.0, 0.0, -1.0 / 8.0], [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0]]),
        weights=np.array([1.0, 4.0, 1.0]) / 6.0,
        order=4,
        control_points=(0, 1, 2),
    )


def _lagrange_derivative_matrix(tau: np.ndarray) -> np.ndarray:
    """D[i, j] = derivative of the j-th Lagrange basis polynomial on `tau`, at tau[i]."""
    n = len(tau)
    D = np.zeros((n, n))
    for j in range(n):
        others = np.delete(tau, j)
        coeffs = np.atleast_1d(np.poly(others)) / np.prod(tau[j] - others)
        D[:, j] = np.polyval(np.polyder(coeffs), tau)
    return D


def radau(degree: int = 3) -> Scheme:
    """Radau IIA collocation of the given degree (collocation points include the interval end).

    Order 2*degree - 1 (5 for degree 3). Controls are variables at the collocation points;
    the control at the interval start is not seen by the dynamics.
    """
    if not isinstance(degree, (int, np.integer)) or degree < 1:
        raise InputError(f"Radau degree must be a positive integer, got {degree!r}")
    # Radau IIA points on [0, 1]: roots of P_{d-1}(2t-1) - P_d(2t-1) ... via Legendre basis.
    leg = np.polynomial.legendre
    c = np.zeros(degree + 1)
    c[degree - 1], c[degree] = 1.0, -1.0  # P_{d-1} - P_d vanishes at x = 1 and the Radau points
    roots = np.sort(np.real(leg.legroots(c)))
    colloc = (roots + 1.0) / 2.0
    colloc[-1] = 1.0
    tau = np.concatenate([[0.0], colloc])
    D = _lagrange_derivative_matrix(tau)
    A = D[1:, :]
    B = np.zeros((degree, degree + 1))
    B[:, 1:] = np.eye(degree)
    # Quadrature weights: integrals of the Lagrange basis on the collocation points alone.
    weights = np.zeros(degree + 1)
    for j in range(degree):
        others = np.delete(colloc, j)
        coeffs = np.atleast_1d(np.poly(others)) / np.prod(colloc[j] - others)
        antider = np.polyint(coeffs)
        weights[j + 1] = np.polyval(antider, 1.0) - np.polyval(antider, 0.0)
    return Scheme(
        name=f"radau{degree}",
        tau=tau,
        A=A,
        B=B,
        weights=weights,
        order=2 * degree - 1,
        control_points=tuple(range(1, degree + 1)),
    )


def make_scheme(name: str) -> Scheme:
    """Scheme by name: 'trapezoidal', 'hermite-simpson', 'radau' (degree 3) or 'radauN'."""
    key = name.strip().lower().replace("_", "-")
    if key in ("trapezoidal", "trapezoid"):
        return trapezoidal()
    if key in ("hermite-simpson", "hs"):
        return hermite_simpson()
    if key == "radau":
        return radau(3)
    if key.startswith("radau") and key[5:].isdigit():
        return radau(int(key[5:]))
    raise InputError(
        f"unknown collocation scheme {name!r}: use trapezoidal, hermite-simpson, radau or radauN"
    )
