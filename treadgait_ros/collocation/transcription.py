"""Direct collocation: turns an OptimalControlProblem and a Method into an NLP.

All points of the mesh hold states and controls (Hermite–Simpson: nodes and midpoints;
Radau: interval starts and collocation points). One CasADi function of a single point
(dynamics, residuals, path constraints, integrands) is mapped over all points; the defect
equations of the scheme (treadgait_ros.collocation.schemes) tie neighbouring points. The NLP
is separable, so its derivatives come from one point's and the boundary's
(treadgait_ros.collocation.separable). NLP unknowns are scaled: w = value / scale.
"""
from __future__ import annotations

import hashlib
import os
import time
from dataclasses import dataclass

import casadi as ca

import numpy as np
import scipy.sparse as sp

from treadgait_ros.collocation.problem import OptimalControlProblem
from treadgait_ros.collocation.schemes import Scheme, make_scheme
from treadgait_ros.collocation.separable import SeparableNLP, default_threads
from treadgait_ros.collocation.solution import Solution, der_name
from treadgait_ros.errors import InputError


# Peak resident memory of a gait prediction grows by about 3.4 MB a mesh interval (2026-12-16:
# 493 MB at 100 intervals, 833 MB at 200), above about 0.5 GB of fixed cost; the limit keeps a
# margin of that per interval for the problems larger than the gait that may come.
BYTES_PER_INTERVAL = 8 << 20
FIXED_BYTES = 1 << 29


