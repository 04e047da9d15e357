"""The solve strategy on a coarse mesh: the chosen optimum is the lowest converged start, the
evidence is complete, the answer is deterministic, and cold treadmill and cold overground
predictions reach the same optimum."""
import re

import numpy as np
import pytest

from conftest import COARSE_INTERVALS, COARSE_SPEED
from treadgait_ros.metrics.gait_cycle import ANGLES, curve_rmse
from treadgait_ros.problems.gait_cycle import perturbed, reference_guess
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.gait_prediction import GaitPredictor, solver_options, to_surface
from treadgait_ros.problems.gait_structure import gait_structure
from treadgait_ros.models.naming import value_path
from treadgait_ros.problems.surface import Surface
from treadgait_ros.collocation import Solution
from treadgait_ros.collocation.solver import IterationInfo
from treadgait_ros.collocation.stall_watch import STALL_RELATIVE, Stall
from treadgait_ros.problems.gait_strategy import (COLD_ORIGINS, STALLED, StallWatch, check_starts, coarse_corrected,
                                                  first_starts, origin)
from treadgait_ros.errors import InputError
from treadgait_ros.models.paths import SWITCH_WIDTH
from treadgait_ros.planning.cache import model_id
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.settings import default_parameters


MANY_STARTS = ("reference_limited_memory", "tracking_limited_memory", "tracking", "reference",
               "perturbed_limited_memory", "perturbed_limited_memory")


@pytest.fixture(scope="module")
def many_starts(paper_gait):
    """(settings, result): the coarse treadmill prediction of the paper's problem from four cold
    starts. The defaults' tracking does not converge on 8 intervals (1500 iterations, where it
    takes 110 with 0.05 rad ramps, 260 with the paper's bounds and 89 on the 20 intervals cold
    starts are solved on; README, known limits)."""
    settings, model, _ = paper_gait
    settings = settings.with_overrides(starts=MANY_STARTS)
    return settings, GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED))


def test_chosen_start_is_the_lowest_converged(many_starts):
    settings, result = many_starts
    m = result.measures
    assert [s["start"] for s in m["starts"]] == list(MANY_STARTS)
    converged = [s for s in m["starts"] if s["converged"]]
    assert m["starts_converged"] == len(converged) >= 1
    best = min(converged, key=lambda s: s["objective"])
    assert m["chosen_start"] == best["start"] and m["starts"][m["chosen_index"]] == best
    assert m["objective"] == best["objective"]
    assert m["objective_range"] == [best["objective"], max(s["objective"] for s in converged)]
    assert m["max_joint_rmse_to_chosen_deg"] >= 0.0
    assert m["iterations"] == sum(p["iterations"] for p in best["phases"])
    limited = [s for s in m["starts"] if s["start"].endswith("limited_memory")]
    assert all([p["phase"] for p in s["phases"]][:2] == ["limited-memory", "exact Hessian"]
               for s in limited)
    assert all(s["phases"][0]["iterations"] <= settings.limited_memory_iterations for s in limited)
    # the chosen start, solved overground, is polished in the treadmill frame as its last phase
    assert m["solve_frame"] == "overground"
    assert m["starts"][m["chosen_index"]]["phases"][-1]["phase"] == "treadmill frame"
    # the k-th perturbed start draws from seed + k: two different starts
    perturbed = [s for s in m["starts"] if s["start"].startswith("perturbed")]
    assert [s["seed"] for s in perturbed] == [settings.seed, settings.seed + 1]
    assert all("seed" not in s for s in m["starts"] if not s["start"].startswith("perturbed"))
    # a start from the tracking solution pays the tracking, and the result carries it
    assert m["tracking_converged"] and result.tracking is not None


def test_starts_from_the_reference_need_no_tracking(coarse_gait):
    """The default cold start begins at the reference motion itself: no tracking is solved."""
    settings, _, result = coarse_gait
    assert settings.starts == ("reference_limited_memory",)
    assert result.tracking is None and "tracking_iterations" not in result.measures
    assert result.measures["chosen_start"] == "reference_limited_memory"


@pytest.fixture(scope="module")
def cold_overground(coarse_gait):
    settings, model, _ = coarse_gait
    return GaitPredictor(model, settings).predict(Surface("overground", COARSE_SPEED))


