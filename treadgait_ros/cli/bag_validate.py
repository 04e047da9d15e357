"""`treadgait bag-validate BAG`: recompute the gait measures of every recorded GaitSolution offline.

From each gait/solution message's stride (joint positions and velocities, OpenSim coordinates)
the GRFs, heels and COM are recomputed with the model's functions and the measures with
metrics.gait, then compared with the measures and GRFs the planner published. A value agrees when
|recomputed - published| <= atol + rtol |published| (in the measure's own unit: s, m, BW, deg,
m/s; N for GRFs). Exit 0 when everything agrees, 1 otherwise, 2 for bad input (no such bag, no
solutions, another model). Needs no ROS: the message types come from the bag's own schemas.
The recomputation is the library's (planning.recorded_run, GaitService.from_message); this is
its command line. It also says, for each stage of the recorded belt-speed commands, whether its gait was published
before the stage ended (metrics/stage_timing), and for each transition the planner played, the
largest joint-angle jump between consecutive joint_states (a step against the one its predecessor
predicts) in it against steady walking's (metrics/playback_jumps); both reported, not part of the exit code.
"""
from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from treadgait_ros.errors import InputError
from treadgait_ros.graph import TF_TOPIC, qualified
from treadgait_ros.planning import GaitService
from treadgait_ros.planning.recorded_run import compare, read_run


def add_parser(subparsers) -> None:
    """Register `bag-validate`."""
    p = subparsers.add_parser("bag-validate", help="recompute a bag's gait measures and compare",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bag", type=Path, help="bag folder (or a single .mcap file)")
    p.add_argument("--namespace", default=None,
                   help="the suite's namespace (e.g. /lab1); default: the one whose gait/solution the bag holds")
    p.add_argument("--model", type=Path, default=None, help="OpenSim model the planner used (default: gait.yaml's)")
    p.add_argument("--edits", type=Path, action="append", default=None,
                   help="model edits YAML the planner used (repeat for several, in its order)")
    p.add_argument("--config", type=Path, default=None, help="gait settings YAML (grf_threshold; default config/gait.yaml)")
    p.add_argument("--rtol", type=float, default=1e-6, help="relative tolerance (default 1e-6)")
    p.add_argument("--atol", type=float, default=1e-6, help="absolute tolerance, in each value's unit (default 1e-6)")
    p.add_argument("--plots", type=Path, default=None, help="write gait.png (and timeline.png) into this folder")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout instead of a table")
    p.set_defaults(func=run)


def _plots(service: GaitService, run, bag: Path, folder: Path) -> list[Path]:
    """gait.png (the last solution of each speed), timeline.png (commands, GRF playback) and
    frames.png (the model as the bag's tf places it, 1 s after the last solution was published:
    what Foxglove's 3D panel shows; when the bag holds tf)."""
    from treadgait_ros.plotting.bag_frames import frames_figure
    from treadgait_ros.plotting.gait_figure import gait_figure
    from treadgait_ros.plotting.timeline_figure import timeline_figure

    folder.mkdir(parents=True, exist_ok=True)
    latest = {g.surface.belts_label: g for _, g in run.gaits}
    last = run.gaits[-1][0]
    paths = [gait_figure(service.model, latest, folder / "gait.png", title=f"Recorded gait solutions, {bag.name}"),
             timeline_figure(run, folder / "timeline.png")]
    if qualified(TF_TOPIC, run.namespace) in run.topics:
        paths.append(frames_figure(run.messages, run.store, bag, folder / "frames.png",
                                   [last + 1.0 + 0.15 * i for i in range(4)], run.namespace))
    return paths


def run(args) -> int:
    """Recompute, compare, print; exit 0 if all agree, 1 otherwise."""
    if not (args.rtol >= 0 and args.atol >= 0):
        raise InputError(f"tolerances must be >= 0, got rtol {args.rtol}, atol {args.atol}")
    service = GaitService.from_files(args.config, args.model, args.edits)
    recorded = read_run(args.bag, service, args.namespace)
    report = []
    for _, g in recorded.gaits:
        rows = compare(g, args.rtol, args.atol)
        report.append({"surface": g.surface.belts_label, "belt_speed_mps": g.speed,
                       "right_belt_speed_mps": g.surface.side_speed("r"),
                       "step_length_asymmetry": g.measures["step_length_asymmetry"],
                       "stance_time_ratio": g.measures["stance_time_ratio"],
                       "grade_deg": g.surface.grade_deg, "from_cache": g.from_cache, "agrees": all(r[3] for r in rows),
                       "worst": max(rows, key=lambda r: abs(r[1] - r[2]) if r[2] is not None else np.inf)[0],
                       "rows": rows})
    agrees = all(r["agrees"] for r in report)
    plots = _plots(service, recorded, args.bag, args.plots) if args.plots else []
    timing = recorded.stages
    jumps = recorded.jumps
    if args.json:
        print(json.dumps({"bag": str(args.bag), "namespace": recorded.namespace, "solutions": len(recorded.gaits),
                          "agrees": agrees, "rtol": args.rtol, "atol": args.atol, "plots": [str(p) for p in plots],
                          "stages": [{**asdict(t), "in_time": t.in_time, "wait_s": t.wait_s} for t in timing],
                          "playback_jumps": None if jumps is None else {
                              "steady_largest_jump_rad": jumps.steady_largest_jump_rad,
                              "swap_largest_jump_rad": jumps.swap_largest_jump_rad,
                              "transitions": [{**asdict(x), "smooth": x.smooth} for x in jumps.transitions]},
                          "results": [{**r, "rows": [dict(zip(("name", "recomputed", "published", "agrees"), row))
                                                     for row in r["rows"]]} for r in report]}))
    else:
        print(f"{args.bag}: {len(recorded.gaits)} gait solutions in {recorded.namespace}, "
              f"tolerance {args.atol:g} + {args.rtol:g} x |published|")
        for r in report:
            gaps = [abs(row[1] - row[2]) for row in r["rows"] if row[2] is not None]
            print(f"  {r['surface']}{' (cache)' if r['from_cache'] else ''}: "
                  f"{'agrees' if r['agrees'] else 'DISAGREES'}, largest gap {max(gaps):.3g} ({r['worst']}); "
                  f"step length asymmetry {r['step_length_asymmetry']:+.3f}, stance slow / fast "
                  f"{r['stance_time_ratio']:.3f}")
            for name, mine, theirs, ok in r["rows"]:
                if not ok:
                    print(f"    {name}: recomputed {mine:.9g}, published {theirs}")
        for t in timing:
            print(f"  stage {t.label}, {t.start_s:.1f}-{t.end_s:.1f} s: " +
                  (f"gait ready {t.wait_s:.1f} s after it began" if t.in_time else "NO gait before it ended"))
        if jumps is not None:
            print(f"  joint_states: largest joint-angle jump in steady walking {jumps.steady_largest_jump_rad:.4f} rad"
                  + ("" if np.isnan(jumps.swap_largest_jump_rad) else
                     f", at gait swaps {jumps.swap_largest_jump_rad:.4f} rad"))
            for x in jumps.transitions:
                print(f"  transition {x.label}, {x.start_s:.1f}-{x.end_s:.1f} s: largest jump {x.largest_jump_rad:.4f} "
                      f"rad over {x.jumps} jumps, " + ("no jump (within steady walking's)" if x.smooth else
                                                       "LARGER than steady walking's"))
        for p in plots:
            print(f"  wrote {p}")
    return 0 if agrees else 1
