"""The single-start path beside the solve strategy, cold, at several belt speeds, in one run.

    .venv/bin/python -m benchmarks.bench_strategy [--speeds 0.7 1.2 1.8] [--intervals 50] [--work DIR]

For each belt speed (treadmill), two cold `treadgait predict` processes of this checkout, one
after the other: the single-start path of commit 8006428 (track the reference, then descend
from the tracking solution with the exact Hessian: `starts: [tracking]`) and the strategy of
config/gait.yaml. Prints objective, step, IPOPT iterations, wall time and peak resident memory of
each, and the ratios single / strategy of objective and wall time.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
from pathlib import Path

import yaml

from benchmarks.bench_cold_predict import REPO, run_predict

NODE = "treadgait_gait"


def config_with_starts(folder: Path, starts: list[str]) -> Path:
    """A copy of config/gait.yaml whose cold starts are `starts`."""
    data = yaml.safe_load((REPO / "config" / "gait.yaml").read_text())
    data[NODE]["ros__parameters"]["strategy"]["starts"] = starts
    path = folder / f"gait_{'_'.join(starts)}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=[0.7, 1.2, 1.8])
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--work", type=Path, default=None)
    args = parser.parse_args()
    work = args.work or Path(tempfile.mkdtemp(prefix="bench_strategy_"))
    work.mkdir(parents=True, exist_ok=True)
    single = config_with_starts(work, ["tracking"])
    results = {}
    for speed in args.speeds:
        results[f"{speed:g} single"] = run_predict(REPO, work / f"single_{speed:g}", speed, args.intervals,
                                                   config=single)
        results[f"{speed:g} strategy"] = run_predict(REPO, work / f"strategy_{speed:g}", speed, args.intervals)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"{platform.system()} {platform.release()}; mesh {args.intervals}, treadmill, cold")
    print(f"{'':>14} {'objective':>10} {'step s':>7} {'step m':>7} {'its':>5} {'wall s':>7} "
          f"{'RSS MB':>7}  starts")
    for name, m in results.items():
        starts = ", ".join(f"{s['start']} {s['objective']:.5f}" for s in m.get("starts", []))
        print(f"{name:>14} {m.get('objective', float('nan')):10.5f} "
              f"{m.get('step_time_s') or float('nan'):7.3f} {m.get('step_length_m') or float('nan'):7.3f} "
              f"{m.get('iterations', 0) + m.get('tracking_iterations', 0):5d} {m['wall_s']:7.1f} "
              f"{m['peak_rss_mb']:7.0f}  {starts}")
    for speed in args.speeds:
        a, b = results[f"{speed:g} single"], results[f"{speed:g} strategy"]
        print(f"{speed:g} m/s: objective single / strategy {a['objective'] / b['objective']:.2f}, "
              f"wall single / strategy {a['wall_s'] / b['wall_s']:.2f}")
    (work / "bench_strategy.json").write_text(json.dumps(results, indent=1, default=str))
    print(f"report: {work / 'bench_strategy.json'}")


if __name__ == "__main__":
    main()
