"""`treadgait model-check`: compare a model's CasADi functions with OpenSim 4.6 at random states.

    treadgait model-check --model FILE [--states N] [--seed S] [--json]
                          [--edits YAML] [--scale-muscle NAME=FACTOR ...] [--mass-scale F]

Prints the muscles with compliant tendons and, per quantity, the largest absolute and relative
error (definitions in treadgait_ros/oracle/compare.py); with --json one object on stdout:
{"states": N, "compliant_muscles": [names],
 "quantities": {"<name>": {"max_abs": float, "max_rel": float, "count": int}}}.
Sampling settings: config/model_check.yaml.
"""
from __future__ import annotations

import argparse
import json

from treadgait_ros.models import ModelEdits, load_model
from treadgait_ros.oracle.compare import compare, load_settings


def add_parser(subparsers) -> None:
    """Register `model-check`."""
    p = subparsers.add_parser(
        "model-check", help="compare a model with OpenSim 4.6 at random states",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", required=True, help=".osim file")
    p.add_argument("--states", type=int, help="number of random states (default: config)")
    p.add_argument("--seed", type=int, help="random seed (default: config)")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument("--edits", action="append",
                   help="YAML file of model edits (config/model_edits_example.yaml); repeat to apply several in order")
    p.add_argument("--scale-muscle", action="append", metavar="NAME=FACTOR",
                   help="scale a muscle's max isometric force (repeatable)")
    p.add_argument("--mass-scale", type=float, help="scale every body's mass and inertia")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Compare the model's functions with OpenSim's and print the largest errors of each quantity."""
    settings = load_settings()
    edits = ModelEdits.from_args(args.scale_muscle, args.mass_scale)
    if args.edits:
        edits = ModelEdits.from_yamls(args.edits).merged(edits)
    model = load_model(args.model, edits)
    n = settings["states"] if args.states is None else args.states
    seed = settings["seed"] if args.seed is None else args.seed
    report = compare(model, args.model, n, seed, settings)
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"model {model.name}: {n} random states (seed {seed}) against OpenSim")
    print(f"compliant tendons: {', '.join(report['compliant_muscles']) or 'none'}")
    print(f"{'quantity':44s} {'max_abs':>12s} {'max_rel':>12s} {'count':>7s}")
    for name, err in report["quantities"].items():
        print(f"{name:44s} {err['max_abs']:12.3e} {err['max_rel']:12.3e} {err['count']:7d}")
    return 0