def test_cold_treadmill_and_cold_overground_reach_the_same_optimum(coarse_gait, cold_overground):
    """Same strategy, same start (the tracking solution, moved into each frame): one problem
    seen from two frames, so one optimum (the issue's bar: 0.5 % and 0.5 deg)."""
    _, model, tm = coarse_gait
    og = cold_overground
    assert og.measures["converged"]
    assert og.measures["chosen_start"] == tm.measures["chosen_start"]
    assert og.measures["objective"] == pytest.approx(tm.measures["objective"], rel=5e-3)
    d = curve_rmse(model, tm, og)
    assert max(d[a] for a in ANGLES) < 0.5, d


FINE_INTERVALS = 2 * COARSE_INTERVALS


@pytest.fixture(scope="module")
def refined(coarse_gait):
    """(settings, result): the cold treadmill prediction on FINE_INTERVALS intervals, its start
    searched on the COARSE_INTERVALS mesh and refined."""
    settings, model, _ = coarse_gait
    settings = settings.with_overrides(intervals=FINE_INTERVALS, coarse_intervals=COARSE_INTERVALS)
    return settings, GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED))


def test_a_start_searched_on_a_coarse_mesh_ends_at_an_optimum_of_the_fine_one(refined):
    """The coarse start's phases, then one refining phase on the fine mesh: the result lives
    on the fine mesh and is a KKT point of its problem (solved again from itself with its
    multipliers, IPOPT accepts it in at most one iteration)."""
    settings, result = refined
    m = result.measures
    assert m["converged"], m["status"]
    assert [p["phase"] for p in m["starts"][0]["phases"]] == [
        "limited-memory", "exact Hessian", f"refined to {FINE_INTERVALS} intervals", "treadmill frame"]
    assert result.half.meta["intervals"] == FINE_INTERVALS
    assert m["iterations"] == sum(p["iterations"] for p in m["starts"][0]["phases"])
    assert result.tracking is None
    predictor = GaitPredictor(settings.load_model(), settings)
    again = predictor.problem("predictive", "treadmill").solve(result.surface, result.half, predictor.options)
    assert again.success and again.iterations <= 1
    assert again.objective == pytest.approx(m["objective"], rel=1e-6)


def test_the_refined_optimum_is_no_costlier_than_the_direct_one(coarse_gait, refined):
    """The speed-up keeps the optimum: the same start solved on the fine mesh directly ends no
    more than 1 % below the refined one (the optimum issue's bar)."""
    settings, result = refined
    _, model, _ = coarse_gait
    direct = GaitPredictor(model, settings.with_overrides(coarse_intervals=0)).predict(
        Surface("treadmill", COARSE_SPEED))
    assert direct.measures["converged"]
    assert "refined" not in " ".join(p["phase"] for p in direct.measures["starts"][0]["phases"])
    assert result.measures["objective"] <= 1.01 * direct.measures["objective"]


def _watched(watch, iterates):
    """The iteration at which `watch` asks IPOPT to stop over (objective, infeasibility) iterates, or None."""
    for k, (objective, infeasibility) in enumerate(iterates):
        if watch(IterationInfo(k, objective, infeasibility, 0.0)):
            return k
    return None


def test_the_stall_watch_stops_a_cycle_and_not_a_descent():
    """A descent falling by 0.1 % an iteration is never stopped; a cycle within 0.05 % of its
    lowest, infeasible every third iterate, is stopped `iterations` after its last real fall,
    at a feasible iterate; the caller's own stop still stops it."""
    descent = [(1.0 - 1e-3 * k, 1e-6) for k in range(300)]
    assert _watched(StallWatch(None, 20, 1e-4), descent) is None
    creeping = [(1.0 - 5e-5 * k, 1e-6) for k in range(300)]   # half the threshold an iteration: it adds up
    assert _watched(StallWatch(None, 20, 1e-4), creeping) is None
    cycle = descent[:10] + [(0.991 + 5e-4 * (k % 2), 1e-3 if k % 3 == 0 else 1e-6) for k in range(200)]
    watch = StallWatch(None, 20, 1e-4)
    stopped = _watched(watch, cycle)
    assert stopped is not None and stopped == watch.fired and 29 <= stopped <= 31
    assert cycle[stopped][1] <= 1e-4
    assert _watched(StallWatch(lambda info: info.iteration == 5, 20, 1e-4), descent) == 5
    assert _watched(StallWatch(None, 20, 1e-4), [(1.0, 1e-3)] * 100) is None   # never feasible: never stalled


