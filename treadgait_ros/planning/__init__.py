"""The door to a gait (GaitService) and the planner's parts, pure Python (no ROS imports).

    from treadgait_ros.planning import GaitService, SolveWorker, GaitPlayback
    service = GaitService.from_files(cache_folder=folder)   # settings, model, predictor, cache
    surface = service.surface(1.2)                           # the one check of a requested speed
    plan = service.cached(surface) or service.plan(service.predict(surface))
    service.message_fields(plan); service.from_message(msg)  # GaitSolution fields both ways
    worker = SolveWorker(service, on_plan, on_failure, on_progress)
    worker.start(); worker.request(surface, settle=0.5); worker.progress; worker.use(other); worker.stop()
    playback = GaitPlayback(model); playback.swap(plan, now); playback.sample(now) -> PlaybackSample
    stage_ramp(status, running, first, playing, in_transition, check_speed) -> SpeedRamp | None

Speeds are belt speeds in m/s (positive: belt moving posteriorly); solutions and outputs are in
OpenSim ground axes, playback wrenches and message GRFs in ROS axes (REP 103, frame "treadmill").
"""
from treadgait_ros.planning.cache import CacheEntry, SolutionCache, cache_key, model_id, speed_key, surface_key
from treadgait_ros.planning.gait_service import GaitService, RecordedGait
from treadgait_ros.planning.plan import GaitPlan, plan_from_entry, plan_from_result, solution_fields
from treadgait_ros.planning.playback import GaitPlayback, PlaybackSample
from treadgait_ros.planning.worker import Progress, SolveWorker

__all__ = ["CacheEntry", "GaitPlan", "GaitPlayback", "GaitService", "PlaybackSample", "Progress", "RecordedGait",
           "SolutionCache", "SolveWorker", "cache_key", "model_id", "plan_from_entry", "plan_from_result",
           "solution_fields", "speed_key", "surface_key"]
