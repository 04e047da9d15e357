"""Planning library without ROS: solution cache (keys, atomic writes), solver worker, playback."""
from __future__ import annotations

import json
import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from treadgait_ros.models import ModelEdits
from treadgait_ros.errors import InputError
from treadgait_ros.planning import (GaitPlayback, GaitService, SolutionCache, SolveWorker, cache_key, model_id,
                                    plan_from_result, speed_key, surface_key)
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.surface import Surface, SurfaceKind
from treadgait_ros.models.naming import value_path
from treadgait_ros.visualization import rest_configuration

SPEED = 1.0
INTERVALS = 8


@pytest.fixture(scope="module")
def solved(coarse_gait):
    """(settings, model, GaitResult at SPEED m/s on INTERVALS mesh intervals)."""
    assert coarse_gait[2].surface.speed == SPEED and coarse_gait[0].intervals == INTERVALS
    return coarse_gait


def test_key_changes_with_settings_edits_and_model_content_not_with_speed_limits(tmp_path):
    settings = load_gait_settings().with_overrides(intervals=INTERVALS)
    base = cache_key(settings)
    assert cache_key(settings.with_overrides(speed_limits=(0.2, 3.0))) == base
    assert cache_key(settings.with_overrides(intervals=INTERVALS + 1)) != base
    assert cache_key(settings.with_overrides(tolerance=1e-5)) != base
    assert cache_key(settings, ModelEdits(mass_scale=1.1)) != base
    # the settings' model_edits key by what they edit: the same edits given, or their files
    # copied elsewhere, key the same; the bundled model unedited keys as no edits
    assert cache_key(settings, settings.read_edits()) == base
    copies = []
    for i, f in enumerate(settings.model_edits):
        copies.append(tmp_path / f"edits_{i}.yaml")
        copies[-1].write_bytes(f.read_bytes())
    assert cache_key(settings.with_overrides(model_edits=tuple(copies))) == base
    unedited = settings.with_overrides(model_edits=())
    assert cache_key(unedited) != base and cache_key(settings, ModelEdits()) == cache_key(unedited)
    # contact edits name themselves; edits without them keep the keys they had before they existed
    assert cache_key(settings, ModelEdits(contact_stiffness_scale={"contactHeel_r": 0.5})) != base
    assert set(ModelEdits(mass_scale=1.1).identity()) == {"muscle_force_scale", "mass_scale"}
    copy = tmp_path / "2D_gait.osim"
    copy.write_bytes(settings.model_file.read_bytes())
    assert cache_key(settings.with_overrides(model_file=copy)) == base          # same content, other path
    copy.write_bytes(settings.model_file.read_bytes().replace(b"</OpenSimDocument>", b"</OpenSimDocument>\n"))
    assert cache_key(settings.with_overrides(model_file=copy)) != base
    name = model_id(settings.model_file)
    assert name.startswith("2D_gait@") and model_id(settings.model_file, ModelEdits()) == name
    assert model_id(settings.model_file, ModelEdits(mass_scale=1.1)).startswith(name + "+edits@")
    assert model_id(copy) != name


def test_speeds_round_to_one_mm_per_s():
    assert speed_key(1.2) == speed_key(1.2004) == 1200 and speed_key(1.2006) == 1201


def test_put_get_nearest_and_unreadable_entries(tmp_path, solved):
    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)
    assert cache.get(SPEED) is None and cache.nearest(SPEED) is None and cache.speeds() == []
    cache.put(SPEED, result.half, result.measures)
    cache.put(1.6, result.half, result.measures)
    entry = cache.get(SPEED + 0.0004)
    assert entry.speed == SPEED and entry.measures == json.loads(json.dumps(result.measures))
    assert np.array_equal(entry.half.time, result.half.time)
    assert entry.half.multipliers["lam_g"].shape == result.half.multipliers["lam_g"].shape  # for warm starts
    assert cache.speeds() == [1.0, 1.6]
    assert cache.nearest(1.25).speed == 1.0 and cache.nearest(1.4).speed == 1.6
    cache.path(1.6).write_text('{"key": "')                                      # a torn file
    assert cache.get(1.6) is None and cache.nearest(1.5).speed == 1.0
    other = SolutionCache(tmp_path, settings.with_overrides(intervals=INTERVALS + 2))
    assert other.folder != cache.folder and other.get(SPEED) is None


def test_write_killed_midway_keeps_the_old_entry_and_no_temp_file(tmp_path, solved, monkeypatch):
    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)
    cache.put(SPEED, result.half, result.measures)
    before = cache.path(SPEED).read_bytes()

    def killed(*_):
        raise KeyboardInterrupt  # the process dies between writing the temp file and the rename

    monkeypatch.setattr("treadgait_ros.planning.cache.os.replace", killed)
    with pytest.raises(KeyboardInterrupt):
        cache.put(SPEED, result.half, {**result.measures, "objective": -1.0})
    assert cache.path(SPEED).read_bytes() == before
    assert sorted(p.name for p in cache.folder.iterdir()) == ["speed_1000.json"]