def test_the_settings_name_each_stall():
    """A cold start's coarse search stalls at constraint_tolerance and the fixed fall of
    STALL_RELATIVE; a warm descent at exact_finish_tolerance (where it hands over anyway) and a
    fall of warm_stall_fall; 0 iterations turn a stall off."""
    settings = load_gait_settings()
    assert settings.warm_stall == Stall(settings.warm_stall_iterations, settings.exact_finish_tolerance,
                                        settings.warm_stall_fall)
    assert settings.coarse_stall == Stall(settings.coarse_stall_iterations, settings.constraint_tolerance,
                                          STALL_RELATIVE)
    params = default_parameters("gait.yaml", "treadgait_gait")
    params["strategy"] = {**params["strategy"], "warm_stall_iterations": 0, "coarse_stall_iterations": 0}
    off = load_gait_settings(params)
    assert off.warm_stall is None and off.coarse_stall is None


def test_a_stalled_coarse_search_is_refined_to_the_fine_optimum(coarse_gait, refined):
    """Asked for a tolerance of 1e-11, the coarse search's objective stops falling long before
    its NLP error does: the stall stop (5 iterations) ends it (Stopped_Stalled) and the
    refinement on the fine mesh still converges, to the optimum of the default tolerance
    (within 1 %)."""
    settings, result = refined
    _, model, _ = coarse_gait
    stalled = GaitPredictor(model, settings.with_overrides(tolerance=1e-11, coarse_stall_iterations=5)).predict(
        Surface("treadmill", COARSE_SPEED))
    phases = stalled.measures["starts"][0]["phases"]
    assert [(p["phase"], p["status"]) for p in phases][1] == ("exact Hessian", STALLED)
    assert phases[1]["iterations"] < settings.max_iterations
    assert stalled.measures["converged"], stalled.measures["status"]
    assert stalled.measures["objective"] == pytest.approx(result.measures["objective"], rel=1e-2)


def test_perturbed_starts_are_seeded(coarse_gait):
    """The same seed gives the same perturbed start, another seed another; the offsets are
    smooth, of about the configured rms, and leave the forward translation alone."""
    settings, model, _ = coarse_gait
    predictor = GaitPredictor(model, settings)
    base = reference_guess(model, predictor.reference, predictor.structure, treadmill=True)
    amplitude = np.deg2rad(settings.perturbation_deg)
    a, b, c = (perturbed(base, model, predictor.structure, np.random.default_rng(s), amplitude)
               for s in (7, 7, 8))
    hip = value_path(model, "hip_flexion_r")
    np.testing.assert_array_equal(a[hip], b[hip])
    assert not np.array_equal(a[hip], c[hip])
    forward = value_path(model, predictor.structure.forward_coordinate)
    np.testing.assert_array_equal(a[forward], base[forward])
    offsets = np.array([a[value_path(model, n)] - base[value_path(model, n)]
                        for n in ("hip_flexion_r", "hip_flexion_l", "knee_angle_r", "knee_angle_l",
                                  "ankle_angle_r", "ankle_angle_l", "lumbar", "pelvis_tilt")])
    assert 0.2 * amplitude < np.sqrt(np.mean(offsets ** 2)) < 3.0 * amplitude


def test_same_inputs_same_answer(coarse_gait):
    """Nothing is random: a second predictor from the same guess gives the same bits."""
    settings, model, base = coarse_gait
    a = GaitPredictor(model, settings).predict(Surface("treadmill", 1.1), base.half)
    b = GaitPredictor(model, settings).predict(Surface("treadmill", 1.1), base.half)
    assert a.measures["objective"] == b.measures["objective"]
    for name in a.half.states:
        np.testing.assert_array_equal(a.half[name], b.half[name])


