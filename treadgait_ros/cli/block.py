"""`treadgait block`: the block on a moving belt (fall, rotate, translate)."""
from __future__ import annotations

import json
from pathlib import Path

from treadgait_ros.cli.outputs import output_dir
from treadgait_ros.cli.progress import print_progress
from treadgait_ros.errors import InputError
from treadgait_ros.io.block_files import write_block_motion
from treadgait_ros.models import load_model
from treadgait_ros.plotting.block_figure import block_figure
from treadgait_ros.problems.block_motions import MOTIONS, load_block_study, solve_motion
from treadgait_ros.settings import layered_parameters

SUMMARY_KEYS = ("converged", "rmse", "peak_vgrf_bw", "final_vgrf_bw", "iterations", "solve_time_s")


def add_parser(subparsers) -> None:
    """Register `block`."""
    p = subparsers.add_parser("block", help="block on a moving belt: tracking, then prediction",
                              description=__doc__)
    p.add_argument("--motion", default="all", help="fall, rotate, translate or all (default all)")
    p.add_argument("--out", required=True, type=Path, help="output folder (created)")
    p.add_argument("--intervals", type=int, default=None, help="mesh intervals for every motion")
    p.add_argument("--config", type=Path, action="append", default=None,
                   help="settings YAML laid over config/block.yaml (only what it changes); repeat to lay several in order")
    p.add_argument("--json", action="store_true", help="print one JSON object of measures on stdout")
    p.set_defaults(func=run)


def run(args) -> int:
    """Solve the requested motions, write their files and print the summary."""
    motions = MOTIONS if args.motion == "all" else (args.motion,)
    if any(m not in MOTIONS for m in motions):
        raise InputError(f"unknown motion {args.motion!r}: use fall, rotate, translate or all")
    study = load_block_study(layered_parameters(args.config, "block.yaml", "treadgait_block"), intervals=args.intervals)
    out = output_dir(args.out)
    model = load_model(study.model_file)
    summary = {}
    for name in motions:
        result = solve_motion(model, study.motions[name], study, print_progress(f"block {name}"))
        write_block_motion(model, result, out / name)
        block_figure(model, result, out / name / f"block_{name}.png")
        summary[name] = {k: result.measures[k] for k in SUMMARY_KEYS}
        if not args.json:
            m = result.measures
            print(f"{name:9s} converged={m['converged']} rmse={m['rmse']:.4g} {m['rmse_unit']} "
                  f"peak_vgrf={m['peak_vgrf_bw']:.3f} BW final_vgrf={m['final_vgrf_bw']:.3f} BW "
                  f"iterations={m['iterations']} solve_time={m['solve_time_s']:.2f} s")
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    if args.json:
        print(json.dumps(summary))
    return 0 if all(s["converged"] for s in summary.values()) else 1
