"""Latency of the planner for cached speeds: belt-speed command -> first GaitSolution received.

    source scripts/ros_env.sh   # loopback-only DDS, a domain id, treadgait_msgs importable
    .venv/bin/python -m benchmarks.bench_planner_latency [--intervals 10] [--commands 20]

Solves two speeds with the library into a fresh cache folder (timing the uncached solves: cold =
tracking + prediction with the solver builds, warm = a prediction warm-started at the other
speed), starts the planner node in its own process on that cache, then alternates commands
between the two speeds, each time waiting for the GaitSolution of the commanded speed. Prints
the median and maximum latency [ms] and their ratio to the uncached (warm) solve time.
"""
from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from treadgait_ros.nodes import use_loopback_defaults
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.gait_settings import load_gait_settings

SPEEDS = (1.0, 1.3)   # m/s
BUDGET_MS = 100.0


def seed(folder: Path, intervals: int) -> tuple[float, float]:
    """Solve SPEEDS into a cache at folder; (cold, warm) wall times [s]."""
    service = GaitService(load_gait_settings().with_overrides(intervals=intervals), cache_folder=folder)
    times, guess = [], None
    for speed in SPEEDS:
        start = time.perf_counter()
        result = service.predict(service.surface(speed), guess)
        times.append(time.perf_counter() - start)
        if not result.measures["converged"]:
            raise SystemExit(f"seed solve at {speed} m/s did not converge ({result.measures['status']})")
        service.cache.put(speed, result.half, result.measures)
        guess = result.half
    return times[0], times[1]


def measure(params: Path, commands: int) -> list[float]:
    """Latencies [s] of `commands` alternating commands to a planner on params."""
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64
    from treadgait_msgs.msg import GaitSolution

    planner = subprocess.Popen([sys.executable, "-m", "treadgait_ros.nodes.planner", "--ros-args",
                                "--params-file", str(params)], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    rclpy.init()
    node = rclpy.create_node("bench_planner_latency")
    received: list[tuple[float, float]] = []
    node.create_subscription(GaitSolution, "/gait/solution", lambda m: received.append((time.perf_counter(), m.belt_speed)),
                             QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    publisher = node.create_publisher(Float64, "/treadmill/belt_speed_cmd", 10)
    latencies = []
    try:
        deadline = time.monotonic() + 60.0
        while publisher.get_subscription_count() == 0 or node.count_publishers("/gait/solution") == 0:
            if time.monotonic() > deadline or planner.poll() is not None:
                raise SystemExit("the planner did not come up within 60 s")
            rclpy.spin_once(node, timeout_sec=0.05)
        for i in range(commands):
            speed = SPEEDS[i % 2]
            seen = len(received)
            sent = time.perf_counter()
            publisher.publish(Float64(data=speed))
            while not any(abs(s - speed) < 1e-9 for _, s in received[seen:]):
                if time.perf_counter() - sent > 10.0:
                    raise SystemExit(f"no GaitSolution for {speed} m/s within 10 s")
                rclpy.spin_once(node, timeout_sec=0.001)
            latencies.append(next(t for t, s in received[seen:] if abs(s - speed) < 1e-9) - sent)
            end = time.perf_counter() + 0.2
            while time.perf_counter() < end:
                rclpy.spin_once(node, timeout_sec=0.01)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        planner.send_signal(signal.SIGINT)
        planner.wait(30)
    return latencies


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=10, help="mesh intervals of the planner (default 10)")
    parser.add_argument("--commands", type=int, default=20, help="commands to time (default 20)")
    args = parser.parse_args(argv)
    use_loopback_defaults()
    os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
    try:
        import treadgait_msgs.msg  # noqa: F401
    except ImportError:
        print("treadgait_msgs is not importable: run scripts/build_ros.sh and `source scripts/ros_env.sh` first",
              file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        cold, warm = seed(Path(tmp) / "cache", args.intervals)
        params = Path(tmp) / "planner.yaml"
        params.write_text(yaml.safe_dump({"planner": {"ros__parameters": {
            "intervals": args.intervals, "cache_folder": str(Path(tmp) / "cache")}}}))
        latencies = measure(params, args.commands)
    ms = [1e3 * t for t in latencies]
    median, worst = statistics.median(ms), max(ms)
    print(f"mesh {args.intervals} intervals; uncached solves: cold {cold:.1f} s (tracking + prediction, solver "
          f"builds), warm {warm:.1f} s")
    print(f"cached command -> GaitSolution over {len(ms)} commands: median {median:.1f} ms, max {worst:.1f} ms "
          f"(budget {BUDGET_MS:.0f} ms); median / warm solve = {median / 1e3 / warm:.2e}, "
          f"median / cold solve = {median / 1e3 / cold:.2e}")
    return 0 if worst < BUDGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
