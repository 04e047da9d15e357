"""The whole paper in one run: block motions, tracking, treadmill predictions at the study's
belt speeds (config/study.yaml; each warm-started from its neighbour, starting at the
comfortable speed), overground at the comfortable speed, and the comparisons the paper makes,
plus the frame-change check the paper could not make.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from treadgait_ros.metrics.gait_cycle import curve_rmse
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.block_motions import MOTIONS, BlockStudy, solve_motion
from treadgait_ros.problems.gait_prediction import GaitResult, measure
from treadgait_ros.problems.surface import SurfaceKind
from treadgait_ros.studies.study_settings import StudySettings


@dataclass
class StudyResult:
    """Everything the report shows; speeds in m/s."""

    comfortable: float = 0.0                             # the speed of tracking and overground
    block: dict = field(default_factory=dict)            # motion -> MotionResult
    treadmill: dict = field(default_factory=dict)        # speed -> GaitResult
    tracking: GaitResult | None = None                   # the treadmill tracking solution, measured
    overground: GaitResult | None = None                 # from its own overground tracking
    overground_from_treadmill: GaitResult | None = None  # treadmill optimum moved to the ground frame
    treadmill_from_overground: GaitResult | None = None  # overground optimum moved to the belt frame
    comparisons: dict = field(default_factory=dict)


def _stage(progress, name):
    return (lambda stage, info: progress(f"{name} {stage}", info)) if progress else None


SUCCEEDED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def descended_cleanly(result: GaitResult) -> bool:
    """Whether a prediction converged with every IPOPT phase of its starts succeeding (the
    limited-memory phases, capped by design, aside)."""
    phases = [p for start in result.measures["starts"] for p in start["phases"] if p["phase"] != "limited-memory"]
    return bool(result.measures["converged"]) and all(p["status"] in SUCCEEDED for p in phases)


def predict_from_neighbour(service: GaitService, surface, neighbour: GaitResult, progress=None,
                           max_iterations: int | None = None) -> GaitResult:
    """The prediction on `surface` warm-started from a neighbour's result. When that descent
    did not succeed in every phase, the cold prediction too, and the lower converged objective
    of the two is kept: a far neighbour's optimum can lead IPOPT astray where a cold start
    converges (1.8 m/s from 1.2 m/s at 50 intervals with the study's bounds, 2026-12-18: the
    exact phase stopped at 1500 iterations, then the polish in the treadmill frame converged to
    0.0569 after 475 more). The warm descent is stopped once it has taken max_iterations IPOPT
    iterations over all its phases (None: no cap), and then counts as not clean. The attempt
    not kept is in measures["warm_attempt"] or measures["cold_attempt"] (status, iterations,
    objective; from_mps for the warm one)."""
    taken = [0]

    def warm_progress(stage, info):
        taken[0] += info is not None and info.iteration > 0
        stop = progress(stage, info) if progress else None
        return stop or (max_iterations is not None and taken[0] >= max_iterations)

    warm = service.predict(surface, neighbour.half, warm_progress)
    if descended_cleanly(warm):
        return warm
    cold = service.predict(surface, None, (lambda stage, info: progress(f"cold, {stage}", info)) if progress else None)
    tried = [r for r in (warm, cold) if r.measures["converged"]]
    kept = min(tried, key=lambda r: r.measures["objective"]) if tried else cold
    other = warm if kept is cold else cold
    facts = {k: other.measures[k] for k in ("status", "iterations", "objective")}
    if other is warm:
        kept.measures["warm_attempt"] = {"from_mps": neighbour.surface.speed, **facts}
    else:
        kept.measures["cold_attempt"] = facts
    return kept


def run_study(block_model, block_study: BlockStudy, service: GaitService, study: StudySettings,
              progress=None) -> StudyResult:
    """Run every stage through the gait service (its settings already given the study's
    step-time bounds; every study speed is checked before anything is solved);
    progress(stage label, IterationInfo) sees every IPOPT iteration."""
    belts = {s: service.surface(s, what="study belt speed") for s in study.belt_speeds}
    middle = study.comfortable_speed
    out = StudyResult(comfortable=middle)
    for name in MOTIONS:
        out.block[name] = solve_motion(block_model, block_study.motions[name], block_study,
                                       _stage(progress, f"block {name}"))
    gait_model, settings = service.model, service.settings
    mid = service.predict(belts[middle], None, _stage(progress, f"treadmill {middle:g}"))
    out.treadmill[middle] = mid
    for speed in sorted((s for s in study.belt_speeds if s != middle), key=lambda s: abs(s - middle)):
        neighbour = min(out.treadmill, key=lambda s: abs(s - speed))
        out.treadmill[speed] = predict_from_neighbour(service, belts[speed], out.treadmill[neighbour],
                                                      _stage(progress, f"treadmill {speed:g}"),
                                                      study.warm_max_iterations)
    out.treadmill = dict(sorted(out.treadmill.items()))
    tracking = mid.tracking
    if tracking is None:  # the cold start did not pass through the tracking solution
        report = _stage(progress, f"treadmill {middle:g}")
        tracking = service.predictor.track(mid.surface, (lambda info: report("tracking", info)) if report else None)
    out.tracking = GaitResult(mid.surface, tracking, *measure(gait_model, settings, tracking, mid.surface))
    ground = service.surface(middle, SurfaceKind.OVERGROUND, "study comfortable speed")
    out.overground = service.predict(ground, None, _stage(progress, "overground"))
    out.overground_from_treadmill = service.predict(ground, mid.half, _stage(progress, "overground from treadmill"))
    out.treadmill_from_overground = service.predict(mid.surface, out.overground.half,
                                                    _stage(progress, "treadmill from overground"))
    out.comparisons = compare(gait_model, out)
    return out


def compare(model, r: StudyResult) -> dict:
    """The paper's comparisons (RMSE over the gait cycle; spatiotemporal differences)."""
    mid = r.treadmill[r.comfortable]

    def pair(a, b):
        d = curve_rmse(model, a, b)
        d["step_length_difference_m"] = abs(a.measures["step_length_m"] - b.measures["step_length_m"])
        d["step_time_difference_s"] = abs(a.measures["step_time_s"] - b.measures["step_time_s"])
        d["objectives"] = [a.measures["objective"], b.measures["objective"]]
        return d

    return {
        "tracked_vs_predicted": curve_rmse(model, r.tracking, mid),
        "treadmill_vs_overground_independent": pair(mid, r.overground),
        "treadmill_vs_overground_frame_change": pair(mid, r.overground_from_treadmill),
        "overground_vs_treadmill_frame_change": pair(r.overground, r.treadmill_from_overground),
    }
