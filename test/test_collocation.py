"""The collocation core reaches known answers and converges at the order each scheme promises."""
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from treadgait_ros.collocation import (
    ConvergenceError,
    Method,
    OptimalControlProblem,
    SolverOptions,
    Transcription,
    check_intervals,
    require_success,
    solve,
)
from treadgait_ros.collocation.schemes import make_scheme
from treadgait_ros.collocation.solver import IterationInfo
from treadgait_ros.collocation.stall_watch import StallWatch
from treadgait_ros.errors import InputError

SCHEMES = ["trapezoidal", "hermite-simpson", "radau2", "radau"]


def double_integrator(implicit=False):
    """Move 1 m in 1 s from rest to rest with least integral of u^2: u = 6 - 12 t, J = 12."""
    ocp = OptimalControlProblem("double integrator")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], initial=[0.0, 0.0], final=[1.0, 0.0]))
    u = ocp.add_controls(["u"], -100, 100)
    ocp.set_final_time(1.0)
    ocp.set_der(x, v)
    if implicit:
        ocp.add_implicit_dynamics(ocp.der(v) - u)
    else:
        ocp.set_der(v, u)
    ocp.add_integral_cost(u**2, "effort")
    return ocp


def linear_quadratic():
    """min int_0^1 x^2 + u^2, x' = u, x(0) = 1: x = cosh(1 - t)/cosh(1), J = tanh(1)."""
    ocp = OptimalControlProblem("lq")
    x = ocp.add_states(["x"], initial=1.0)
    u = ocp.add_controls(["u"])
    ocp.set_final_time(1.0)
    ocp.set_der(x, u)
    ocp.add_integral_cost(x**2 + u**2, "cost")
    return ocp


def brachistochrone(x_end=2.0, y_end=-1.0, g=9.81):
    """Fastest slide from (0, 0) to (x_end, y_end) under gravity; free final time."""
    ocp = OptimalControlProblem("brachistochrone")
    x, y, v = ca.vertsplit(ocp.add_states(
        ["x", "y", "v"], initial=[0.0, 0.0, 0.0], final=[x_end, y_end, (-np.inf, np.inf)]))
    th = ocp.add_controls(["theta"], -np.pi, np.pi, guess=-0.5)
    ocp.set_final_time(lower=0.1, upper=5.0, guess=1.0)
    ocp.set_der(ca.vertcat(x, y, v), ca.vertcat(v * ca.cos(th), v * ca.sin(th), -g * ca.sin(th)))
    ocp.add_cost(ocp.tf, "time")
    return ocp


def brachistochrone_time(x_end=2.0, y_end=-1.0, g=9.81):
    """Analytic descent time along the cycloid x = r(p - sin p), y = -r(1 - cos p)."""
    phi = brentq(lambda p: (p - np.sin(p)) / (1 - np.cos(p)) - x_end / -y_end, 1e-3, 2 * np.pi - 1e-3)
    r = -y_end / (1 - np.cos(phi))
    return phi * np.sqrt(r / g)


@pytest.mark.parametrize("scheme", ["hermite-simpson", "radau"])
def test_minimum_effort_double_integrator_exact(scheme):
    sol = require_success(solve(double_integrator(), Method(scheme, 10)))
    t = sol.time
    assert sol.objective == pytest.approx(12.0, rel=1e-8)
    np.testing.assert_allclose(sol["x"], 3 * t**2 - 2 * t**3, atol=1e-8)
    np.testing.assert_allclose(sol["u"], 6 - 12 * t, atol=1e-6)


def test_implicit_dynamics_give_the_explicit_answer():
    explicit = solve(double_integrator(False), Method("hermite-simpson", 10))
    implicit = solve(double_integrator(True), Method("hermite-simpson", 10))
    assert implicit.success and explicit.success
    np.testing.assert_allclose(implicit["x"], explicit["x"], atol=1e-8)
    np.testing.assert_allclose(implicit["der(v)"], explicit["u"], atol=1e-6)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_error_falls_at_the_promised_order(scheme):
    """Objective error of the LQ problem against tanh(1) under mesh refinement."""
    order = make_scheme(scheme).order
    errors = []
    for n in (4, 8, 16):
        sol = require_success(solve(linear_quadratic(), Method(scheme, n), options=SolverOptions(tol=1e-12)))
        errors.append(abs(sol.objective - np.tanh(1.0)))
    observed = np.log2(errors[1] / errors[2])
    assert observed > order - 0.3, f"{scheme}: observed order {observed:.2f}, promised {order}"
    assert errors[2] < errors[1] < errors[0]