def test_cached_plan_matches_the_solve(solved, tmp_path):
    settings, model, result = solved
    service = GaitService(settings, cache_folder=tmp_path, model=model)
    service.cache.put(SPEED, result.half, result.measures)
    plan = service.cached(service.surface(SPEED))
    fresh = service.plan(result)
    assert plan.from_cache and not fresh.from_cache
    np.testing.assert_allclose(plan.outputs["grf_r"], fresh.outputs["grf_r"], atol=1e-9)
    fields = service.message_fields(plan)
    n, nq = plan.stride.time.size, model.nq
    assert len(fields["positions"]) == n * nq and fields["grf_left"].shape == (n, 3)
    j = model.coordinate_names.index("knee_angle_r")
    np.testing.assert_array_equal(np.asarray(fields["positions"]).reshape(n, nq)[:, j],
                                  plan.stride[value_path(model, "knee_angle_r")])
    np.testing.assert_allclose(fields["grf_left"][:, 2], plan.outputs["grf_l"][:, 1])  # OpenSim y up = ROS z
    values = dict(zip(fields["measure_names"], fields["measure_values"]))
    assert values["step_length_m"] == result.measures["step_length_m"] and "status" not in values


def test_playback_loops_swaps_at_the_same_fraction_and_moves_the_belt(solved):
    settings, model, result = solved
    plan = plan_from_result(result)
    playback = GaitPlayback(model)
    rest = playback.sample(0.0)
    assert rest.speed is None and np.array_equal(rest.q, rest_configuration(model))
    playback.swap(plan, 10.0)
    period = plan.stride.time[-1] - plan.stride.time[0]
    a, b = playback.sample(10.0 + 0.3 * period), playback.sample(10.0 + 1.3 * period)
    np.testing.assert_allclose(a.q, b.q, atol=1e-9)                      # periodic, forward drift removed
    assert a.phase_s == pytest.approx(0.3 * period)
    knee = model.coordinate_names.index("knee_angle_r")
    stride_t = plan.stride.time - plan.stride.time[0]
    assert a.q[knee] == pytest.approx(np.interp(a.phase_s, stride_t, plan.stride[value_path(model, "knee_angle_r")]))
    for side in ("l", "r"):   # tied: both belts move backwards at the speed
        assert b.belt_x[side] == pytest.approx(-SPEED * (1.3 * period), rel=1e-9)
    vz = a.wrench["left"][0][2] + a.wrench["right"][0][2]
    assert vz > 0.5 * model.total_mass * 9.81                           # some foot carries the body
    faster = replace(plan, surface=Surface(SurfaceKind.TREADMILL, 1.5), stride=plan.stride.interpolate(plan.stride.time))
    playback.swap(faster, 10.0 + 1.3 * period)
    assert playback.speed == 1.5 and playback.sample(10.0 + 1.3 * period).phase_s == pytest.approx(0.3 * period)
    split = replace(plan, surface=Surface(SurfaceKind.TREADMILL, 0.5, 1.0))
    start = playback.sample(20.0).belt_x
    playback.swap(split, 20.0)
    moved = playback.sample(22.0).belt_x
    assert moved["l"] - start["l"] == pytest.approx(-0.5 * 2.0) and moved["r"] - start["r"] == pytest.approx(-1.0 * 2.0)


def test_cache_keys_split_belts_and_grades(tmp_path, solved):
    """One entry per surface: tied level entries keep their names, split belts and grades get
    their own; a split target warms from a split entry first, then from a tied one; a tied
    target never from a split one."""
    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)
    tied, graded = Surface(SurfaceKind.TREADMILL, 1.2), Surface(SurfaceKind.TREADMILL, 1.2, grade_deg=5.0)
    split = Surface(SurfaceKind.TREADMILL, 0.5, 1.0)
    assert [surface_key(s) for s in (tied, graded, split)] == ["speed_1200", "speed_1200_grade_500",
                                                                "speed_500_right_1000"]
    assert surface_key(1.2) == "speed_1200" and surface_key(Surface(SurfaceKind.TREADMILL, 1.2, grade_deg=-2.5)) \
        == "speed_1200_grade_-250"
    cache.put(tied, result.half, result.measures)
    assert cache.nearest(split).surface == tied        # no split entry yet: the tied gait
    cache.put(split, result.half, {**result.measures, "objective": 2.0})
    cache.put(graded, result.half, result.measures)
    assert cache.surfaces() == [tied, graded, split] and cache.speeds() == [1.2]
    assert cache.get(split).measures["objective"] == 2.0 and cache.get(split).surface == split
    assert cache.nearest(Surface(SurfaceKind.TREADMILL, 0.6, 1.1)).surface == split
    assert cache.nearest(Surface(SurfaceKind.TREADMILL, 1.0, grade_deg=4.0)).surface == graded
    assert cache.nearest(0.5).surface == tied          # never a split stride for tied belts
    assert Surface(SurfaceKind.TREADMILL, 0.5004, 0.9996) in cache


