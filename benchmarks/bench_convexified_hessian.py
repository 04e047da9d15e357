"""Convexified cost Hessians beside exact ones: cold and warm predictions, in one process.

    .venv/bin/python -m benchmarks.bench_convexified_hessian [--config FILE]
        [--speed 1.2] [--to 1.3] [--intervals 50] [--warm-levels 1]

With the settings of --config (laid over config/gait.yaml), twice: its strategy.convexified_costs
as they are, and none (every Hessian exact). Each solves --speed cold, then --to warm from its
own cold optimum (--warm-levels 1: one level, strategy.warm_coarse_intervals 0; 2: the file's two
levels). Prints objective, IPOPT iterations and solve seconds of each, and the ratios
convexified / exact. Run with TREADGAIT_THREADS=1 for one-thread timings.
"""
from __future__ import annotations

import argparse
import os
import platform
import time

from treadgait_ros.planning import GaitService


def progress(stage: str, info) -> None:
    """Every 50th IPOPT iteration of a stage, on stdout."""
    if info.iteration % 50 == 0:
        print(f"  [{stage}] iteration {info.iteration:5d} objective {info.objective:.5e} "
              f"infeasibility {info.infeasibility:.1e} {info.elapsed_s:7.1f} s", flush=True)


def timed(service: GaitService, speed: float, guess=None):
    """(result, wall s) of one prediction on the treadmill."""
    start = time.perf_counter()
    result = service.predict(service.surface(speed), guess, progress)
    return result, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None, help="gait settings laid over config/gait.yaml (default: none)")
    parser.add_argument("--speed", type=float, default=1.2)
    parser.add_argument("--to", type=float, default=1.3)
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--warm-levels", type=int, choices=(1, 2), default=1)
    args = parser.parse_args()
    base = GaitService.from_files(config=args.config, intervals=args.intervals)
    if args.warm_levels == 1:
        base = base.with_settings(warm_coarse_intervals=0)
    elif base.settings.warm_coarse_mesh is None:
        raise SystemExit(f"{args.config}: --warm-levels 2 needs strategy.warm_coarse_intervals below --intervals "
                         f"({args.intervals}), got {base.settings.warm_coarse_intervals}")
    if not base.settings.convexified_costs:
        raise SystemExit(f"{args.config}: strategy.convexified_costs is empty: nothing to compare")
    variants = {"convexified": base, "exact": base.with_settings(convexified_costs=())}
    rows = {}
    for name, service in variants.items():
        cold, cold_s = timed(service, args.speed)
        print(f"[{name}] cold {args.speed:g} m/s: {cold.measures['iterations']} iterations, {cold_s:.1f} s", flush=True)
        warm, warm_s = timed(service, args.to, cold.half)
        print(f"[{name}] warm {args.to:g} m/s: {warm.measures['iterations']} iterations, {warm_s:.1f} s", flush=True)
        rows[name] = (cold, cold_s, warm, warm_s)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"{os.environ.get('TREADGAIT_THREADS', 'all')} threads; {args.config}, {args.intervals} intervals, "
          f"treadmill; convexified: {', '.join(base.settings.convexified_costs)}; warm in {args.warm_levels} level(s)")
    print(f"{'':>12} {'cold ' + format(args.speed, 'g'):>28} {'warm ' + format(args.to, 'g'):>28}")
    print(f"{'':>12} {'objective':>10} {'its':>6} {'s':>8}  {'objective':>10} {'its':>6} {'s':>8}  step m cold / warm")
    for name, (cold, cold_s, warm, warm_s) in rows.items():
        print(f"{name:>12} {cold.measures['objective']:10.5f} {cold.measures['iterations']:6d} {cold_s:8.1f}  "
              f"{warm.measures['objective']:10.5f} {warm.measures['iterations']:6d} {warm_s:8.1f}  "
              f"{cold.measures['step_length_m']:.3f} / {warm.measures['step_length_m']:.3f}"
              + ("" if cold.half.success and warm.half.success else "  (not converged)"))
    (c, cs, w, ws), (e, es, v, vs) = rows["convexified"], rows["exact"]
    print(f"convexified / exact: cold objective {c.measures['objective'] / e.measures['objective']:.3f}, "
          f"iterations {c.measures['iterations'] / e.measures['iterations']:.2f}, wall {cs / es:.2f}; "
          f"warm objective {w.measures['objective'] / v.measures['objective']:.3f}, "
          f"iterations {w.measures['iterations'] / v.measures['iterations']:.2f}, wall {ws / vs:.2f}")
    print(f"warm / cold wall: convexified {ws / cs:.2f}, exact {vs / es:.2f}")


if __name__ == "__main__":
    main()