@pytest.mark.parametrize("scheme", ["trapezoidal", "hermite-simpson"])
def test_state_error_order_at_nodes(scheme):
    order = make_scheme(scheme).order
    errs = []
    for n in (8, 16):
        sol = solve(linear_quadratic(), Method(scheme, n), options=SolverOptions(tol=1e-12))
        exact = np.cosh(1 - sol.time) / np.cosh(1)
        errs.append(np.max(np.abs(sol["x"] - exact)))
    assert np.log2(errs[0] / errs[1]) > order - 0.3


@pytest.mark.parametrize("scheme", ["hermite-simpson", "radau"])
def test_brachistochrone_free_final_time(scheme):
    sol = require_success(solve(brachistochrone(), Method(scheme, 20)))
    assert sol.duration == pytest.approx(brachistochrone_time(), rel=1e-5)
    assert sol["x"][-1] == pytest.approx(2.0) and sol["y"][-1] == pytest.approx(-1.0)


def test_path_constraint_and_parameter():
    """Speed limit as a path constraint; a free parameter (the travel distance) in the cost."""
    ocp = OptimalControlProblem("limited")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], initial=[0.0, 0.0], final=[(-10, 10), 0.0]))
    u = ocp.add_controls(["u"], -100, 100)
    d = ocp.add_parameters(["d"], 0.5, 2.0, guess=1.0)
    ocp.set_final_time(1.0)
    ocp.set_der(ca.vertcat(x, v), ca.vertcat(v, u))
    ocp.add_path_constraint(v, -np.inf, 1.2, "speed limit")
    ocp.add_boundary_constraint(ocp.at_tf(x) - d, 0.0, 0.0, "reach d")
    ocp.add_integral_cost(u**2, "effort")
    ocp.add_cost(-40 * d, "reward distance")
    sol = require_success(solve(ocp, Method("hermite-simpson", 20)))
    assert sol["v"].max() <= 1.2 + 1e-7
    assert sol["v"].max() == pytest.approx(1.2, abs=1e-6)  # the limit is active
    assert sol["x"][-1] == pytest.approx(sol.parameters["d"], abs=1e-8)
    assert set(sol.costs) == {"effort", "reward distance"}
    assert sum(sol.costs.values()) == pytest.approx(sol.objective, rel=1e-9)


def test_periodicity_pairs_swap_values():
    """x_a(T) = x_b(0) and x_b(T) = x_a(0) on a rotation: a' = b, b' = -a over T = pi/2."""
    ocp = OptimalControlProblem("swap")
    a, b = ca.vertsplit(ocp.add_states(["a", "b"], -2, 2, initial=[(0.5, 0.5), (-2, 2)]))
    u = ocp.add_controls(["u"], -5, 5)
    ocp.set_final_time(np.pi / 2)
    ocp.set_der(ca.vertcat(a, b), ca.vertcat(b, -a + u))
    ocp.add_periodicity([("a", "b"), ("b", "a")])
    ocp.add_integral_cost(u**2, "effort")
    sol = require_success(solve(ocp, Method("hermite-simpson", 20)))
    assert sol["a"][-1] == pytest.approx(sol["b"][0], abs=1e-8)
    assert sol["b"][-1] == pytest.approx(sol["a"][0], abs=1e-8)


def test_guess_from_coarse_solution_on_finer_mesh():
    coarse = require_success(solve(brachistochrone(), Method("hermite-simpson", 8)))
    tr = Transcription(brachistochrone(), Method("radau", 30))
    w0 = tr.initial_guess(coarse)
    guess = tr.to_solution(w0)
    assert guess.duration == pytest.approx(coarse.duration)
    np.testing.assert_allclose(guess["x"], np.interp(guess.time, coarse.time, coarse["x"]), atol=1e-12)
    cold = solve(brachistochrone(), Method("radau", 30))
    warm = solve(brachistochrone(), Method("radau", 30), guess=coarse)
    assert warm.success and cold.success
    assert warm.iterations < cold.iterations
    assert warm.duration == pytest.approx(cold.duration, rel=1e-8)