class FakeService:
    """Stands in for GaitService: blocks each prediction until released, records what was asked."""

    def __init__(self, result, cache):
        self.result, self.cache, self.asked, self.release = result, cache, [], threading.Event()

    plan = staticmethod(plan_from_result)

    def predict(self, surface, guess=None, progress=None):
        self.asked.append((surface.speed, guess is not None))
        while not self.release.wait(0.01):
            if progress and progress("predictive", type("Info", (), {"iteration": 1, "objective": 1.0,
                                                                       "infeasibility": 0.1})()):
                break
        return replace(self.result, surface=surface)


def test_worker_coalesces_commands_warm_starts_caches_and_stops(tmp_path, solved):
    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)
    fake = FakeService(result, cache)
    plans, failures, states = [], [], []

    def on_plan(plan):                  # the worker says it is done solving before the gait plays
        states.append(worker.progress.state)
        plans.append(plan)

    worker = SolveWorker(fake, on_plan, lambda s, m: failures.append((s, m)))
    worker.start()
    try:
        worker.request(belt(1.1))
        assert wait_for(lambda: worker.progress.state == "solving")
        for speed in (1.2, 1.3, 1.4):                     # arrive while 1.1 solves
            worker.request(belt(speed), settle=0.2)
        worker.request(belt(0.9), keep=True)                    # a service call is never coalesced away
        fake.release.set()
        assert wait_for(lambda: len(plans) == 3)
        assert fake.asked == [(1.1, False), (0.9, True), (1.4, True)]  # cold only when uncached
        assert [p.speed for p in plans] == [1.1, 0.9, 1.4] and cache.speeds() == [0.9, 1.1, 1.4]
        assert states == ["idle"] * 3
        assert failures == [] and wait_for(lambda: worker.progress.state == "idle")
        fake.release.clear()
        worker.request(belt(1.7))
        assert wait_for(lambda: worker.progress.state == "solving")
    finally:
        started = time.monotonic()
        assert worker.stop(5.0)
    assert time.monotonic() - started < 1.0 and 1.7 not in cache   # the stopped solve is not cached


def test_worker_reports_failures_and_keeps_going(tmp_path, solved):
    settings, _, result = solved
    fake = FakeService(replace(result, half=replace(result.half, success=False, status="Maximum_Iterations")),
                       SolutionCache(tmp_path, settings))
    fake.release.set()
    failures = []
    worker = SolveWorker(fake, lambda p: None,
                         lambda s, m: failures.append((s, m, worker.progress.state)))
    worker.start()
    try:
        worker.request(belt(1.2))
        assert wait_for(lambda: len(failures) == 1)
        assert "did not converge" in failures[0][1] and failures[0][2] == "idle"
        worker.request(belt(1.3))
        assert wait_for(lambda: len(failures) == 2)
    finally:
        assert worker.stop(5.0)


def test_worker_plays_a_gait_it_cannot_cache(tmp_path, solved, monkeypatch):
    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)

    def full(*_):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cache, "put", full)
    fake = FakeService(result, cache)
    fake.release.set()
    plans, failures = [], []
    worker = SolveWorker(fake, plans.append, lambda s, m: failures.append((s, m)))
    worker.start()
    try:
        worker.request(belt(1.2))
        assert wait_for(lambda: failures)
        assert [p.speed for p in plans] == [1.2] and "solved, but not cached" in failures[0][1]
    finally:
        assert worker.stop(5.0)


def belt(speed: float) -> Surface:
    return Surface(SurfaceKind.TREADMILL, speed)


def test_the_door_checks_a_speed_once_and_shares_problems_across_limit_changes(solved, tmp_path):
    settings, model, _ = solved
    service = GaitService(settings, cache_folder=tmp_path, model=model)
    with pytest.raises(InputError, match=r"belt speed 2.5 m/s is outside the admissible range \[0.5, 2.0\]"):
        service.surface(2.5)
    with pytest.raises(InputError, match=r"walking speed 0.1 m/s"):
        service.surface(0.1, "overground")
    wider = service.with_settings(speed_limits=(0.2, 3.0))
    assert wider.surface(2.5).speed == 2.5 and wider.predictor is service.predictor
    assert wider.cache.folder == service.cache.folder                    # limits never change a solution
    finer = service.with_settings(intervals=settings.intervals + 2)
    assert finer.predictor is not service.predictor and finer.cache.folder != service.cache.folder
    assert finer.model is service.model
    with pytest.raises(InputError, match="speed_limits must satisfy"):
        service.with_settings(speed_limits=(2.0, 1.0))


