"""`treadgait bag-repair BAG`: finish a bag its recorder never closed (like `ros2 bag reindex`).

Rewrites each MCAP file that lacks its summary or footer from its readable records (the original
kept as `<name>.mcap.broken`) and writes metadata.yaml anew (recording/repair.py). Prints a line a
file (or one JSON object with --json); exit 0, or 2 for bad input.
"""
from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path


def add_parser(subparsers) -> None:
    """Register `bag-repair`."""
    p = subparsers.add_parser("bag-repair", help="finish a bag whose recorder was killed",
                              description=__doc__)
    p.add_argument("bag", type=Path, help="bag folder")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Repair and report."""
    from treadgait_ros.recording.repair import repair_bag

    done = repair_bag(args.bag)
    if args.json:
        print(json.dumps({"bag": str(args.bag), "files": [asdict(d) for d in done]}))
    else:
        for d in done:
            print(f"{args.bag / d.name}: " + (f"rewritten, {d.messages} messages kept "
                                               f"(original kept as {d.name}.broken)"
                                               if d.rewritten else f"complete, {d.messages} messages"))
        print(f"{args.bag / 'metadata.yaml'}: written")
    return 0
