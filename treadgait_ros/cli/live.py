"""`treadgait live`: serve the node suite's topics to Foxglove over WebSocket while they are published."""
from __future__ import annotations

import argparse

from treadgait_ros.visualization.live_server import DEFAULT_PORT, check_host


def add_parser(subparsers) -> None:
    """Register `live`."""
    p = subparsers.add_parser(
        "live", help="serve the suite's topics to Foxglove (WebSocket, loopback)",
        description="Serve the planner's, protocol's and recorder's topics over Foxglove's WebSocket "
                    "protocol, with the schemas the bags store: open ws://HOST:PORT in Foxglove with the "
                    "layout config/foxglove/treadgait.json. Runs until Ctrl-C.")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1; "
                   "a non-loopback one only with --allow-remote)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT}; 0: any free one)")
    p.add_argument("--allow-remote", action="store_true", help="let other machines connect")
    p.add_argument("--topics", nargs="+", metavar="TOPIC", help="topics to serve (default: the whole suite's)")
    p.add_argument("--namespace", default=None, help="the suite's namespace (e.g. /lab1)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Serve until interrupted; the exit code of the live node."""
    check_host(args.host, args.allow_remote)   # refused before ROS starts
    from rclpy.parameter import Parameter

    from treadgait_ros.nodes import live

    overrides = [Parameter("live_host", value=args.host), Parameter("live_port", value=int(args.port)),
                 Parameter("live_allow_remote", value=bool(args.allow_remote))]
    if args.topics:
        overrides.append(Parameter("live_topics", value=list(args.topics)))
    ros_args = ["--ros-args", "-r", f"__ns:={args.namespace}"] if args.namespace else []
    return live.main(args=ros_args, overrides=overrides)
