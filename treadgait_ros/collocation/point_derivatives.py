"""The derivatives of one collocation point's function and of the boundary function, built once
and kept on disk, so that a second process building the same NLP pays no differentiation.

Building them (CasADi's symbolic Jacobian and Hessian with common-subexpression elimination)
is most of a transcription's build: about 1 s of the gait problem's 1.05 s. The cache key is
the content itself: a hash of the serialized point and boundary functions (which encode the
model, the formulation and the scheme), the integrand rows, the CasADi version and this file's
source, so a changed model, setting or derivation can never load a stale entry. Entries live
in TREADGAIT_FUNCTION_CACHE (a folder; "off": no cache), by default
~/.cache/treadgait_ros/functions/<key>/, written to a temporary folder and renamed into place;
an entry that does not load is built again and replaced.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

CACHE_ENV = "TREADGAIT_FUNCTION_CACHE"
FUNCTIONS = ("point_jac", "point_hess", "point_integrand_jac", "point_integrand_vjp", "point_convexified_hess",
             "boundary_first", "boundary_second")
# (rows, cols) each; convexified_support: the point variables the convexified rows read (rows = cols)
SPARSITIES = ("jac", "hess", "integrand_jac", "boundary_jac", "boundary_hess", "convexified_support")


@dataclass
class PointDerivatives:
    """The derivative functions (FUNCTIONS; outputs: nonzeros of each derivative) and where
    those nonzeros sit (SPARSITIES: row and column arrays); from_cache: loaded, not built;
    entry: the cache folder holding them (collocation.compiled_functions compiles it)."""

    functions: dict[str, ca.Function]
    sparsity: dict[str, tuple[np.ndarray, np.ndarray]]
    from_cache: bool = False
    entry: Path | None = None   # the cache entry (also holds point.casadi); None: cache off


def _nonzeros(expr: ca.SX) -> ca.SX:
    """The structural nonzeros of a sparse SX matrix as a column (column-major order)."""
    return ca.sparsity_cast(expr, ca.Sparsity.dense(expr.nnz(), 1))


def _triplet(expr: ca.SX) -> tuple[np.ndarray, np.ndarray]:
    if not expr.nnz():
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    rows, cols = expr.sparsity().get_triplet()
    return np.asarray(rows, np.int64), np.asarray(cols, np.int64)


def build(point: ca.Function, boundary: ca.Function, integrand_rows: np.ndarray,
          convexified_rows: np.ndarray = ()) -> PointDerivatives:
    """Differentiate point(z, c) and boundary(z_b, I) (see collocation.separable);
    point_hess(z, c, mu) leaves out the convexified rows of y (their mu entries are ignored), and
    point_convexified_hess(z, c) gives their dense Hessians over the variables they read, side by
    side (ns x ns * rows)."""
    ny = point.size1_out(0)
    z = ca.SX.sym("z", point.size1_in(0))
    c = ca.SX.sym("c", point.size1_in(1))
    mu = ca.SX.sym("mu", ny)
    y = point(z, c)
    exact = np.setdiff1d(np.arange(ny), np.asarray(convexified_rows, np.int64)).tolist()
    jac, (hess, _) = ca.jacobian(y, z), ca.hessian(ca.dot(mu[exact], y[exact]), z)
    opts = {"cse": True}
    f = {"point_jac": ca.Function("point_jac", [z, c], [_nonzeros(jac)], opts),
         "point_hess": ca.Function("point_hess", [z, c, mu], [_nonzeros(hess)], opts)}
    zbs, I = ca.SX.sym("zb", boundary.size1_in(0)), ca.SX.sym("I", boundary.size1_in(1))
    gb, costb = boundary(zbs, I)
    nu = ca.SX.sym("nu", gb.numel() + costb.numel())
    lag = ca.dot(nu, ca.vertcat(gb, costb))
    jb = ca.jacobian(gb, zbs)
    hb, _ = ca.hessian(lag, zbs)
    fb = ca.sum1(costb) if costb.numel() else ca.SX(0)
    # first order (Jacobian, gradient) and second order (Hessian) apart: each NLP function
    # evaluates only what it needs
    f["boundary_first"] = ca.Function(
        "boundary_first", [zbs, I], [_nonzeros(jb), ca.jacobian(gb, I), ca.gradient(fb, zbs), ca.gradient(fb, I)], opts)
    f["boundary_second"] = ca.Function(
        "boundary_second", [zbs, I, nu],
        [_nonzeros(hb), ca.gradient(lag, I), ca.jacobian(ca.gradient(lag, I), zbs).T, ca.hessian(lag, I)[0]], opts)
    # the rows of y that the integrals read: their Jacobian alone (for the Hessian's
    # second-order terms through I) and their vector-Jacobian product (the objective's gradient)
    yq = y[np.asarray(integrand_rows, np.int64).tolist()]
    qjac = ca.jacobian(yq, z)
    f["point_integrand_jac"] = ca.Function("point_integrand_jac", [z, c], [_nonzeros(qjac)], opts)
    muq = ca.SX.sym("muq", yq.numel())
    f["point_integrand_vjp"] = ca.Function("point_integrand_vjp", [z, c, muq], [ca.jtimes(yq, z, muq, True)], opts)
    rows = np.asarray(convexified_rows, np.int64).tolist()
    support = sorted(set(_triplet(ca.jacobian(y[rows], z))[1].tolist())) if rows else []
    blocks = [ca.densify(ca.hessian(y[r], z)[0][support, support]) for r in rows]
    f["point_convexified_hess"] = ca.Function("point_convexified_hess", [z, c],
                                              [ca.horzcat(*blocks) if blocks else ca.SX(0, 0)], opts)
    sparsity = {"jac": _triplet(jac), "hess": _triplet(hess), "integrand_jac": _triplet(qjac),
                "boundary_jac": _triplet(jb), "boundary_hess": _triplet(hb),
                "convexified_support": (np.asarray(support, np.int64),) * 2}
    return PointDerivatives(f, sparsity)


def cache_key(point: ca.Function, boundary: ca.Function, integrand_rows: np.ndarray,
              convexified_rows: np.ndarray = ()) -> str:
    """Hex key of everything the derivatives depend on."""
    digest = hashlib.sha256()
    for part in (ca.__version__, Path(__file__).read_text(encoding="utf-8"), point.serialize(), boundary.serialize(),
                 np.asarray(integrand_rows, np.int64).tobytes().hex(),
                 np.asarray(convexified_rows, np.int64).tobytes().hex()):
        digest.update(part.encode("utf-8"))
        digest.update(b"\0")
    return digest.hexdigest()[:32]


def cache_folder() -> Path | None:
    """The cache's folder (None: caching is off)."""
    value = os.environ.get(CACHE_ENV, "")
    if value.lower() == "off":
        return None
    return Path(value).expanduser() if value else Path.home() / ".cache" / "treadgait_ros" / "functions"


