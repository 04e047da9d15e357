"""Direct collocation: turns an OptimalControlProblem and a Method into an NLP.

All points of the mesh hold states and controls (Hermite–Simpson: nodes and midpoints;
Radau: interval starts and collocation points). One CasADi function of a single point
(dynamics, residuals, path constraints, integrands) is mapped over all points; the defect
equations of the scheme (treadgait_ros.collocation.schemes) tie neighbouring points.
NLP unknowns are scaled: w = value / scale.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass

import casadi as ca
import numpy as np

from treadgait_ros.collocation.problem import OptimalControlProblem
from treadgait_ros.collocation.schemes import Scheme, make_scheme
from treadgait_ros.collocation.solution import Solution, der_name
from treadgait_ros.errors import InputError


@dataclass(frozen=True)
class Method:
    """How to transcribe: scheme name, number of mesh intervals, optional interval lengths
    (relative, any positive numbers; uniform when None)."""

    scheme: str = "hermite-simpson"
    intervals: int = 50
    mesh: tuple[float, ...] | None = None

    def interval_fractions(self) -> np.ndarray:
        """Normalized interval lengths (sum 1)."""
        if isinstance(self.intervals, bool) or not isinstance(self.intervals, (int, np.integer)) \
                or self.intervals < 1:
            raise InputError(f"mesh intervals must be a positive integer, got {self.intervals!r}")
        if self.mesh is None:
            return np.full(self.intervals, 1.0 / self.intervals)
        h = np.asarray(self.mesh, dtype=float)
        if h.size != self.intervals or np.any(~np.isfinite(h)) or np.any(h <= 0):
            raise InputError(f"mesh must hold {self.intervals} positive lengths, got {self.mesh!r}")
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

    def __init__(self, ocp: OptimalControlProblem, method: Method):
        ocp.check()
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
        self.solvers: dict = {}  # built IPOPT solvers by options (see solver._solver)
        self._build()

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
        """Split the NLP vector (MX or numpy) into scaled blocks, column-major (rows, cols)."""
        out = {}
        for name, (start, rows, cols) in self.offsets.items():
            chunk = w[start:start + rows * cols]
            out[name] = ca.reshape(chunk, rows, cols) if isinstance(w, ca.MX) else \
                np.asarray(chunk).reshape((cols, rows)).T
        return out

    def _scales(self):
        state_scale = np.array([v.scale for v in self.states])
        der_scale = np.array([self.ocp.variable(n).scale for n in self.implicit])
        return {
            "X": state_scale,
            "U": np.array([v.scale for v in self.controls]),
            # derivative variables scaled by state scale per unit of the time guess
            "XD": der_scale / max(self.ocp.tf_guess, 1e-9),
            "P": np.array([v.scale for v in self.params]),
            "TF": np.array([self.ocp.tf_scale]) if self.ocp.free_final_time else np.zeros(0),
        }

    # ---- NLP construction --------------------------------------------------------------------
    def _point_function(self) -> ca.Function:
        ocp = self.ocp
        x = ca.vertcat(*[v.symbol for v in self.states])
        u = ca.vertcat(*[v.symbol for v in self.controls])
        p = ca.vertcat(*[v.symbol for v in self.params])
        xd = ca.vertcat(*[ocp._der_symbols[n] for n in self.implicit])
        f = ca.vertcat(*[ocp._derivatives[v.name] if v.name in ocp._derivatives
                         else ocp._der_symbols[v.name] for v in self.states])
        res = ca.vertcat(*[ca.vec(r) for r in ocp.implicit_residuals])
        path = ca.vertcat(*[c.expr for c in ocp.path_constraints])
        integ = ca.vertcat(*[i.integrand for i in ocp._integrals])
        try:
            return ca.Function("point", [x, u, xd, p, ocp.t, ocp.tf], [f, res, path, integ])
        except RuntimeError as err:
            raise InputError(
                f"problem {ocp.name!r}: a path expression uses a symbol that is not a state, "
                f"control, parameter, der(), t or tf of this problem ({err})"
            ) from None

    def _boundary_function(self) -> ca.Function:
        ocp = self.ocp
        ocp.at_t0(ca.SX(0))  # makes sure every variable has its boundary symbols
        b0 = ca.vertcat(*[ocp._boundary_symbols[v.name][0] for v in self.states + self.controls])
        bf = ca.vertcat(*[ocp._boundary_symbols[v.name][1] for v in self.states + self.controls])
        p = ca.vertcat(*[v.symbol for v in self.params])
        ints = ca.vertcat(*[i.symbol for i in ocp._integrals])
        g = ca.vertcat(*[c.expr for c in ocp.boundary_constraints])
        costs = ca.vertcat(*[c for c, _ in ocp.costs]) if ocp.costs else ca.SX(0, 1)
        try:
            return ca.Function("boundary", [b0, bf, p, ocp.tf, ints], [g, costs])
        except RuntimeError as err:
            raise InputError(
                f"problem {ocp.name!r}: a boundary expression or cost uses a path symbol "
                f"directly; wrap it in at_t0(), at_tf() or integral() ({err})"
            ) from None

    def _build(self) -> None:
        ocp, n, m = self.ocp, self.n_points, self.points_per_interval
        self.offsets, nw = self._layout()
        self.w = ca.MX.sym("w", nw)
        sc = self._scales()
        blk = self._unpack(self.w)
        X, U, XD, P = (ca.mtimes(ca.diag(ca.DM(sc[k])), blk[k]) if sc[k].size else blk[k]
                       for k in ("X", "U", "XD", "P"))
        tf = blk["TF"][0] * sc["TF"][0] if ocp.free_final_time else ca.MX(ocp.tf_bounds[0])
        T = tf * ca.DM(self.tau).T
        self.point = self._point_function()
        F, RES, PATH, INTEG = self.point.map(n)(X, U, XD, ca.repmat(P, 1, n), T, ca.repmat(tf, 1, n))

        g, lbg, ubg, self.g_names = [], [], [], []

        def add(expr, lo, hi, name):
            expr = ca.vec(expr)
            g.append(expr)
            k = expr.numel()
            lbg.append(np.broadcast_to(lo, (k,)) if np.ndim(lo) == 0 else np.asarray(lo))
            ubg.append(np.broadcast_to(hi, (k,)) if np.ndim(hi) == 0 else np.asarray(hi))
            self.g_names.append((name, k))

        A, B = ca.DM(self.scheme.A), ca.DM(self.scheme.B)
        inv_scale = ca.diag(ca.DM(1.0 / sc["X"])) if self.states else None
        defects = []
        for k, hk in enumerate(self.h):
            cols = slice(k * m, (k + 1) * m + 1)
            d = ca.mtimes(X[:, cols], A.T) - (hk * tf) * ca.mtimes(F[:, cols], B.T)
            defects.append(ca.mtimes(inv_scale, d))
        if self.states:
            add(ca.horzcat(*defects), 0.0, 0.0, "defects")
        if RES.numel():
            add(RES, 0.0, 0.0, "implicit dynamics")
        if PATH.numel():
            lo = np.concatenate([c.lower for c in ocp.path_constraints])
            hi = np.concatenate([c.upper for c in ocp.path_constraints])
            add(PATH, np.tile(lo, n), np.tile(hi, n), "path constraints")
        missing = [i for i in range(m + 1) if i not in self.scheme.control_points]
        if self.controls and 0 in missing:
            # The first control is unseen by the dynamics: extrapolate the first interval's.
            nodes = self.scheme.tau[list(self.scheme.control_points)]
            weights = ca.DM(_lagrange_at(nodes, 0.0))
            u_first = ca.mtimes(U[:, list(self.scheme.control_points)], weights)
            add((U[:, 0] - u_first) / ca.DM(sc["U"]), 0.0, 0.0, "initial control")
        quad = self.scheme.quadrature(self.h)
        self.quadrature = quad
        integrals = tf * ca.mtimes(INTEG, ca.DM(quad)) if INTEG.numel() else ca.MX(0, 1)
        bnd = self._boundary_function()
        b0 = ca.vertcat(X[:, 0], U[:, 0])
        bf = ca.vertcat(X[:, -1], U[:, -1])
        G, COSTS = bnd(b0, bf, P, tf, integrals)
        if G.numel():
            add(G, np.concatenate([c.lower for c in ocp.boundary_constraints]),
                np.concatenate([c.upper for c in ocp.boundary_constraints]), "boundary constraints")
        self.cost_terms = ca.Function("costs", [self.w], [COSTS])
        self.objective = ca.sum1(COSTS) if COSTS.numel() else ca.MX(0)
        self.g = ca.vertcat(*g) if g else ca.MX(0, 1)
        self.lbg = np.concatenate(lbg) if lbg else np.zeros(0)
        self.ubg = np.concatenate(ubg) if ubg else np.zeros(0)
        self.scales = sc
        self._bounds()
        names = ",".join(v.name for v in ocp.variables) + "|" + ",".join(self.implicit)
        self.layout = (f"{self.scheme.name}:{len(self.h)}:{nw}:{self.g.numel()}:"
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

    def fix_parameter(self, name: str, value: float) -> None:
        """Hold a parameter at value for the next solves (its bounds become [value, value])."""
        var = self.ocp.variable(name)
        if var.kind != "parameter":
            raise InputError(f"{name!r} is a {var.kind}, not a parameter")
        if not var.lower <= value <= var.upper:
            raise InputError(f"parameter {name} = {value!r} lies outside [{var.lower}, {var.upper}]")
        i = self.offsets["P"][0] + self.params.index(var)
        self.lbw[i] = self.ubw[i] = value / var.scale

    # ---- guesses and solutions ---------------------------------------------------------------
    def initial_guess(self, guess: Solution | None) -> np.ndarray:
        """The scaled NLP start point: constants from the variables, overridden by a guess
        solution interpolated in normalized time onto this mesh (any mesh, any duration)."""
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
        lo, hi = self.lbw, self.ubw
        return np.clip(w, lo, hi)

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
        xd = ca.vertcat(*[ocp._der_symbols[n] for n in self.implicit])
        fn = ca.Function("sample", [x, u, xd, p, ocp.t, ocp.tf], [expr])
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
        )
        return np.asarray(out).T