def test_progress_reports_every_iteration_and_can_stop():
    seen = []
    sol = solve(brachistochrone(), Method("hermite-simpson", 20), progress=seen.append)
    assert sol.success
    assert [i.iteration for i in seen] == list(range(sol.iterations + 1))
    assert seen[-1].infeasibility < 1e-6 < seen[0].infeasibility
    stopped = solve(brachistochrone(), Method("hermite-simpson", 20), progress=lambda i: i.iteration >= 2)
    assert not stopped.success
    assert stopped.iterations == 2
    assert "Stop" in stopped.status


def test_a_failing_progress_report_is_raised_not_swallowed():
    def broken(info, unexpected):  # a report with the wrong signature
        return False

    with pytest.raises(TypeError, match="unexpected"):
        solve(brachistochrone(), Method("hermite-simpson", 20), progress=broken)


def test_failure_keeps_the_last_iterate():
    ocp = OptimalControlProblem("impossible")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], initial=[0.0, 0.0], final=[10.0, 0.0]))
    u = ocp.add_controls(["u"], -1, 1)
    ocp.set_final_time(1.0)
    ocp.set_der(ca.vertcat(x, v), ca.vertcat(v, u))
    ocp.add_integral_cost(u**2)
    sol = solve(ocp, Method("trapezoidal", 10), options=SolverOptions(max_iter=50))
    assert not sol.success
    assert sol.status != "Solve_Succeeded"
    assert np.all(np.isfinite(sol["x"]))
    with pytest.raises(ConvergenceError, match="did not converge") as err:
        require_success(sol)
    assert err.value.solution is sol


def test_a_mesh_beyond_the_machines_memory_is_refused_before_building():
    from treadgait_ros.collocation.transcription import max_intervals

    limit = max_intervals()
    assert limit >= 200   # the gait's 50 and the benchmarks' 80 fit on any machine we run
    assert check_intervals(limit) == limit
    with pytest.raises(InputError, match=f"mesh intervals {limit + 1} exceed .* memory can hold \\({limit}"):
        Method("radau", limit + 1).interval_fractions()


def test_bad_input_names_the_value():
    with pytest.raises(InputError, match="-1"):
        Transcription(double_integrator(), Method("trapezoidal", -1))
    with pytest.raises(InputError, match="0"):
        Transcription(double_integrator(), Method("trapezoidal", 0))
    with pytest.raises(InputError, match="simpsonn"):
        Transcription(double_integrator(), Method("simpsonn", 10))
    ocp = OptimalControlProblem("bad")
    with pytest.raises(InputError, match="contradictory bounds for x"):
        ocp.add_states(["x"], lower=1.0, upper=0.0)
    with pytest.raises(InputError, match="contradictory bounds for y"):
        ocp.add_states(["y"], lower=0.0, upper=1.0, initial=2.0)
    with pytest.raises(InputError, match="final time"):
        ocp.set_final_time(lower=2.0, upper=1.0)
    ocp.add_states(["z"])
    with pytest.raises(InputError, match="without dynamics"):
        Transcription(ocp, Method())


def coupled_problem():
    """Free final time, a parameter, implicit dynamics, a path constraint, and costs that are
    nonlinear in the integrals, the parameter and tf: every coupling the separable NLP handles."""
    ocp = OptimalControlProblem("coupled")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], -5, 5, initial=[0.0, 0.0], final=[1.0, 0.0]))
    u = ocp.add_controls(["u"], -20, 20)
    d = ocp.add_parameters(["d"], 0.5, 2.0, guess=1.0)
    ocp.set_final_time(lower=0.5, upper=3.0, guess=1.0)
    ocp.set_der(x, v)
    ocp.add_implicit_dynamics(ocp.der(v) - u + 0.1 * ca.sin(x) * d)
    ocp.add_path_constraint(v * d, -2.0, 2.0, "speed")
    effort = ocp.integral(u ** 2 + ocp.t * x ** 2, "effort")
    travel = ocp.integral(v * ca.cos(x), "travel")
    ocp.add_cost(effort / (d * ocp.tf) + 0.3 * travel ** 2 + effort * travel, "coupled")
    ocp.add_cost(ocp.at_tf(u) ** 2 * d + (d - 1.2) ** 2, "ends")
    return ocp


