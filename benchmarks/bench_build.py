"""Solver build per gait problem, with the per-point derivative cache empty and then full.

    .venv/bin/python -m benchmarks.bench_build [--intervals 50] [--repeats 2]

Each measurement is a fresh process that loads the bundled model and builds the predictive
problems of both frames (transcription with its derivatives, then its IPOPT solver: a solve
capped at 0 iterations), as a cold `predict` does. The first run of each pair starts from an
empty cache folder (collocation/point_derivatives, TREADGAIT_FUNCTION_CACHE), the second from
the entries the first wrote. Prints the build seconds of each problem and the ratio
cached / built.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

CHILD = """
import json, sys
from treadgait_ros.collocation import SolverOptions
from treadgait_ros.models import load_model
from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.problems.surface import Surface
settings = load_gait_settings().with_overrides(intervals=int(sys.argv[1]))
predictor = GaitPredictor(settings.load_model(), settings)
out = {}
for kind in ("overground", "treadmill"):
    problem = predictor.problem("predictive", kind)
    problem.solve(Surface(kind, 1.2), None, SolverOptions(max_iter=0))
    out[kind] = {"build_s": problem.build_time_s, "from_cache": problem.transcription.nlp.derivatives_from_cache}
print(json.dumps(out))
"""


def build_once(intervals: int, cache: Path) -> dict:
    # no background compile (collocation.compiled_functions): it would run beside the next build
    env = dict(os.environ, TREADGAIT_FUNCTION_CACHE=str(cache), TREADGAIT_THREADS="1", TREADGAIT_COMPILE="off")
    done = subprocess.run([sys.executable, "-c", CHILD, str(intervals)], capture_output=True, text=True, env=env,
                          check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    print(f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
          f"{args.intervals} intervals, one evaluation thread")
    print(f"{'run':>4} {'problem':>11} {'built s':>8} {'cached s':>9} {'cached/built':>13}")
    for run in range(args.repeats):
        with tempfile.TemporaryDirectory() as folder:
            built, cached = build_once(args.intervals, Path(folder)), build_once(args.intervals, Path(folder))
        for kind in built:
            assert not built[kind]["from_cache"], built
            assert cached[kind]["from_cache"], cached
            b, c = built[kind]["build_s"], cached[kind]["build_s"]
            print(f"{run + 1:>4} {kind:>11} {b:8.2f} {c:9.2f} {c / b:13.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