def test_bad_strategies_are_refused():
    with pytest.raises(InputError, match="unknown start 'random'"):
        check_starts(["tracking", "random"])
    with pytest.raises(InputError, match="at least one start"):
        check_starts([])
    with pytest.raises(InputError, match="start 'guess_limited_memory' begins at 'guess'"):
        check_starts(["reference", "guess_limited_memory"], origins=COLD_ORIGINS)
    assert origin("tracking_limited_memory") == "tracking" and origin("reference") == "reference"
    with pytest.raises(InputError, match="from 1 to 2.*got 3"):
        first_starts(("tracking", "guess"), 3)
    with pytest.raises(InputError, match="got 0"):
        first_starts(("tracking", "guess"), 0)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("limited_memory_iterations", 0, "limited_memory_iterations must be a positive integer, got 0"),
    ("limited_memory_iterations", 150.5, "limited_memory_iterations must be a positive integer, got 150.5"),
    ("split_steps", 1.5, "strategy.split_steps must be a positive integer, got 1.5"),
    ("seed", 0.5, "strategy.seed must be a non-negative integer, got 0.5"),
    ("solve_frame", "moon", "solve_frame must be 'treadmill' or 'overground', got 'moon'"),
    ("starts", ["tracking", "dice"], "unknown start 'dice'"),
    ("starts", ["guess"], "strategy.starts: start 'guess' begins at 'guess'"),
    ("seed", -1, "strategy.seed must be a non-negative integer, got -1"),
    ("perturbation_deg", 0.0, "strategy.perturbation_deg must be positive, got 0.0"),
    ("polish_mu_init", 1.5, "strategy.polish_mu_init must be in (0, 1), got 1.5"),
    ("coarse_intervals", -1, "strategy.coarse_intervals must be a non-negative integer, got -1"),
    ("coarse_stall_iterations", 2.5, "strategy.coarse_stall_iterations must be a non-negative integer, got 2.5"),
    ("warm_coarse_intervals", 2.5, "strategy.warm_coarse_intervals must be a non-negative integer, got 2.5"),
    ("warm_stall_iterations", -1, "strategy.warm_stall_iterations must be a non-negative integer, got -1"),
    ("warm_stall_fall", 0.0, "strategy.warm_stall_fall must be in (0, 1), got 0.0"),
    ("coarse_intervals", "20", "strategy.coarse_intervals must be a non-negative integer, got '20'"),
    ("refine_mu_init", 0.0, "strategy.refine_mu_init must be in (0, 1), got 0.0"),
    ("transition_mu_init", 1.0, "strategy.transition_mu_init must be in (0, 1), got 1.0"),
    ("exact_finish_tolerance", -1e-3, "strategy.exact_finish_tolerance must be 0 (off) or above tolerance (0.0001), "
     "got -0.001"),
    ("exact_finish_tolerance", 1e-5, "strategy.exact_finish_tolerance must be 0 (off) or above tolerance (0.0001), "
     "got 1e-05"),
])
def test_bad_strategy_settings_name_the_value(field, value, message):
    params = default_parameters("gait.yaml", "treadgait_gait")
    params["strategy"] = {**params["strategy"], field: value}
    with pytest.raises(InputError, match=re.escape(message)):
        load_gait_settings(params)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("acceptable_tolerance", 1e-5, "acceptable_tolerance must be 0 (off) or above tolerance (0.0001), got 1e-05"),
    ("acceptable_tolerance", -1.0, "acceptable_tolerance must be 0 (off) or above tolerance"),
    ("acceptable_iterations", 0, "acceptable_iterations must be a positive integer, got 0"),
    ("acceptable_iterations", 2.5, "acceptable_iterations must be a positive integer, got 2.5"),
])
def test_bad_acceptable_levels_name_the_value(field, value, message):
    params = {**default_parameters("gait.yaml", "treadgait_gait"), field: value}
    with pytest.raises(InputError, match=re.escape(message)):
        load_gait_settings(params)


def test_a_moved_guess_says_which_frame_it_is_in(coarse_gait):
    """to_surface records the surface it moved a guess to, so moving it again shifts it only by
    the difference of belt velocities (a treadmill optimum -> ground -> ground -> belt again)."""
    _, model, base = coarse_gait
    structure = gait_structure(model)
    forward = value_path(model, structure.forward_coordinate)
    ground = to_surface(base.half, model, structure, Surface("overground", COARSE_SPEED))
    assert ground.meta["surface"] == "overground" and ground.meta["belt_velocity_mps"] == 0.0
    again = to_surface(ground, model, structure, Surface("overground", COARSE_SPEED))
    np.testing.assert_array_equal(again[forward], ground[forward])
    back = to_surface(again, model, structure, Surface("treadmill", COARSE_SPEED))
    np.testing.assert_allclose(back[forward], base.half[forward], atol=1e-12)
    assert back.meta["belt_velocity_mps"] == -COARSE_SPEED