@pytest.mark.parametrize("scheme", ["hermite-simpson", "radau"])
def test_separable_derivatives_equal_those_of_the_whole_nlp(scheme):
    """The assembled Jacobian, Hessian of the Lagrangian and gradient equal CasADi's AD of
    the whole NLP expression at random points and multipliers."""
    tr = Transcription(coupled_problem(), Method(scheme, 4), threads=2)
    nlp, w = tr.nlp, tr.nlp.w
    rng = np.random.default_rng(3)
    jac = ca.Function("j", [w], [ca.jacobian(nlp.g, w)])
    for _ in range(3):
        w0, lam, sigma = rng.standard_normal(nlp.nw), rng.standard_normal(nlp.ng), rng.random()
        lag = sigma * nlp.f + ca.dot(ca.DM(lam), nlp.g)
        hess = ca.Function("h", [w], [ca.triu(ca.hessian(lag, w)[0])])
        grad = ca.Function("gf", [w], [ca.gradient(nlp.f, w)])
        _, J = nlp.jac_g(w0, [])
        np.testing.assert_allclose(ca.densify(J), ca.densify(jac(w0)), rtol=1e-12, atol=1e-12)
        H = nlp.hess_lag(w0, [], sigma, lam)
        np.testing.assert_allclose(ca.densify(H), ca.densify(hess(w0)), rtol=1e-11, atol=1e-11)
        _, gf = nlp.grad_f(w0, [])
        np.testing.assert_allclose(gf, grad(w0), rtol=1e-12, atol=1e-12)


def test_separable_solve_equals_whole_nlp_solve():
    """IPOPT with the assembled derivatives takes the same path as with CasADi's own."""
    tr = Transcription(coupled_problem(), Method("radau", 6))
    sol = require_success(solve(coupled_problem(), Method("radau", 6)))
    nlp = tr.nlp
    ref = ca.nlpsol("ref", "ipopt", {"x": nlp.w, "f": nlp.f, "g": nlp.g},
                    {"ipopt": {"print_level": 0, "tol": 1e-8, "sb": "yes"}, "print_time": False})
    out = ref(x0=tr.initial_guess(None), lbx=tr.lbw, ubx=tr.ubw, lbg=tr.lbg, ubg=tr.ubg)
    assert ref.stats()["success"]
    assert sol.iterations == ref.stats()["iter_count"]
    assert sol.objective == pytest.approx(float(out["f"]), rel=1e-9)


@pytest.mark.parametrize("free_time", [False, True])
def test_signal_equals_its_interpolation_in_the_expression(free_time):
    """A tracked signal gives the same NLP as writing its interpolation into the integrand,
    whether the transcription evaluates it per point (fixed tf) or inside the functions."""
    time = np.linspace(0.0, 1.0, 23)
    values = np.sin(3.0 * time) + 0.2 * time ** 2
    results = []
    for as_signal in (True, False):
        ocp = OptimalControlProblem("track")
        x, v = ca.vertsplit(ocp.add_states(["x", "v"], -5, 5, initial=[0.0, 0.0]))
        u = ocp.add_controls(["u"], -50, 50)
        if free_time:
            ocp.set_final_time(lower=0.8, upper=1.0, guess=0.9)
        else:
            ocp.set_final_time(1.0)
        ocp.set_der(ca.vertcat(x, v), ca.vertcat(v, u))
        ref = ocp.add_signal(time, values, "x") if as_signal else \
            ca.pw_lin(ocp.t, ca.DM(time), ca.DM(values))
        ocp.add_integral_cost(100 * (x - ref) ** 2 + 1e-3 * u ** 2 - 10 * ocp.t * x, "track")
        results.append(require_success(solve(ocp, Method("radau", 12))))
    assert results[0].iterations == results[1].iterations
    assert results[0].objective == pytest.approx(results[1].objective, rel=1e-12, abs=1e-12)
    np.testing.assert_allclose(results[0]["x"], results[1]["x"], rtol=0, atol=1e-10)


def bumpy_problem(convexified: bool, convex_integrand: bool = False):
    """The coupled problem's dynamics with an integral cost that is nonconvex in x (cos 3x),
    free final time, or convex (x^2 + u^2) over a fixed time (a free one scales the integrand
    by tf: a bilinear term, indefinite), its Hessian convexified or exact."""
    ocp = OptimalControlProblem("bumpy")
    x, v = ca.vertsplit(ocp.add_states(["x", "v"], -5, 5, initial=[0.0, 0.0], final=[1.0, 0.0]))
    u = ocp.add_controls(["u"], -20, 20)
    if convex_integrand:
        ocp.set_final_time(1.0)
    else:
        ocp.set_final_time(lower=0.5, upper=3.0, guess=1.0)
    ocp.set_der(x, v)
    ocp.add_implicit_dynamics(ocp.der(v) - u + 0.1 * ca.sin(x))
    integrand = x ** 2 + u ** 2 if convex_integrand else ca.cos(3 * x) * (1 + u ** 2) + u ** 2
    ocp.add_cost(ocp.integral(integrand, "bumpy", convexified=convexified) / ocp.tf, "bumpy")
    ocp.add_integral_cost(0.1 * v ** 2, "plain")
    return ocp