def _load(entry: Path) -> PointDerivatives | None:
    try:
        functions = {name: ca.Function.load(str(entry / f"{name}.casadi")) for name in FUNCTIONS}
        with np.load(entry / "sparsity.npz") as data:
            sparsity = {name: (data[f"{name}_rows"], data[f"{name}_cols"]) for name in SPARSITIES}
    except (OSError, RuntimeError, KeyError, ValueError):
        return None
    return PointDerivatives(functions, sparsity, from_cache=True, entry=entry)


def _store(folder: Path, key: str, derivatives: PointDerivatives, point: ca.Function) -> bool:
    """Write an entry (the derivatives and the point function) atomically: a temporary folder
    renamed into place. False when it could not be written: that only costs the next process
    a build."""
    temp = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        temp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=folder))
        for name, function in derivatives.functions.items():
            function.save(str(temp / f"{name}.casadi"))
        point.save(str(temp / "point.casadi"))
        np.savez(temp / "sparsity.npz", **{f"{name}_{part}": array for name, pair in derivatives.sparsity.items()
                                           for part, array in zip(("rows", "cols"), pair)})
        os.replace(temp, folder / key)   # fails if another process stored the same entry first
    except OSError:
        if temp is not None:
            shutil.rmtree(temp, ignore_errors=True)
        return (folder / key).is_dir()
    return True


def point_derivatives(point: ca.Function, boundary: ca.Function, integrand_rows: np.ndarray,
                      convexified_rows: np.ndarray = ()) -> PointDerivatives:
    """The derivatives, from the cache when it holds them, else built (and stored)."""
    folder = cache_folder()
    if folder is None:
        return build(point, boundary, integrand_rows, convexified_rows)
    entry = folder / cache_key(point, boundary, integrand_rows, convexified_rows)
    if entry.is_dir():
        cached = _load(entry)
        if cached is not None:
            return cached
        shutil.rmtree(entry, ignore_errors=True)   # unreadable: built again below
    derivatives = build(point, boundary, integrand_rows, convexified_rows)
    if _store(folder, entry.name, derivatives, point):
        derivatives.entry = entry
    return derivatives