def test_a_guess_at_another_speed_is_time_scaled_so_the_stance_foot_moves_with_the_new_belt(coarse_gait):
    """A treadmill optimum at v0 moved to v1: the same foot placement walked in v0/v1 of the
    time, so the heel of a foot on the belt moves at the new belt velocity (no slip), the
    average speed over the ground stays 0, accelerations scale by (v1/v0)^2, and the
    multipliers travel with it."""
    _, model, base = coarse_gait
    structure = gait_structure(model)
    v1 = COARSE_SPEED * 1.3
    moved = to_surface(base.half, model, structure, Surface("treadmill", v1))
    factor = COARSE_SPEED / v1
    assert moved.duration == pytest.approx(base.half.duration * factor, rel=1e-12)
    assert moved.meta["speed_mps"] == v1 and moved.meta["belt_velocity_mps"] == -v1
    assert moved.multipliers and np.array_equal(moved.multipliers["lam_g"], base.half.multipliers["lam_g"])
    for name in model.coordinate_names:
        np.testing.assert_array_equal(moved[value_path(model, name)], base.half[value_path(model, name)])
    accelerations = [n for n in base.half.derivatives]
    assert accelerations
    for n in accelerations:
        np.testing.assert_allclose(moved.derivatives[n], base.half.derivatives[n] / factor**2, rtol=1e-12)
    heels = {}
    for guess in (base.half, moved):
        q = np.array([guess[value_path(model, c)] for c in model.coordinate_names])
        centres = np.asarray(model.contact_sphere_centres.map(guess.time.size)(q))
        heel = centres[0].reshape(guess.time.size, model.n_contacts)[:, structure.heel_contacts["r"]]
        heels[id(guess)] = np.gradient(heel, guess.time)
    # the right heel on the belt in the base optimum (moving backwards with it) ...
    on_belt = np.abs(heels[id(base.half)] + COARSE_SPEED) < 0.05 * COARSE_SPEED
    assert on_belt.sum() >= 3
    # ... moves with the new belt in the moved guess
    np.testing.assert_allclose(heels[id(moved)][on_belt], heels[id(base.half)][on_belt] / factor, rtol=1e-9)
    assert np.all(np.abs(heels[id(moved)][on_belt] + v1) < 0.05 * v1)


def test_a_guess_without_its_multipliers_descends_to_the_optimum_its_multipliers_lead_to(coarse_gait):
    """A neighbour's optimum whose multipliers do not fit (another mesh, model edit or layout)
    is kept where it is and descends from the small barrier (gait_strategy.near_start): on 8
    intervals from 1.0 to 1.3 m/s it reaches the optimum the same guess reaches with its
    multipliers (IPOPT's defaults left it for one 34 % costlier, 2026-12-21)."""
    settings, model, base = coarse_gait
    predictor = GaitPredictor(model, settings)
    surface = Surface("treadmill", COARSE_SPEED * 1.3)
    with_multipliers = predictor.predict(surface, base.half)
    stripped = base.half.interpolate(base.half.time)
    stripped.meta, stripped.multipliers = dict(base.half.meta), {}
    without = predictor.predict(surface, stripped)
    assert with_multipliers.measures["converged"] and without.measures["converged"]
    assert without.measures["objective"] == pytest.approx(with_multipliers.measures["objective"], rel=5e-3)



def test_an_acceptable_level_stops_a_descent_earlier_near_the_optimum(paper_gait):
    """acceptable_tolerance hands IPOPT its acceptable_* options (0: none): a warm descent of the
    paper's problem (1.0 -> 1.3 m/s, 8 intervals, tolerance 1e-8) stops at
    "Solved_To_Acceptable_Level", a success, once its NLP error has stayed under 1e-3 for 2
    iterations with the constraints within constraint_tolerance: in fewer iterations than the
    full solve, at nearly its optimum."""
    settings, model, base = paper_gait
    surface = Surface("treadmill", COARSE_SPEED * 1.3)
    tight = settings.with_overrides(warm_coarse_intervals=0, tolerance=1e-8)
    full = GaitPredictor(model, tight).predict(surface, base.half)
    predictor = GaitPredictor(model, tight.with_overrides(acceptable_tolerance=1e-3, acceptable_iterations=2))
    assert predictor.options.extra["acceptable_constr_viol_tol"] == settings.constraint_tolerance
    assert "acceptable_tol" not in GaitPredictor(model, settings).options.extra   # off in paper_gait.yaml
    assert solver_options(load_gait_settings()).extra["acceptable_tol"] == 2e-3   # the defaults' level
    early = predictor.predict(surface, base.half)
    assert full.measures["starts"][0]["phases"][0]["status"] == "Solve_Succeeded"
    assert early.measures["starts"][0]["phases"][0]["status"] == "Solved_To_Acceptable_Level"
    assert early.measures["converged"]
    assert early.measures["iterations"] < full.measures["iterations"]
    assert early.measures["objective"] == pytest.approx(full.measures["objective"], rel=1e-3)