def wait_for(predicate, timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.01)
    return bool(predicate())


def released_worker(tmp_path, solved):
    """(fake service answering at once, plans the worker produced, the started worker)."""
    settings, _, result = solved
    fake = FakeService(result, SolutionCache(tmp_path, settings))
    fake.release.set()
    plans = []
    worker = SolveWorker(fake, plans.append, lambda s, m: None)
    worker.start()
    return fake, plans, worker


def test_a_settled_command_waits_to_be_seen_again_so_a_stalled_feed_cannot_start_a_stale_one(tmp_path, solved):
    fake, plans, worker = released_worker(tmp_path, solved)
    try:
        worker.request(belt(1.5), settle=0.2)        # mid-ramp; then the feed stalls for 0.3 s
        time.sleep(0.3)
        assert fake.asked == [] and worker.progress.state == "waiting"
        worker.request(belt(1.8), settle=0.2)        # the commands queued behind the stall
        worker.confirm(1.8)                          # seen again, but before its settle time
        time.sleep(0.1)
        assert fake.asked == []
        time.sleep(0.15)
        worker.confirm(1.8)                          # seen again after it: starts at once
        assert wait_for(lambda: len(plans) == 1) and fake.asked == [(1.8, False)]
        worker.request(belt(1.1), settle=0.1)        # sent once: starts after 3 settle times
        started = time.monotonic()
        assert wait_for(lambda: len(plans) == 2) and time.monotonic() - started >= 0.3
        assert [s for s, _ in fake.asked] == [1.8, 1.1]
    finally:
        assert worker.stop(5.0)


def test_a_gait_request_stops_a_transition_solve_which_goes_on_after_it(tmp_path, solved, monkeypatch):
    """A transition is solved only when nothing else waits: a gait requested while it solves
    stops it, is solved first, and the transition's solve then goes on from its last iterate."""
    from treadgait_ros.planning import worker as worker_module
    from treadgait_ros.problems.gait_transition import SpeedRamp

    settings, _, result = solved
    cache = SolutionCache(tmp_path, settings)
    fake = FakeService(result, cache)
    fake.release.set()
    fake.cached, fake.predictor = (lambda surface: object()), None   # both gaits of the ramp are cached
    runs, finish, cached, stopped_at = [], threading.Event(), [], object()
    info = type("Info", (), {"iteration": 1, "objective": 1.0, "infeasibility": 0.1})()

    def transition(predictor, ramp, start, end, progress, resume=None):
        runs.append((ramp, resume))
        while not finish.wait(0.01):
            if progress("transition", info):
                return type("Result", (), {"measures": {"converged": False, "status": "User_Requested_Stop"},
                                           "solution": stopped_at})()
        return type("Result", (), {"measures": {"converged": True, "status": "Solve_Succeeded"},
                                   "solution": result.half})()

    monkeypatch.setattr(worker_module, "predict_transition", transition)
    monkeypatch.setattr(cache, "put_transition", lambda ramp, solution, measures: cached.append(ramp))
    plans, failures, solved_ramps = [], [], []
    worker = SolveWorker(fake, plans.append, lambda s, m: failures.append((s, m)),
                         on_transition=lambda ramp, measures: solved_ramps.append(ramp))
    ramp = SpeedRamp(1.0, 1.3, 1.0)
    worker.start()
    try:
        worker.request_transition(ramp)
        assert wait_for(lambda: worker.progress.stage.startswith("transition"))
        worker.request(belt(1.5))
        assert wait_for(lambda: len(plans) == 1) and plans[0].speed == 1.5
        assert wait_for(lambda: len(runs) == 2)           # started again once the gait was solved
        assert runs == [(ramp, None), (ramp, stopped_at)]  # ... from where it stopped
        assert failures == [] and cached == [] and solved_ramps == []
        finish.set()
        assert wait_for(lambda: solved_ramps == [ramp]) and cached == [ramp]
    finally:
        assert worker.stop(5.0)


def test_a_pending_command_is_solved_at_its_latest_value(tmp_path, solved):
    """A ramp's last command (1.1996 m/s) and its end (1.2 m/s) are one cache entry: the solve
    is at the value seen last, the one the entry and its measures then stand for."""
    fake, plans, worker = released_worker(tmp_path, solved)
    try:
        worker.request(belt(1.1996), settle=0.1)
        worker.confirm(belt(1.2))
        assert wait_for(lambda: len(plans) == 1) and fake.asked == [(1.2, False)]
    finally:
        assert worker.stop(5.0)
