"""Gait planning for the planner node, pure Python (no ROS imports).

    from treadgait_ros.planning import SolutionCache, SolveWorker, GaitPlayback, plan_from_entry
    cache = SolutionCache(folder, settings, edits)     # entries keyed by model, edits, settings, speed
    cache.put(speed, half, measures); cache.get(speed) / cache.nearest(speed) -> CacheEntry | None
    plan = plan_from_entry(model, settings, entry)     # GaitPlan: speed, half, stride, outputs, measures
    solution_fields(model, plan, model_id)             # GaitSolution fields as plain values
    worker = SolveWorker(GaitPredictor(model, settings), cache, on_plan, on_failure, on_progress)
    worker.start(); worker.request(speed, settle=0.5); worker.progress; worker.stop()
    playback = GaitPlayback(model); playback.swap(plan, now); playback.sample(now) -> PlaybackSample

Speeds are belt speeds in m/s (positive: belt moving posteriorly); solutions and outputs are in
OpenSim ground axes, playback wrenches in ROS axes (REP 103, frame "treadmill").
"""
from treadgait_ros.planning.cache import CacheEntry, SolutionCache, cache_key, model_id, speed_key
from treadgait_ros.planning.plan import GaitPlan, plan_from_entry, plan_from_result, solution_fields
from treadgait_ros.planning.playback import GaitPlayback, PlaybackSample
from treadgait_ros.planning.worker import Progress, SolveWorker

__all__ = ["CacheEntry", "GaitPlan", "GaitPlayback", "PlaybackSample", "Progress", "SolutionCache",
           "SolveWorker", "cache_key", "model_id", "plan_from_entry", "plan_from_result", "solution_fields",
           "speed_key"]