def test_a_coarse_correction_adds_the_coarse_change_in_normalized_time():
    """coarse_corrected: fine + (after - before), each sampled at fine's normalized times; the
    duration changes by the coarse one's change; fine's multipliers and meta stay."""
    t = np.linspace(0.0, 0.5, 7)
    fine = Solution(time=t, states={"x": np.sin(t)}, controls={"u": t}, derivatives={"xdot": np.cos(t)},
                    meta={"speed_mps": 1.3}, multipliers={"layout": "L", "lam_g": np.ones(3)})
    tc = np.linspace(0.0, 0.4, 3)
    before = Solution(time=tc, states={"x": np.array([0.0, 1.0, 0.0])}, controls={"u": np.zeros(3)},
                      derivatives={"xdot": np.zeros(3)})
    after = Solution(time=np.linspace(0.0, 0.45, 3), states={"x": np.array([0.5, 1.0, 0.5])},
                     controls={"u": np.full(3, 2.0)}, derivatives={"xdot": np.zeros(3)})
    out = coarse_corrected(fine, before, after)
    tau = t / 0.5
    change = np.interp(tau, [0, 0.5, 1], [0.5, 1.0, 0.5]) - np.interp(tau, [0, 0.5, 1], [0.0, 1.0, 0.0])
    np.testing.assert_allclose(out["x"], np.sin(t) + change, atol=1e-15)
    np.testing.assert_allclose(out["u"], t + 2.0, atol=1e-15)
    np.testing.assert_allclose(out["xdot"], np.cos(t), atol=1e-15)
    assert out.duration == pytest.approx(0.5 + 0.05, rel=1e-12)
    assert out.multipliers["layout"] == "L" and out.meta == {"speed_mps": 1.3}
    np.testing.assert_array_equal(fine["x"], np.sin(t))   # fine itself untouched


@pytest.fixture(scope="module")
def two_level(paper_gait):
    """(plain, two-level results, settings): on FINE_INTERVALS intervals, the cold prediction
    at COARSE_SPEED (which carries its optimum on COARSE_INTERVALS) and the warm ones from it
    at 1.3 times that speed, with and without the two-level start; on the paper's problem, the
    one whose settings (config/paper_gait.yaml) turn two-level warm starts on."""
    settings, model, _ = paper_gait
    settings = settings.with_overrides(intervals=FINE_INTERVALS, warm_coarse_intervals=COARSE_INTERVALS)
    predictor = GaitPredictor(model, settings)
    cold = predictor.predict(Surface("treadmill", COARSE_SPEED))
    surface = Surface("treadmill", COARSE_SPEED * 1.3)
    two = predictor.predict(surface, cold.half)
    plain_guess = cold.half.interpolate(cold.half.time)
    plain_guess.meta, plain_guess.multipliers = dict(cold.half.meta), dict(cold.half.multipliers)
    plain = predictor.predict(surface, plain_guess)   # no coarse counterpart: one level
    return cold, plain, two


def test_every_result_carries_its_optimum_on_the_warm_start_mesh(two_level):
    """With warm_coarse_intervals set, a cold result's half cycle carries its optimum on that
    mesh (converged, with its multipliers, in the result's frame), and the measures say so."""
    cold, _, two = two_level
    for result in (cold, two):
        coarse = result.half.coarse
        assert coarse is not None and coarse.success
        assert coarse.meta["intervals"] == COARSE_INTERVALS
        assert coarse.meta["surface"] == "treadmill" and coarse.meta["speed_mps"] == result.surface.speed
        assert coarse.multipliers["lam_g"].size > 0
        assert result.measures["coarse_counterpart"]["intervals"] == COARSE_INTERVALS