def max_intervals() -> int:
    """The most mesh intervals this machine's physical memory can hold (see BYTES_PER_INTERVAL)."""
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    return max(1, (total - FIXED_BYTES) // BYTES_PER_INTERVAL)


def check_intervals(intervals) -> int:
    """`intervals` if a positive integer this machine can hold, else InputError naming it and
    the limit (checked before anything is built)."""
    if isinstance(intervals, bool) or not isinstance(intervals, (int, np.integer)) or intervals < 1:
        raise InputError(f"mesh intervals must be a positive integer, got {intervals!r}")
    limit = max_intervals()
    if intervals > limit:
        raise InputError(f"mesh intervals {intervals} exceed what this machine's memory can hold "
                         f"({limit}, at {BYTES_PER_INTERVAL >> 20} MB an interval)")
    return int(intervals)


@dataclass(frozen=True)
class Method:
    """How to transcribe: scheme name, number of mesh intervals, optional interval lengths
    (relative, any positive numbers; uniform when None)."""

    scheme: str = "hermite-simpson"
    intervals: int = 50
    interval_lengths: tuple[float, ...] | None = None

    def interval_fractions(self) -> np.ndarray:
        """Normalized interval lengths (sum 1)."""
        check_intervals(self.intervals)
        if self.interval_lengths is None:
            return np.full(self.intervals, 1.0 / self.intervals)
        h = np.asarray(self.interval_lengths, dtype=float)
        if h.size != self.intervals or np.any(~np.isfinite(h)) or np.any(h <= 0):
            raise InputError(f"interval_lengths must hold {self.intervals} positive lengths, "
                             f"got {self.interval_lengths!r}")
        return h / h.sum()


def _lagrange_at(nodes: np.ndarray, x: float) -> np.ndarray:
    """Values at x of the Lagrange basis polynomials on nodes."""
    out = np.ones(len(nodes))
    for j, nj in enumerate(nodes):
        for i, ni in enumerate(nodes):
            if i != j:
                out[j] *= (x - ni) / (nj - ni)
    return out


class Transcription:
    """The NLP of one problem on one mesh; builds once, solves many times."""

    def __init__(self, ocp: OptimalControlProblem, method: Method, threads: int | None = None):
        built = time.perf_counter()
        ocp.check()
        self.threads = default_threads() if threads is None else int(threads)
        self.ocp, self.method = ocp, method
        self.scheme: Scheme = make_scheme(method.scheme)
        self.h = method.interval_fractions()
        m = len(self.scheme.tau) - 1
        self.points_per_interval = m
        self.n_points = len(self.h) * m + 1
        starts = np.concatenate([[0.0], np.cumsum(self.h)[:-1]])
        tau = np.empty(self.n_points)
        for k, (s, hk) in enumerate(zip(starts, self.h)):
            tau[k * m:(k + 1) * m + 1] = s + hk * self.scheme.tau
        tau[-1] = 1.0
        self.tau = tau
        self.states = ocp.of_kind("state")
        self.controls = ocp.of_kind("control")
        self.params = ocp.of_kind("parameter")
        self.implicit = ocp.implicit_state_names()
        self._build()
        # s spent building this NLP and its derivatives (its IPOPT solvers: solver.NlpSolver)
        self.build_time_s = time.perf_counter() - built

    # ---- layout of the unknowns --------------------------------------------------------------
    def _layout(self):
        n = self.n_points
        blocks = [("X", len(self.states), n), ("U", len(self.controls), n),
                  ("XD", len(self.implicit), n), ("P", len(self.params), 1),
                  ("TF", 1 if self.ocp.free_final_time else 0, 1)]
        offsets, start = {}, 0
        for name, rows, cols in blocks:
            offsets[name] = (start, rows, cols)
            start += rows * cols
        return offsets, start

    def _unpack(self, w):
        """Split the NLP vector (numpy) into scaled blocks, column-major (rows, cols)."""
        out = {}
        for name, (start, rows, cols) in self.offsets.items():
            chunk = w[start:start + rows * cols]
            out[name] = np.asarray(chunk).reshape((cols, rows)).T
        return out

    def _scales(self):
        state_scale = np.array([v.scale for v in self.states])
        der_scale = np.array([self.ocp.variable(n).scale for n in self.implicit])
        return {
            "X": state_scale,
            "U": np.array([v.scale for v in self.controls]),
            # derivative variables scaled by state scale per unit of the time scale
            "XD": der_scale / self.ocp.tf_scale,
            "P": np.array([v.scale for v in self.params]),
            "TF": np.array([self.ocp.tf_scale]) if self.ocp.free_final_time else np.zeros(0),
        }

    # ---- NLP construction --------------------------------------------------------------------
    def _point_function(self) -> ca.Function:
        ocp = self.ocp
        x = ca.vertcat(*[v.symbol for v in self.states])
        u = ca.vertcat(*[v.symbol for v in self.controls])
        p = ca.vertcat(*[v.symbol for v in self.params])
        xd = ca.vertcat(*[ocp.der_symbol(n) for n in self.implicit])
        f = ca.vertcat(*[ocp.state_rate(v.name) for v in self.states])
        res = ca.vertcat(*[ca.vec(r) for r in ocp.implicit_residuals])
        path = ca.vertcat(*[c.expr for c in ocp.path_constraints])
        integ = ca.vertcat(*[i.integrand for i in ocp.integrals])
        sig = ocp.signal_symbols()
        try:
            return ca.Function("point", [x, u, xd, p, ocp.t, ocp.tf, sig], [f, res, path, integ])
        except RuntimeError as err:
            raise InputError(
                f"problem {ocp.name!r}: a path expression uses a symbol that is not a state, "
                f"control, parameter, der(), t or tf of this problem ({err})"
            ) from None

    def _boundary_function(self) -> ca.Function:
        ocp = self.ocp
        b0 = ca.vertcat(*[ocp.boundary_symbols(v.name)[0] for v in self.states + self.controls])
        bf = ca.vertcat(*[ocp.boundary_symbols(v.name)[1] for v in self.states + self.controls])
        p = ca.vertcat(*[v.symbol for v in self.params])
        ints = ca.vertcat(*[i.symbol for i in ocp.integrals])
        g = ca.vertcat(*[c.expr for c in ocp.boundary_constraints])
        costs = ca.vertcat(*[c for c, _ in ocp.costs]) if ocp.costs else ca.SX(0, 1)
        try:
            return ca.Function("boundary", [b0, bf, p, ocp.tf, ints], [g, costs])
        except RuntimeError as err:
            raise InputError(
                f"problem {ocp.name!r}: a boundary expression or cost uses a path symbol "
                f"directly; wrap it in at_t0(), at_tf() or integral() ({err})"
            ) from None

    def _signal_values(self, time) -> np.ndarray:
        """(n_signals, len(time)) values of the problem's signals at times (s)."""
        t = ca.SX.sym("t")
        fn = ca.Function("signals", [t], [self.ocp.signals_at(t)])
        return np.asarray(fn.map(len(time))(np.asarray(time, dtype=float)[None, :]))

    def _index(self, block: str, row, col=0):
        """NLP indices of block entries (row, col); broadcasts."""
        start, rows, _ = self.offsets[block]
        return start + np.asarray(row) + rows * np.asarray(col)

    def _separable_functions(self, sc: dict) -> tuple[ca.Function, ca.Function]:
        """phi(z, tau) of one point and beta(z_b, integrals) of the boundary, on scaled
        unknowns: z = (x, u, xd, p, tf) of the point, z_b = (x, u at t0; x, u at tf; p, tf).
        phi's outputs: tf * f / x_scale, residuals, path constraints, tf * integrands."""
        ocp, point, bnd = self.ocp, self._point_function(), self._boundary_function()
        nx, nu, nxd, npar = len(self.states), len(self.controls), len(self.implicit), len(self.params)
        ntf = 1 if ocp.free_final_time else 0
        z = ca.SX.sym("z", nx + nu + nxd + npar + ntf)
        # constants of a point: tau, and the signals' values there when tf is fixed
        c = ca.SX.sym("c", 1 + (0 if ntf else len(ocp.signals)))
        tau = c[0]
        x, u, xd, p, tfs = ca.vertsplit(z, np.cumsum([0, nx, nu, nxd, npar, ntf]).tolist())
        tf = tfs[0] * sc["TF"][0] if ntf else ca.SX(ocp.tf_bounds[0])
        x, u, xd, p = (ca.diag(ca.DM(sc[k])) @ v if v.numel() else v
                       for k, v in (("X", x), ("U", u), ("XD", xd), ("P", p)))
        signals = ocp.signals_at(tf * tau) if ntf else c[1:]
        f, res, path, integ = point(x, u, xd, p, tf * tau, tf, signals)
        y = ca.vertcat(tf * f / ca.DM(sc["X"]) if nx else f, res, path, tf * integ)
        phi = ca.Function("phi", [z, c], [y])
        zb = ca.SX.sym("zb", 2 * (nx + nu) + npar + ntf)
        ints = ca.SX.sym("integrals", len(ocp.integrals))
        b0, bf, p, tfs = ca.vertsplit(zb, np.cumsum([0, nx + nu, nx + nu, npar, ntf]).tolist())
        xu_scale = ca.DM(np.concatenate([sc["X"], sc["U"]]))
        tf = tfs[0] * sc["TF"][0] if ntf else ca.SX(ocp.tf_bounds[0])
        g, costs = bnd(b0 * xu_scale, bf * xu_scale, ca.DM(sc["P"]) * p if npar else p, tf, ints)
        return phi, ca.Function("beta", [zb, ints], [g, costs])

    def _build(self) -> None:
        ocp, n, m = self.ocp, self.n_points, self.points_per_interval
        self.offsets, nw = self._layout()
        sc = self._scales()
        self.scales = sc
        nx, nu = len(self.states), len(self.controls)
        nres = sum(r.numel() for r in ocp.implicit_residuals)
        npath = sum(c.expr.numel() for c in ocp.path_constraints)
        nint = len(ocp.integrals)
        ny = nx + nres + npath + nint
        cols = np.arange(n)
        Z = np.vstack([self._index(b, r, cols) for b in ("X", "U", "XD")
                       for r in range(self.offsets[b][1])]
                      + [np.full(n, self._index(b, r)) for b in ("P", "TF")
                         for r in range(self.offsets[b][1])]).reshape(-1, n)
        zb = np.concatenate([self._index("X", np.arange(nx), 0), self._index("U", np.arange(nu), 0),
                             self._index("X", np.arange(nx), n - 1),
                             self._index("U", np.arange(nu), n - 1),
                             self._index("P", np.arange(self.offsets["P"][1])),
                             self._index("TF", np.arange(self.offsets["TF"][1]))]).astype(np.int64)

        rows_w, cols_w, vals_w, rows_y, cols_y, vals_y, rows_b, cols_b = ([] for _ in range(8))
        lbg, ubg, self.g_names = [], [], []
        count = [0]

        def add(k, lo, hi, name):
            lbg.append(np.broadcast_to(lo, (k,)).astype(float))
            ubg.append(np.broadcast_to(hi, (k,)).astype(float))
            self.g_names.append((name, k))
            count[0] += k
            return count[0] - k

        A, B = self.scheme.A, self.scheme.B
        ndef = A.shape[0]
        if nx:  # defects: W_X A^T - h tf F B^T / x_scale, interval by interval, column-major
            r0 = add(len(self.h) * ndef * nx, 0.0, 0.0, "defects")
            s = np.arange(nx)
            for k, hk in enumerate(self.h):
                for j in range(ndef):
                    row = r0 + k * ndef * nx + j * nx + s
                    for l in range(m + 1):
                        i = k * m + l
                        if A[j, l]:
                            rows_w.append(row); cols_w.append(self._index("X", s, i))
                            vals_w.append(np.full(nx, A[j, l]))
                        if B[j, l]:
                            rows_y.append(row); cols_y.append(i * ny + s)
                            vals_y.append(np.full(nx, -hk * B[j, l]))
        for offset, k, what in ((nx, nres, "implicit dynamics"), (nx + nres, npath, "path constraints")):
            if not k:
                continue
            if what == "path constraints":
                lo = np.tile(np.concatenate([c.lower for c in ocp.path_constraints]), n)
                hi = np.tile(np.concatenate([c.upper for c in ocp.path_constraints]), n)
            else:
                lo = hi = 0.0
            r0 = add(n * k, lo, hi, what)
            rows_y.append(r0 + np.arange(n * k))
            cols_y.append((np.arange(n)[:, None] * ny + offset + np.arange(k)[None, :]).ravel())
            vals_y.append(np.ones(n * k))
        missing = [i for i in range(m + 1) if i not in self.scheme.control_points]
        if nu and 0 in missing:
            # The first control is unseen by the dynamics: extrapolate the first interval's.
            cp = list(self.scheme.control_points)
            weights = _lagrange_at(self.scheme.tau[cp], 0.0)
            r0 = add(nu, 0.0, 0.0, "initial control")
            c = np.arange(nu)
            rows_w.append(r0 + c); cols_w.append(self._index("U", c, 0)); vals_w.append(np.ones(nu))
            for j, wt in zip(cp, weights):
                rows_w.append(r0 + c); cols_w.append(self._index("U", c, j))
                vals_w.append(np.full(nu, -wt))
        phi, beta = self._separable_functions(sc)
        ngb = beta.size1_out(0)
        if ngb:
            r0 = add(ngb, np.concatenate([c.lower for c in ocp.boundary_constraints]),
                     np.concatenate([c.upper for c in ocp.boundary_constraints]),
                     "boundary constraints")
            rows_b.append(r0 + np.arange(ngb)); cols_b.append(np.arange(ngb))
        quad = self.scheme.quadrature(self.h)
        self.quadrature = quad
        j = np.arange(nint)  # integral j = sum_i quad_i (tf integrand_j)_i
        Q = sp.csc_matrix((np.tile(quad, nint), (np.repeat(j, n), (
            np.arange(n)[None, :] * ny + nx + nres + npath + j[:, None]).ravel())),
            shape=(nint, ny * n))
        ng = count[0]

        def matrix(rows, cols, vals, ncols):
            if not rows:
                return None
            return sp.csc_matrix((np.concatenate(vals) if vals else np.ones(sum(map(len, rows))),
                                  (np.concatenate(rows), np.concatenate(cols))), shape=(ng, ncols))

        consts = self.tau[None, :]
        if ocp.signals and not ocp.free_final_time:
            consts = np.vstack([consts, self._signal_values(ocp.tf_bounds[0] * self.tau)])
        convexified = [nx + nres + npath + j for j, integral in enumerate(ocp.integrals) if integral.convexified]
        self.nlp = SeparableNLP(nw, phi, Z, consts, beta, zb,
                                matrix(rows_w, cols_w, vals_w, nw),
                                matrix(rows_y, cols_y, vals_y, ny * n),
                                matrix(rows_b, cols_b, [], ngb) if ngb else None,
                                Q, threads=self.threads, convexified_rows=convexified)
        self.w, self.g, self.objective = self.nlp.w, self.nlp.g, self.nlp.f
        self.cost_terms = self.nlp.cost_terms
        self.lbg = np.concatenate(lbg) if lbg else np.zeros(0)
        self.ubg = np.concatenate(ubg) if ubg else np.zeros(0)
        self._bounds()
        names = ",".join(v.name for v in ocp.variables) + "|" + ",".join(self.implicit)
        self.layout = (f"{self.scheme.name}:{len(self.h)}:{nw}:{ng}:"
                       f"{hashlib.sha1((names + repr(self.g_names)).encode()).hexdigest()[:16]}")

    def _bounds(self) -> None:
        nw = self.w.numel()
        lbw, ubw = np.full(nw, -np.inf), np.full(nw, np.inf)
        n = self.n_points

        def set_block(name, variables):
            start, rows, cols = self.offsets[name]
            for i, v in enumerate(variables):
                idx = start + i + rows * np.arange(cols)
                lo = np.full(cols, v.lower)
                hi = np.full(cols, v.upper)
                if v.kind != "parameter" and cols == n:
                    lo[0], hi[0] = max(v.lower, v.initial[0]), min(v.upper, v.initial[1])
                    lo[-1], hi[-1] = max(v.lower, v.final[0]), min(v.upper, v.final[1])
                lbw[idx], ubw[idx] = lo / v.scale, hi / v.scale

        set_block("X", self.states)
        set_block("U", self.controls)
        set_block("P", self.params)
        if self.ocp.free_final_time:
            start = self.offsets["TF"][0]
            lbw[start], ubw[start] = np.array(self.ocp.tf_bounds) / self.ocp.tf_scale
        self.lbw, self.ubw = lbw, ubw

    def bounds(self, parameters: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Scaled bounds (lbw, ubw) of the unknowns, parameters held at `parameters` (name ->
        value, in the parameter's unit) for one solve; the transcription keeps no value."""
        lbw, ubw = self.lbw.copy(), self.ubw.copy()
        for name, value in (parameters or {}).items():
            var = self.ocp.variable(name)
            if var.kind != "parameter":
                raise InputError(f"{name!r} is a {var.kind}, not a parameter")
            if not var.lower <= value <= var.upper:
                raise InputError(f"parameter {name} = {value!r} lies outside [{var.lower}, {var.upper}]")
            i = self.offsets["P"][0] + self.params.index(var)
            lbw[i] = ubw[i] = value / var.scale
        return lbw, ubw

    # ---- guesses and solutions ---------------------------------------------------------------
    def initial_guess(self, guess: Solution | None, parameters: dict | None = None) -> np.ndarray:
        """The scaled NLP start point: constants from the variables, overridden by a guess
        solution interpolated in normalized time onto this mesh (any mesh, any duration),
        within the bounds (parameters held as in `bounds`)."""
        ocp = self.ocp
        tf = ocp.tf_guess
        values = {}
        if guess is not None:
            values = guess.at_normalized_time(self.tau)
            if ocp.free_final_time:
                tf = float(np.clip(guess.duration, *ocp.tf_bounds))
        time = tf * self.tau
        w = np.zeros(self.w.numel())

        def fill(name, names, series_for):
            start, rows, cols = self.offsets[name]
            scale = self.scales[name]
            for i, var_name in enumerate(names):
                w[start + i + rows * np.arange(cols)] = series_for(var_name) / scale[i]

        def state_or_control(name):
            if name in values:
                return values[name]
            return np.full(self.n_points, ocp.variable(name).default_guess())

        def derivative(name):
            if der_name(name) in values:
                return values[der_name(name)]
            src = state_or_control(name)
            return np.gradient(src, time) if np.ptp(src) > 0 else np.zeros(self.n_points)

        fill("X", [v.name for v in self.states], state_or_control)
        fill("U", [v.name for v in self.controls], state_or_control)
        fill("XD", self.implicit, derivative)
        start = self.offsets["P"][0]
        for i, v in enumerate(self.params):
            val = guess.parameters.get(v.name, v.default_guess()) if guess else v.default_guess()
            w[start + i] = val / v.scale
        if ocp.free_final_time:
            w[self.offsets["TF"][0]] = tf / ocp.tf_scale
        return np.clip(w, *self.bounds(parameters))

    def warm_multipliers(self, guess: Solution | None) -> dict | None:
        """The guess's multipliers when they belong to this NLP layout, else None."""
        if guess is None or guess.multipliers.get("layout") != self.layout:
            return None
        return {"lam_x0": np.asarray(guess.multipliers["lam_x"], dtype=float),
                "lam_g0": np.asarray(guess.multipliers["lam_g"], dtype=float)}

    def to_solution(self, w: np.ndarray) -> Solution:
        """Physical time series of an NLP vector (values only; solver facts are added later)."""
        blk = self._unpack(np.asarray(w).ravel())
        ocp = self.ocp
        tf = blk["TF"][0, 0] * self.scales["TF"][0] if ocp.free_final_time else ocp.tf_bounds[0]
        time = tf * self.tau

        def series(name, names):
            scale = self.scales[name]
            return {n: blk[name][i, :] * scale[i] for i, n in enumerate(names)}

        costs = np.asarray(self.cost_terms(w)).ravel()
        return Solution(
            time=time,
            states=series("X", [v.name for v in self.states]),
            controls=series("U", [v.name for v in self.controls]),
            derivatives=series("XD", [der_name(n) for n in self.implicit]),
            parameters={v.name: float(blk["P"][i, 0] * v.scale) for i, v in enumerate(self.params)},
            costs={name: float(c) for (_, name), c in zip(ocp.costs, costs)},
            meta={"problem": ocp.name, "scheme": self.scheme.name,
                  "intervals": int(len(self.h)), "points": int(self.n_points)},
        )

    def sample(self, solution: Solution, expr) -> np.ndarray:
        """Evaluate a path expression (of this problem's symbols) at every point of a solution
        of this problem: (n_points, expr.numel())."""
        ocp = self.ocp
        expr = ca.vec(ca.SX(expr))
        x = ca.vertcat(*[v.symbol for v in self.states])
        u = ca.vertcat(*[v.symbol for v in self.controls])
        p = ca.vertcat(*[v.symbol for v in self.params])
        xd = ca.vertcat(*[ocp.der_symbol(n) for n in self.implicit])
        fn = ca.Function("sample", [x, u, xd, p, ocp.t, ocp.tf, ocp.signal_symbols()], [expr])
        n = solution.time.size

        def rows(names, group):
            return np.array([group[k] for k in names]).reshape(len(names), n)

        out = fn.map(n)(
            rows([v.name for v in self.states], solution.states),
            rows([v.name for v in self.controls], solution.controls),
            rows([der_name(n) for n in self.implicit], solution.derivatives),
            np.repeat(np.array([[solution.parameters[v.name]] for v in self.params]).reshape(-1, 1), n, 1),
            solution.time.reshape(1, -1),
            np.full((1, n), solution.duration),
            self._signal_values(solution.time) if ocp.signals else np.zeros((0, n)),
        )
        return np.asarray(out).T
