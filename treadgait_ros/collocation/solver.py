"""Solve a transcribed problem with IPOPT, reporting every iteration to a callback.

A solve that does not converge still returns its last iterate, with success False and
IPOPT's status; callers decide whether that is an error (see `require_success`).
"""
from __future__ import annotations

import re
import time
from dataclasses import dataclass, field, replace
from collections.abc import Callable

import casadi as ca
import numpy as np

from treadgait_ros.collocation.allocator import keep_freed_memory
from treadgait_ros.collocation.problem import OptimalControlProblem
from treadgait_ros.collocation.solution import Solution
from treadgait_ros.collocation.stall_watch import STALLED, Stall, StallWatch
from treadgait_ros.collocation.transcription import Method, Transcription
from treadgait_ros.errors import InputError, TreadgaitError


@dataclass(frozen=True)
class IterationInfo:
    """One IPOPT iteration: iteration number (0 = start point), objective, largest
    constraint violation (in the units of the scaled constraints), seconds since the start."""

    iteration: int
    objective: float
    infeasibility: float
    elapsed_s: float


@dataclass(frozen=True)
class SolverOptions:
    """IPOPT settings: tolerance, iteration limit, linear solver, IPOPT's own print level
    (0 = silent), warm_start (reuse a guess's multipliers when it comes from the same NLP
    layout) and any further IPOPT options by name. Derivatives always come from the
    transcription's separable NLP (exact Hessian unless `extra` asks IPOPT for
    hessian_approximation limited-memory; the rows of integrals made with convexified=True enter
    it projected onto the PSD matrices unless exact_hessian).
    exact_finish_tol > 0, on an NLP with such rows (and IPOPT not asked for limited memory):
    the descent with their projected Hessian stops at the first iterate whose NLP error is
    under exact_finish_tol (IPOPT's acceptable level, its other acceptable_* options as `extra`
    gives them), and its primal-dual point descends on with the exact Hessian to `tol`, its
    first barrier parameter exact_finish_mu_init; should that fail, the projected descent
    resumes from the same point (NlpSolver.solve). finish_stall (a Stall): that descent also
    hands over to the exact finish once it has stalled (StallWatch), where the projected
    Hessian cycles near an optimum with its NLP error above exact_finish_tol."""

    tol: float = 1e-8
    max_iter: int = 3000
    linear_solver: str = "mumps"
    print_level: int = 0
    warm_start: bool = True
    extra: dict = field(default_factory=dict)
    exact_hessian: bool = False
    exact_finish_tol: float = 0.0
    exact_finish_mu_init: float = 1e-7
    finish_stall: Stall | None = None

    def ipopt(self) -> dict:
        """The option dictionary handed to IPOPT."""
        if not (self.tol > 0 and np.isfinite(self.tol)):
            raise InputError(f"solver tolerance must be positive, got {self.tol!r}")
        if not isinstance(self.max_iter, (int, np.integer)) or self.max_iter < 0:
            raise InputError(f"max_iter must be a non-negative integer, got {self.max_iter!r}")
        if not (self.exact_finish_tol >= 0 and np.isfinite(self.exact_finish_tol)):
            raise InputError(f"exact_finish_tol must be 0 (off) or positive, got {self.exact_finish_tol!r}")
        opts = {"tol": float(self.tol), "max_iter": int(self.max_iter),
                "linear_solver": self.linear_solver, "print_level": int(self.print_level),
                "sb": "yes"}
        opts.update(self.extra)
        return opts


# IPOPT settings for a start from a converged neighbour: keep its primal-dual point.
WARM_START = {"warm_start_init_point": "yes", "mu_init": 1e-6, "warm_start_bound_push": 1e-9,
              "warm_start_bound_frac": 1e-9, "warm_start_slack_bound_push": 1e-9,
              "warm_start_slack_bound_frac": 1e-9, "warm_start_mult_bound_push": 1e-9}


class ConvergenceError(TreadgaitError):
    """The solver stopped without success; `solution` holds its last iterate."""

    def __init__(self, message: str, solution: Solution):
        super().__init__(message)
        self.solution = solution


