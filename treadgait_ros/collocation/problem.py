"""A declarative optimal control problem: its code reads like the mathematics.

    ocp = OptimalControlProblem("double integrator")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], lower=-10, upper=10))
    u = ocp.add_controls(["u"], lower=-50, upper=50)
    ocp.set_final_time(1.0)
    ocp.set_der(x, v); ocp.set_der(v, u)
    ocp.add_boundary_constraint(ocp.at_tf(x), 1.0, 1.0)
    ocp.add_integral_cost(u**2, name="effort")

Expressions are CasADi SX in the symbols the problem hands out. Time starts at 0; the final
time is fixed or free (`ocp.tf`). Dynamics are explicit (`set_der`) or implicit: the
derivative of a state is `ocp.der(x)`, a variable tied by residual equations
(`add_implicit_dynamics`). Boundary expressions use `at_t0`, `at_tf` and `integral`. The
problem only describes; `treadgait_ros.collocation.solve` transcribes and solves it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from treadgait_ros.errors import InputError


@dataclass
class Variable:
    """One scalar unknown of the problem: a state, control or parameter.

    lower/upper: bounds on the whole path; initial/final: bounds at t = 0 and t = tf (states
    and controls); scale: typical magnitude (the NLP sees value / scale); guess: constant
    initial guess. Units are those of the expressions that use it.
    """

    name: str
    kind: str
    symbol: ca.SX
    lower: float = -np.inf
    upper: float = np.inf
    initial: tuple[float, float] = (-np.inf, np.inf)
    final: tuple[float, float] = (-np.inf, np.inf)
    scale: float = 1.0
    guess: float | None = None

    def default_guess(self) -> float:
        """The constant guess: the given one, else the middle of finite bounds, else 0 clipped."""
        if self.guess is not None:
            return float(self.guess)
        lo = max(self.lower, self.initial[0]) if self.kind == "state" else self.lower
        hi = min(self.upper, self.initial[1]) if self.kind == "state" else self.upper
        if np.isfinite(lo) and np.isfinite(hi):
            return 0.5 * (lo + hi)
        return float(np.clip(0.0, lo, hi))


@dataclass
class Constraint:
    """lower <= expr <= upper, elementwise; name for reports."""

    expr: ca.SX
    lower: np.ndarray
    upper: np.ndarray
    name: str


@dataclass
class _Integral:
    symbol: ca.SX
    integrand: ca.SX
    name: str
    convexified: bool = False


@dataclass
class Signal:
    """A known function of time: samples `values` at `time` (s), interpolated linearly
    (ca.pw_lin) and standing for `symbol` in path expressions."""

    symbol: ca.SX
    time: np.ndarray
    values: np.ndarray
    name: str

    def of(self, t):
        """The signal at time t (SX or numbers)."""
        return ca.pw_lin(t, ca.DM(self.time), ca.DM(self.values))


def _as_bounds(value, name: str) -> tuple[float, float]:
    """A value or (lower, upper) pair as a float pair, checked for order."""
    if value is None:
        return (-np.inf, np.inf)
    if np.ndim(value) == 0:
        v = float(value)
        return (v, v)
    lo, hi = (float(value[0]), float(value[1]))
    if np.isnan(lo) or np.isnan(hi) or lo > hi:
        raise InputError(f"contradictory bounds for {name}: lower {lo} > upper {hi}")
    return (lo, hi)


def _broadcast(value, n: int, what: str) -> list:
    """One entry per variable: None, a scalar or a tuple (a bound pair) is shared by all; a
    list or array gives one entry each."""
    if value is None or isinstance(value, tuple) or np.isscalar(value):
        return [value] * n
    value = list(value)
    if len(value) != n:
        raise InputError(f"{what}: expected {n} values, got {len(value)}")
    return value


@dataclass
class OptimalControlProblem:
    """States, controls, parameters, dynamics, constraints and costs of one problem."""

    name: str = "problem"
    variables: list[Variable] = field(default_factory=list)
    t: ca.SX = field(default_factory=lambda: ca.SX.sym("t"))
    tf: ca.SX = field(default_factory=lambda: ca.SX.sym("tf"))
    tf_bounds: tuple[float, float] = (1.0, 1.0)
    tf_guess: float = 1.0
    tf_scale: float = 1.0
    tf_unknown: bool = False   # tf an NLP unknown even when its bounds are equal (set_final_time)
    path_constraints: list[Constraint] = field(default_factory=list)
    boundary_constraints: list[Constraint] = field(default_factory=list)
    costs: list[tuple[ca.SX, str]] = field(default_factory=list)
    implicit_residuals: list[ca.SX] = field(default_factory=list)
    _derivatives: dict[str, ca.SX] = field(default_factory=dict)
    _der_symbols: dict[str, ca.SX] = field(default_factory=dict)
    _boundary_symbols: dict[str, tuple[ca.SX, ca.SX]] = field(default_factory=dict)
    _integrals: list[_Integral] = field(default_factory=list)
    signals: list[Signal] = field(default_factory=list)

    # ---- declaration -------------------------------------------------------------------------
    def _add(self, kind, names, lower, upper, scale, guess, initial=None, final=None) -> ca.SX:
        names = [names] if isinstance(names, str) else list(names)
        n = len(names)
        lowers, uppers = _broadcast(lower, n, "lower"), _broadcast(upper, n, "upper")
        scales, guesses = _broadcast(scale, n, "scale"), _broadcast(guess, n, "guess")
        initials, finals = _broadcast(initial, n, "initial"), _broadcast(final, n, "final")
        syms = []
        for i, name in enumerate(names):
            if any(v.name == name for v in self.variables):
                raise InputError(f"variable name {name!r} declared twice")
            lo = -np.inf if lowers[i] is None else float(lowers[i])
            hi = np.inf if uppers[i] is None else float(uppers[i])
            if np.isnan(lo) or np.isnan(hi) or lo > hi:
                raise InputError(f"contradictory bounds for {name}: lower {lo} > upper {hi}")
            sc = 1.0 if scales[i] is None else float(scales[i])
            if not np.isfinite(sc) or sc <= 0:
                raise InputError(f"scale of {name} must be positive and finite, got {sc}")
            var = Variable(
                name=name,
                kind=kind,
                symbol=ca.SX.sym(name),
                lower=lo,
                upper=hi,
                initial=_as_bounds(initials[i], f"{name} at t0"),
                final=_as_bounds(finals[i], f"{name} at tf"),
                scale=sc,
                guess=guesses[i],
            )
            for end, (blo, bhi) in (("t0", var.initial), ("tf", var.final)):
                if blo > hi or bhi < lo:
                    raise InputError(
                        f"contradictory bounds for {name}: [{blo}, {bhi}] at {end} lies outside "
                        f"the path bounds [{lo}, {hi}]"
                    )
            self.variables.append(var)
            syms.append(var.symbol)
        return ca.vertcat(*syms)

    def add_states(self, names, lower=None, upper=None, *, initial=None, final=None, scale=None,
                   guess=None) -> ca.SX:
        """Declare states; returns their symbols as an SX column (split with ca.vertsplit).
        Scalars and tuples broadcast to all names; lists give one entry per name."""
        return self._add("state", names, lower, upper, scale, guess, initial, final)

    def add_controls(self, names, lower=None, upper=None, *, initial=None, final=None, scale=None,
                     guess=None) -> ca.SX:
        """Declare controls (piecewise polynomial in time); returns their symbols."""
        return self._add("control", names, lower, upper, scale, guess, initial, final)

    def add_parameters(self, names, lower=None, upper=None, *, scale=None, guess=None) -> ca.SX:
        """Declare time-invariant unknowns; returns their symbols."""
        return self._add("parameter", names, lower, upper, scale, guess)

    def set_final_time(self, value=None, *, lower=None, upper=None, guess=None, scale=None,
                       unknown: bool = False) -> None:
        """Fix the final time (value, s) or free it within [lower, upper] s. `scale` [s] also
        scales the derivative unknowns (default: the guess). unknown: tf stays an NLP unknown
        (held by its bounds when they are equal), so that no duration is a constant of the
        transcription's functions and problems of other durations share their code."""
        if value is not None:
            lo = hi = float(value)
        else:
            lo, hi = float(lower), float(upper)
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo <= 0 or lo > hi:
            raise InputError(f"final time bounds must satisfy 0 < lower <= upper, got [{lo}, {hi}]")
        self.tf_bounds = (lo, hi)
        self.tf_guess = float(guess) if guess is not None else 0.5 * (lo + hi)
        if not lo <= self.tf_guess <= hi:
            raise InputError(f"final time guess {self.tf_guess} outside [{lo}, {hi}]")
        self.tf_scale = float(scale) if scale is not None else max(abs(self.tf_guess), 1e-9)
        self.tf_unknown = bool(unknown)

    def add_signal(self, time, values, name: str = "signal") -> ca.SX:
        """A known function of time for path expressions (a reference to track, say): samples
        at time (s), interpolated linearly. With a fixed final time the transcription evaluates
        it once per mesh point, outside the NLP's functions."""
        time, values = np.asarray(time, dtype=float).ravel(), np.asarray(values, dtype=float).ravel()
        if time.size != values.size or time.size < 2 or np.any(np.diff(time) <= 0) \
                or not np.all(np.isfinite(values)):
            raise InputError(f"signal {name!r}: needs finite values at two or more increasing times")
        sym = ca.SX.sym(f"signal_{name}_{len(self.signals)}")
        self.signals.append(Signal(sym, time, values, name))
        return sym

    def signal_symbols(self) -> ca.SX:
        """The symbols of all signals, stacked."""
        return ca.vertcat(*[s.symbol for s in self.signals]) if self.signals else ca.SX(0, 1)

    def signals_at(self, t) -> ca.SX:
        """All signals at time t (SX), stacked like signal_symbols()."""
        return ca.vertcat(*[s.of(t) for s in self.signals]) if self.signals else ca.SX(0, 1)

    # ---- dynamics ------------------------------------------------------------------------------
    def _state_names(self, expr: ca.SX) -> list[str]:
        names = []
        for i in range(expr.numel()):
            e = expr[i]
            match = [v for v in self.variables if v.kind == "state" and ca.is_equal(v.symbol, e)]
            if not match:
                raise InputError(f"{e} is not a state of problem {self.name!r}")
            names.append(match[0].name)
        return names

    def set_der(self, states: ca.SX, expr) -> None:
        """Explicit dynamics: d(states)/dt = expr (same size)."""
        names = self._state_names(states)
        expr = ca.SX(expr) if not isinstance(expr, ca.SX) else expr
        if expr.numel() != len(names):
            raise InputError(f"set_der: {len(names)} states but {expr.numel()} derivatives")
        for i, name in enumerate(names):
            if name in self._der_symbols:
                raise InputError(f"state {name} already has an implicit derivative")
            self._derivatives[name] = expr[i]

    def der(self, states: ca.SX) -> ca.SX:
        """Derivative symbols of states whose dynamics are implicit (variables of the NLP)."""
        out = []
        for name in self._state_names(states):
            if name in self._derivatives:
                raise InputError(f"state {name} already has an explicit derivative")
            if name not in self._der_symbols:
                self._der_symbols[name] = ca.SX.sym(f"der_{name}")
            out.append(self._der_symbols[name])
        return ca.vertcat(*out)

    def add_implicit_dynamics(self, residual) -> None:
        """Residual equations (= 0 along the path) that determine the `der()` variables."""
        self.implicit_residuals.append(ca.SX(residual) if not isinstance(residual, ca.SX) else residual)

    # ---- constraints and costs -----------------------------------------------------------------
    def add_path_constraint(self, expr, lower=0.0, upper=0.0, name: str = "path") -> None:
        """lower <= expr(t) <= upper at every point of the mesh."""
        self.path_constraints.append(self._constraint(expr, lower, upper, name))

    def add_boundary_constraint(self, expr, lower=0.0, upper=0.0, name: str = "boundary") -> None:
        """lower <= expr <= upper, expr in at_t0/at_tf/integral/parameter/tf symbols."""
        self.boundary_constraints.append(self._constraint(expr, lower, upper, name))

    def _constraint(self, expr, lower, upper, name) -> Constraint:
        expr = ca.SX(expr) if not isinstance(expr, ca.SX) else expr
        n = expr.numel()
        lo = np.broadcast_to(np.asarray(lower, dtype=float), (n,)).copy()
        hi = np.broadcast_to(np.asarray(upper, dtype=float), (n,)).copy()
        if np.any(np.isnan(lo)) or np.any(np.isnan(hi)) or np.any(lo > hi):
            raise InputError(f"contradictory bounds for constraint {name!r}: lower {lo} > upper {hi}")
        return Constraint(ca.vec(expr), lo, hi, name)

    def add_periodicity(self, pairs, name: str = "periodicity") -> None:
        """For each (a, b): value of a at tf equals value of b at t0 (states or controls, by name)."""
        by_name = {v.name: v for v in self.variables}
        for a, b in pairs:
            for n in (a, b):
                if n not in by_name or by_name[n].kind == "parameter":
                    raise InputError(f"periodicity pair ({a!r}, {b!r}): {n!r} is not a state or control")
            self.add_boundary_constraint(
                self.at_tf(by_name[a].symbol) - self.at_t0(by_name[b].symbol), 0.0, 0.0,
                name=f"{name} {a}(tf)={b}(t0)",
            )

    def add_cost(self, expr, name: str = "cost") -> None:
        """Add a scalar term to the objective (boundary symbols, integrals, parameters, tf)."""
        expr = ca.SX(expr) if not isinstance(expr, ca.SX) else expr
        if expr.numel() != 1:
            raise InputError(f"cost {name!r} must be scalar, got {expr.numel()} elements")
        self.costs.append((expr, name))

    def add_integral_cost(self, integrand, name: str = "integral", convexified: bool = False) -> None:
        """Add the integral over [0, tf] of a path expression to the objective (convexified:
        see integral)."""
        self.add_cost(self.integral(integrand, name, convexified), name)

    # ---- boundary and integral symbols ---------------------------------------------------------
    def integral(self, integrand, name: str = "integral", convexified: bool = False) -> ca.SX:
        """A symbol standing for the integral of integrand (path expression) over [0, tf].
        convexified: the NLP's Hessian of the Lagrangian takes the integrand's second
        derivative at each point projected onto the positive semidefinite matrices (summed
        with the other convexified integrands' there, over the variables they read: with a free
        final time tf times the integrand, tf among them; collocation.separable), which keeps a
        nonconvex cost from making IPOPT regularize every iteration. First-order optimality,
        and so every converged optimum, is the exact problem's."""
        integrand = ca.SX(integrand) if not isinstance(integrand, ca.SX) else integrand
        if integrand.numel() != 1:
            raise InputError(f"integral {name!r}: integrand must be scalar")
        sym = ca.SX.sym(f"int_{name}_{len(self._integrals)}")
        self._integrals.append(_Integral(sym, integrand, name, bool(convexified)))
        return sym

    def _endpoint(self, which: int) -> tuple[list[ca.SX], list[ca.SX]]:
        old, new = [self.t], [ca.SX(0.0) if which == 0 else self.tf]
        for v in self.variables:
            if v.kind == "parameter":
                continue
            if v.name not in self._boundary_symbols:
                self._boundary_symbols[v.name] = (ca.SX.sym(f"{v.name}_t0"), ca.SX.sym(f"{v.name}_tf"))
            old.append(v.symbol)
            new.append(self._boundary_symbols[v.name][which])
        return old, new

    def at_t0(self, expr) -> ca.SX:
        """expr (of states, controls, t) evaluated at t = 0."""
        old, new = self._endpoint(0)
        return ca.substitute(ca.SX(expr), ca.vertcat(*old), ca.vertcat(*new))

    def at_tf(self, expr) -> ca.SX:
        """expr (of states, controls, t) evaluated at t = tf."""
        old, new = self._endpoint(1)
        return ca.substitute(ca.SX(expr), ca.vertcat(*old), ca.vertcat(*new))

    # ---- views used by the transcription -------------------------------------------------------
    def of_kind(self, kind: str) -> list[Variable]:
        """Variables of one kind ('state', 'control', 'parameter') in declaration order."""
        return [v for v in self.variables if v.kind == kind]

    def variable(self, name: str) -> Variable:
        """The variable of that name."""
        for v in self.variables:
            if v.name == name:
                return v
        raise InputError(f"no variable named {name!r} in problem {self.name!r}")

    @property
    def free_final_time(self) -> bool:
        """True when tf is an unknown."""
        return self.tf_bounds[0] < self.tf_bounds[1] or self.tf_unknown

    # what a transcription reads -------------------------------------------------------------
    def der_symbol(self, name: str) -> ca.SX:
        """The der() symbol of an implicit state (its time derivative as an unknown)."""
        return self._der_symbols[name]

    def state_rate(self, name: str) -> ca.SX:
        """The time derivative of a state: its set_der expression, else its der() symbol."""
        return self._derivatives[name] if name in self._derivatives else self._der_symbols[name]

    @property
    def integrals(self) -> tuple:
        """The integrals in declaration order: each has symbol, integrand and name."""
        return tuple(self._integrals)

    def boundary_symbols(self, name: str) -> tuple[ca.SX, ca.SX]:
        """The symbols of a state's or control's value at t0 and at tf (made on first use)."""
        self._endpoint(0)
        return self._boundary_symbols[name]

    def implicit_state_names(self) -> list[str]:
        """States whose derivative is a variable (declared through der())."""
        return [v.name for v in self.of_kind("state") if v.name in self._der_symbols]

    def check(self) -> None:
        """Raise InputError when the problem is incomplete: a state with no dynamics, residual
        count different from the implicit derivative count."""
        missing = [v.name for v in self.of_kind("state")
                   if v.name not in self._derivatives and v.name not in self._der_symbols]
        if missing:
            raise InputError(f"problem {self.name!r}: states without dynamics: {missing}")
        n_res = sum(r.numel() for r in self.implicit_residuals)
        if n_res != len(self._der_symbols):
            raise InputError(
                f"problem {self.name!r}: {len(self._der_symbols)} implicit derivatives but "
                f"{n_res} residual equations"
            )
