"""Gait prediction under mesh refinement: does the answer settle as the mesh grows.

    .venv/bin/python -m benchmarks.bench_gait_mesh [--intervals 10 20 40] [--speed 1.2] [--scheme radau]

Solves the treadmill prediction on each mesh, each started from the previous (coarser)
solution, and prints objective, step time and length, peak vertical GRF, IPOPT iterations and
time, and the joint-angle RMSE (deg, over the gait cycle) against the finest mesh; times as
ratios to the coarsest solve.
"""
from __future__ import annotations

import argparse

from treadgait_ros.metrics.gait_cycle import curve_rmse
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.surface import Surface
from treadgait_ros.problems.gait_settings import load_gait_settings


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, nargs="+", default=[10, 20, 40])
    parser.add_argument("--speed", type=float, default=1.2)
    parser.add_argument("--scheme", default=None)
    args = parser.parse_args()
    base = load_gait_settings().with_overrides(scheme=args.scheme)
    model = base.load_model()
    surface = Surface("treadmill", args.speed)
    results, guess = {}, None
    for n in sorted(args.intervals):
        predictor = GaitPredictor(model, base.with_overrides(intervals=n))
        results[n] = predictor.predict(surface, guess)
        guess = results[n].half
    finest = results[max(results)]
    first = results[min(results)].measures["solve_time_s"]
    print(f"{'mesh':>5} {'objective':>10} {'step s':>7} {'step m':>7} {'vGRF BW':>8} {'iters':>6} "
          f"{'time ratio':>10} {'hip':>6} {'knee':>6} {'ankle':>6} (deg RMSE vs finest)")
    for n, r in results.items():
        m, d = r.measures, curve_rmse(model, r, finest)
        print(f"{n:5d} {m['objective']:10.6f} {m['step_time_s']:7.4f} {m['step_length_m']:7.4f} "
              f"{m['peak_vgrf_bw']:8.3f} {m['iterations']:6d} {m['solve_time_s'] / first:10.2f} "
              f"{d['hip_flexion_r']:6.2f} {d['knee_angle_r']:6.2f} {d['ankle_angle_r']:6.2f}"
              f"  {'converged' if m['converged'] else m['status']}")


if __name__ == "__main__":
    main()