def _full(H):
    H = np.asarray(ca.densify(H))
    return np.triu(H) + np.triu(H, 1).T


@pytest.mark.parametrize("convex_integrand", [False, True])
def test_a_convexified_hessian_adds_a_psd_matrix_and_changes_nothing_else(convex_integrand):
    """Convexified minus exact Hessian of the Lagrangian is PSD at random points and
    multipliers (nonzero where the integrand bends the wrong way, zero where it is convex);
    the constraints, their Jacobian and the objective's gradient are the exact problem's."""
    exact = Transcription(bumpy_problem(False, convex_integrand), Method("radau", 4)).nlp
    convex = Transcription(bumpy_problem(True, convex_integrand), Method("radau", 4)).nlp
    rng = np.random.default_rng(7)
    largest = 0.0
    for _ in range(5):
        w0, lam, sigma = 2 * rng.standard_normal(exact.nw), rng.standard_normal(exact.ng), 0.5 + rng.random()
        D = _full(convex.hess_lag(w0, [], sigma, lam)) - _full(exact.hess_lag(w0, [], sigma, lam))
        w = np.linalg.eigvalsh(D)
        assert w.min() > -1e-9 * max(1.0, np.abs(w).max())
        largest = max(largest, w.max())
        for a, b in zip(convex.jac_g(w0, []), exact.jac_g(w0, [])):
            np.testing.assert_array_equal(ca.densify(a), ca.densify(b))
        for a, b in zip(convex.grad_f(w0, []), exact.grad_f(w0, [])):
            np.testing.assert_array_equal(a, b)
    assert (largest < 1e-9) if convex_integrand else (largest > 1.0)


def test_a_convexified_solve_reaches_the_exact_problems_optimum():
    exact = require_success(solve(bumpy_problem(False), Method("radau", 8)))
    convex = require_success(solve(bumpy_problem(True), Method("radau", 8)))
    assert convex.objective == pytest.approx(exact.objective, rel=1e-7)
    np.testing.assert_allclose(convex.states["x"], exact.states["x"], atol=1e-5)


def test_the_exact_hessian_of_a_convexified_nlp_is_the_exact_problems():
    """hess_lag_exact of a convexified NLP (the projected rows' Hessian unprojected) is the
    exact problem's hess_lag at random points and multipliers; an NLP without convexified
    rows has one Hessian."""
    exact = Transcription(bumpy_problem(False), Method("radau", 4)).nlp
    convex = Transcription(bumpy_problem(True), Method("radau", 4)).nlp
    assert convex.convexified and not exact.convexified and exact.hess_lag_exact is exact.hess_lag
    rng = np.random.default_rng(3)
    for _ in range(5):
        w0, lam, sigma = 2 * rng.standard_normal(exact.nw), rng.standard_normal(exact.ng), 0.5 + rng.random()
        reference = _full(exact.hess_lag(w0, [], sigma, lam))
        np.testing.assert_allclose(_full(convex.hess_lag_exact(w0, [], sigma, lam)), reference,
                                   rtol=0, atol=1e-10 * np.abs(reference).max())
        assert np.abs(_full(convex.hess_lag(w0, [], sigma, lam)) - reference).max() > 1e-3


def test_an_exact_finish_reaches_the_optimum_and_says_how():
    """With exact_finish_tol the convexified descent stops at that NLP error and the exact
    Hessian takes its point to `tol`: the exact problem's optimum, the two runs' iterations
    summed and listed; on an NLP without convexified rows the option does nothing."""
    reference = require_success(solve(bumpy_problem(False), Method("radau", 8), options=SolverOptions(tol=1e-10)))
    seen = []
    finished = require_success(solve(bumpy_problem(True), Method("radau", 8),
                                     options=SolverOptions(tol=1e-10, exact_finish_tol=1e-2),
                                     progress=lambda info: seen.append(info.iteration)))
    assert finished.objective == pytest.approx(reference.objective, rel=1e-8)
    np.testing.assert_allclose(finished.states["x"], reference.states["x"], atol=1e-6)
    phases = finished.meta["hessian_phases"]
    assert [p["hessian"] for p in phases] == ["convexified", "exact"]
    assert phases[0]["status"] == "Solved_To_Acceptable_Level" and phases[1]["status"] == "Solve_Succeeded"
    assert finished.iterations == sum(p["iterations"] for p in phases) and phases[1]["iterations"] >= 1
    assert seen == sorted(seen) and len(seen) == len(set(seen))   # one count over both runs
    plain = solve(bumpy_problem(False), Method("radau", 8), options=SolverOptions(tol=1e-10, exact_finish_tol=1e-2))
    assert "hessian_phases" not in plain.meta and plain.iterations == reference.iterations