class _IterationCallback(ca.Callback):
    """CasADi iteration callback: computes the constraint violation and calls `report`
    (set before each solve). A report that returns True asks IPOPT to stop; one that raises
    stops it too, and its exception is raised again after the solve (`error`)."""

    def __init__(self, nx: int, ng: int, lbg, ubg):
        ca.Callback.__init__(self)
        self.nx, self.ng = nx, ng
        self.lbg, self.ubg = np.asarray(lbg), np.asarray(ubg)
        self.reset(None)
        self.construct("iteration_callback", {})

    def reset(self, report: Callable[[IterationInfo], bool | None] | None, iteration: int = 0,
              start: float | None = None) -> None:
        """Count again from `iteration` and `start` (perf_counter seconds; None: now),
        reporting to `report` (None: nobody)."""
        self.report = report
        self.error: BaseException | None = None
        self.iteration = iteration
        self.start = time.perf_counter() if start is None else start

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        name = ca.nlpsol_out(i)
        if name == "f":
            return ca.Sparsity.scalar()
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if name in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        if self.report is None:
            return [0]
        g = np.asarray(arg[ca.nlpsol_out().index("g")]).ravel()
        viol = np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0)
        info = IterationInfo(
            iteration=self.iteration,
            objective=float(arg[ca.nlpsol_out().index("f")]),
            infeasibility=float(viol.max()) if viol.size else 0.0,
            elapsed_s=time.perf_counter() - self.start,
        )
        self.iteration += 1
        try:
            return [1 if self.report(info) else 0]
        except BaseException as err:  # CasADi would swallow it: keep it for the caller
            self.error = err
            return [1]


class NlpSolver:
    """Solves one Transcription with IPOPT: a solver per options (and warm start or not), built
    on first use and kept; build_time_s [s] counts those builds."""

    def __init__(self, transcription: Transcription):
        self.transcription = transcription
        self.build_time_s = 0.0
        self._built: dict = {}

    def _ipopt(self, options: SolverOptions, warm: bool):
        """The IPOPT solver and its iteration callback for these options."""
        key = (repr(options), warm)
        if key not in self._built:
            tr = self.transcription
            built = time.perf_counter()
            callback = _IterationCallback(tr.w.numel(), tr.g.numel(), tr.lbg, tr.ubg)
            ipopt = {**WARM_START, **options.ipopt()} if warm else options.ipopt()  # options win
            opts = {"ipopt": ipopt, "print_time": False, "error_on_fail": False,
                    "iteration_callback": callback, **tr.nlp.solver_options(options.exact_hessian)}
            nlp = {"x": tr.w, "f": tr.objective, "g": tr.g}
            name = "solver_" + "_".join(re.findall(r"[A-Za-z0-9]+", tr.ocp.name))
            self._built[key] = (ca.nlpsol(name, "ipopt", nlp, opts), callback)
            self.build_time_s += time.perf_counter() - built
        return self._built[key]

    def solve(self, guess: Solution | None = None, options: SolverOptions | None = None,
              progress: Callable[[IterationInfo], bool | None] | None = None,
              parameters: dict | None = None) -> Solution:
        """Solve from a guess with the parameters held at `parameters` (name -> value) for
        this solve only; the solution (last iterate on failure)."""
        tr = self.transcription
        options = options or SolverOptions()
        lbw, ubw = tr.bounds(parameters)
        w0 = tr.initial_guess(guess, parameters)
        warm = tr.warm_multipliers(guess) if options.warm_start else None
        before = self.build_time_s
        start = time.perf_counter()
        used, calls = 0, 0   # IPOPT iterations and callback calls so far, over all runs

        def run(run_options: SolverOptions, x0, multipliers, report=progress):
            nonlocal used, calls
            run_options = replace(run_options, max_iter=max(0, int(options.max_iter) - used))
            solver, callback = self._ipopt(run_options, multipliers is not None)
            keep_freed_memory()
            callback.reset(report, iteration=calls, start=start)
            result = solver(x0=x0, lbx=lbw, ubx=ubw, lbg=tr.lbg, ubg=tr.ubg, **(multipliers or {}))
            if callback.error is not None:
                raise callback.error
            stats = solver.stats()
            used, calls = used + int(stats.get("iter_count", 0)), callback.iteration
            return result, stats

        phases = []
        exact_derivatives = options.extra.get("hessian_approximation", "exact") == "exact"
        if options.exact_finish_tol > 0 and exact_derivatives and not options.exact_hessian and tr.nlp.convexified:
            # stopped at IPOPT's acceptable level, not a looser tol: tol also sets how far the
            # barrier parameter falls (to tol / 10), so a loose one leaves complementarity unmet
            switch = {**options.extra, "acceptable_tol": float(options.exact_finish_tol), "acceptable_iter": 1}
            watch = StallWatch(progress, *options.finish_stall) if options.finish_stall else None
            result, stats = run(replace(options, extra=switch), w0, warm, watch or progress)
            stalled = watch is not None and watch.fired is not None
            phases.append(_phase("convexified", {**stats, "return_status": STALLED} if stalled else stats))
            if stats.get("success", False) or stalled:
                point = _dense(result["x"]), {"lam_x0": _dense(result["lam_x"]), "lam_g0": _dense(result["lam_g"])}
                barrier = {**options.extra, "mu_init": float(options.exact_finish_mu_init)}
                result, stats = run(replace(options, exact_hessian=True, extra=barrier), *point)
                phases.append(_phase("exact", stats))
                if not stats.get("success", False):
                    result, stats = run(replace(options, extra=barrier), *point)
                    phases.append(_phase("convexified, resumed", stats))
        else:
            result, stats = run(options, w0, warm)
            if options.exact_hessian and tr.nlp.convexified:
                phases.append(_phase("exact", stats))
        elapsed = time.perf_counter() - start - (self.build_time_s - before)   # solving, not building
        w = np.asarray(result["x"]).ravel()
        sol = tr.to_solution(w)
        sol.objective = float(result["f"])
        sol.iterations = used
        sol.status = str(stats.get("return_status", "unknown"))
        sol.success = bool(stats.get("success", False))
        sol.solve_time_s = elapsed
        sol.meta["ipopt_tol"] = options.tol
        sol.meta["warm_start"] = warm is not None
        sol.meta["build_time_s"] = self.build_time_s - before  # 0 when the solver was already built
        if phases:
            sol.meta["hessian_phases"] = phases
        sol.multipliers = {"layout": tr.layout, "lam_x": np.asarray(result["lam_x"]).ravel(),
                           "lam_g": np.asarray(result["lam_g"]).ravel()}
        return sol


