"""The positive semidefinite part of many small symmetric matrices, as a CasADi callback.

A convexified Hessian (collocation.separable): at each collocation point the Hessians H_r of the
convexified integrand rows, weighted by their multipliers mu_r, are summed and projected onto the
positive semidefinite matrices, M -> V max(w, 0) V^T with M = V diag(w) V^T (the nearest PSD
matrix in the Frobenius norm). numpy's batched eigh does it for all points at once.
"""
from __future__ import annotations

import casadi as ca
import numpy as np


class PositivePart(ca.Callback):
    """(blocks (ns, ns * nr * n), mu (nr, n)) -> (ns, ns * n): for each of n points (point-major
    columns) the PSD part of sum_r mu[r, k] H_rk, where H_rk is the k-th point's r-th ns x ns block."""

    def __init__(self, name: str, ns: int, nr: int, n: int):
        ca.Callback.__init__(self)
        self.ns, self.nr, self.n = ns, nr, n
        self.construct(name, {})

    def get_n_in(self):
        """Two inputs: the blocks and the multipliers."""
        return 2

    def get_n_out(self):
        """One output: the PSD parts."""
        return 1

    def get_sparsity_in(self, i):
        """Dense: blocks (ns, ns * nr * n), multipliers (nr, n)."""
        return ca.Sparsity.dense(self.ns, self.ns * self.nr * self.n) if i == 0 else ca.Sparsity.dense(self.nr, self.n)

    def get_sparsity_out(self, i):
        """Dense (ns, ns * n)."""
        return ca.Sparsity.dense(self.ns, self.ns * self.n)

    def eval(self, arg):
        """Blocks and multipliers to the PSD parts (see the class docstring)."""
        ns, nr, n = self.ns, self.nr, self.n
        blocks = np.asarray(arg[0]).reshape(ns, n, nr, ns).transpose(1, 2, 0, 3)   # (n, nr, ns, ns)
        weighted = np.einsum("kr,krij->kij", np.asarray(arg[1]).T, blocks)
        out = positive_part(weighted)
        return [out.transpose(1, 0, 2).reshape(ns, n * ns)]


def positive_part(matrices: np.ndarray) -> np.ndarray:
    """(..., m, m) -> the PSD part of each matrix's symmetric part."""
    w, v = np.linalg.eigh(0.5 * (matrices + np.swapaxes(matrices, -1, -2)))
    return np.einsum("...ij,...j,...lj->...il", v, np.maximum(w, 0.0), v)