def test_a_stalled_convexified_descent_hands_over_to_the_exact_finish():
    """finish_stall = (iterations, feasibility): once the convexified descent's lowest feasible
    objective has not fallen for that many iterations it stops there (Stopped_Stalled), before
    its NLP error reaches exact_finish_tol, and the exact Hessian takes its point to the exact
    problem's optimum; without it the same descent runs on to that NLP error."""
    reference = require_success(solve(bumpy_problem(False), Method("radau", 8), options=SolverOptions(tol=1e-10)))
    options = SolverOptions(tol=1e-10, exact_finish_tol=1e-9)
    plain = require_success(solve(bumpy_problem(True), Method("radau", 8), options=options))
    stalled = require_success(solve(bumpy_problem(True), Method("radau", 8),
                                    options=replace(options, finish_stall=(2, 1e-6, 1e-4))))
    first, last = stalled.meta["hessian_phases"]
    assert first == {**first, "hessian": "convexified", "status": "Stopped_Stalled"}
    assert last == {**last, "hessian": "exact", "status": "Solve_Succeeded"}
    assert first["iterations"] < plain.meta["hessian_phases"][0]["iterations"]
    assert plain.meta["hessian_phases"][0]["status"] == "Solved_To_Acceptable_Level"
    assert stalled.objective == pytest.approx(reference.objective, rel=1e-8)
    np.testing.assert_allclose(stalled.states["x"], reference.states["x"], atol=1e-6)


def test_a_stall_counts_only_the_iterates_within_its_feasibility():
    """StallWatch(iterations, feasibility, relative): a descent cycling at a constraint
    violation of 5e-4 with its objective flat stalls once the violation counts as feasible (the
    warm hand-over's exact_finish_tolerance, 2e-3) and never at constraint_tolerance (1e-4). A
    crawl, its objective falling 3e-4 of itself every 100 iterations, goes on where a fall of
    1e-4 is progress and stalls where progress takes 1e-3 (the warm hand-over's warm_stall_fall)."""
    def cycle(watch, fall_per_iteration=0.0):
        for k in range(400):
            flat = 1.0 + 1e-3 * (k % 7) / 7
            info = IterationInfo(k, flat - fall_per_iteration * k, 5e-4 if k % 3 else 3e-3, 0.0)
            if watch(info):
                return k
        return None

    assert cycle(StallWatch(None, 100, 2e-3)) == 107   # 100 after the lowest feasible objective, at iteration 7
    assert cycle(StallWatch(None, 100, 1e-4)) is None
    assert cycle(StallWatch(None, 100, 2e-3), fall_per_iteration=3e-6) is None
    assert 100 <= cycle(StallWatch(None, 100, 2e-3, 1e-3), fall_per_iteration=3e-6) < 150


def test_an_exact_finish_keeps_to_the_iteration_limit_and_falls_back():
    """A finish that fails (here: out of iterations) hands the point back to the convexified
    descent, within the same iteration limit; the last run's status is the solve's."""
    first = solve(bumpy_problem(True), Method("radau", 8), options=SolverOptions(tol=1e-10, exact_finish_tol=1e-2))
    limit = first.meta["hessian_phases"][0]["iterations"] + 1
    out = solve(bumpy_problem(True), Method("radau", 8),
                options=SolverOptions(tol=1e-10, exact_finish_tol=1e-2, max_iter=limit))
    phases = out.meta["hessian_phases"]
    assert [p["hessian"] for p in phases] == ["convexified", "exact", "convexified, resumed"]
    assert out.iterations == limit and not out.success and out.status == "Maximum_Iterations_Exceeded"
    with pytest.raises(InputError, match="exact_finish_tol must be 0 .*-1"):
        SolverOptions(exact_finish_tol=-1).ipopt()