def _dense(values) -> np.ndarray:
    """A CasADi result as a flat numpy array (a call's inputs must be all numpy or all DM)."""
    return np.asarray(values, dtype=float).ravel()


def _phase(hessian: str, stats: dict) -> dict:
    """One IPOPT run of a solve on an NLP with convexified rows, when it finishes with (or is
    asked for) the exact Hessian: which Hessian, the status and iterations."""
    return {"hessian": hessian, "status": str(stats.get("return_status", "unknown")),
            "iterations": int(stats.get("iter_count", 0))}


def solve_transcription(tr: Transcription, guess: Solution | None = None,
                        options: SolverOptions | None = None,
                        progress: Callable[[IterationInfo], bool | None] | None = None,
                        parameters: dict | None = None) -> Solution:
    """Solve one Transcription once (NlpSolver.solve with a solver of its own)."""
    return NlpSolver(tr).solve(guess, options, progress, parameters)


def solve(ocp: OptimalControlProblem, method: Method | None = None, guess: Solution | None = None,
          options: SolverOptions | None = None,
          progress: Callable[[IterationInfo], bool | None] | None = None) -> Solution:
    """Transcribe and solve in one call."""
    return solve_transcription(Transcription(ocp, method or Method()), guess, options, progress)


def require_success(solution: Solution) -> Solution:
    """The solution if it converged, else ConvergenceError carrying its last iterate."""
    if not solution.success:
        raise ConvergenceError(
            f"problem {solution.meta.get('problem', '?')!r} did not converge: IPOPT status "
            f"{solution.status!r} after {solution.iterations} iterations", solution)
    return solution