def test_a_two_level_warm_start_reaches_the_one_level_optimum(two_level):
    """The warm start from a guess with its coarse counterpart descends on the coarse mesh
    first, then on the full one from the corrected guess, and ends at the optimum the one-level
    warm start reaches (within 0.5 %); its iterations count both levels."""
    _, plain, two = two_level
    assert plain.measures["converged"] and two.measures["converged"]
    phases = two.measures["starts"][0]["phases"]
    assert [p["phase"] for p in phases] == [f"coarse warm ({COARSE_INTERVALS} intervals)", "exact Hessian",
                                            "treadmill frame"]
    assert two.measures["iterations"] == sum(p["iterations"] for p in phases)
    assert [p["phase"] for p in plain.measures["starts"][0]["phases"]] == ["exact Hessian", "treadmill frame"]
    assert two.measures["objective"] == pytest.approx(plain.measures["objective"], rel=5e-3)

def test_the_conditional_switch_width_is_the_models(coarse_gait):
    """conditional_switch_width (config/gait.yaml) is the ramp the service's model is built
    with and part of the model's name (unless it is the models' own, paths.SWITCH_WIDTH); a
    model of another width is refused by the predictor with both values; a width that is not
    positive names itself."""
    settings, model, _ = coarse_gait
    width = settings.conditional_switch_width
    unedited = settings.with_overrides(model_edits=())   # ids without the default edits' suffix
    wide = GaitService(unedited.with_overrides(conditional_switch_width=0.2))
    assert wide.model.switch_width == 0.2 and {w for *_, w in wide.model.conditional_switches()} == {0.2}
    default = GaitService(settings, model=model)
    assert wide.model_id == model_id(settings.model_file) + "+switch@0.2"
    assert default.model_id == model_id(settings.model_file, model.edits, width)
    assert GaitService(unedited.with_overrides(conditional_switch_width=SWITCH_WIDTH)).model_id == \
        model_id(settings.model_file)
    assert default.with_settings(conditional_switch_width=0.2).model.switch_width == 0.2
    with pytest.raises(InputError, match=re.escape(f"ramp over {width!r}, the settings' conditional_switch_width is 0.2")):
        GaitPredictor(model, settings.with_overrides(conditional_switch_width=0.2))
    params = default_parameters("gait.yaml", "treadgait_gait")
    with pytest.raises(InputError, match=re.escape("conditional_switch_width must be positive, got 0.0")):
        load_gait_settings({**params, "conditional_switch_width": 0.0})


def test_an_exact_finish_ends_a_convexified_prediction_that_otherwise_cycles(paper_gait):
    """With a convexified metabolic term (weight 0.1) on the paper's problem (effort alone,
    Moco's bounds, no acceptable level), the warm prediction at 1.1 m/s cycles
    near its optimum: the convexified descent alone had not converged after 1500 iterations
    (2026-12-21). With exact_finish_tolerance 1e-2 it stops at that NLP error and the exact
    Hessian finishes (measured: 92 + 48 iterations): it converges, its phases list both IPOPT
    runs (the polish in the treadmill frame the exact one alone), and the descent alone, given
    twice its iterations, has not converged."""
    settings, model, base = paper_gait
    metabolic = settings.with_overrides(cost_weights={**settings.cost_weights, "metabolic_energy": 0.1})
    finished = GaitPredictor(model, metabolic.with_overrides(exact_finish_tolerance=1e-2)).predict(
        Surface("treadmill", 1.1), base.half)
    assert finished.measures["converged"], finished.measures["status"]
    runs = finished.measures["starts"][0]["phases"][0]["hessian_phases"]
    assert [(r["hessian"], r["status"]) for r in runs] == [("convexified", "Solved_To_Acceptable_Level"),
                                                          ("exact", "Solve_Succeeded")]
    polish = finished.measures["starts"][0]["phases"][-1]   # the optimum moved onto the belt: exact Newton steps
    assert polish["phase"] == "treadmill frame" and [r["hessian"] for r in polish["hessian_phases"]] == ["exact"]
    alone = GaitPredictor(model, metabolic.with_overrides(exact_finish_tolerance=0.0,
                                                          max_iterations=2 * finished.measures["iterations"])).predict(
        Surface("treadmill", 1.1), base.half)
    assert not alone.measures["converged"]
    assert all("hessian_phases" not in p for p in alone.measures["starts"][0]["phases"])
    assert alone.measures["objective"] == pytest.approx(finished.measures["objective"], rel=2e-2)
