"""`treadgait replay BAG`: republish a rosbag2 bag on the ROS graph (no `ros2 bag` here)."""
from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    """Register the `replay` subcommand."""
    parser = subparsers.add_parser(
        "replay",
        help="republish a recorded bag",
        description="Republish the messages of a rosbag2 MCAP bag (exact bytes, recorded pace). "
                    "DDS stays on loopback unless ROS_AUTOMATIC_DISCOVERY_RANGE says otherwise.",
    )
    parser.add_argument("bag", help="bag folder (or a single .mcap file)")
    parser.add_argument("--rate", type=float, default=1.0, help="pace relative to the recording (default 1)")
    parser.add_argument("--loop", action="store_true", help="start again after the last message")
    parser.add_argument("--topics", nargs="+", metavar="TOPIC", help="replay only these topics")
    parser.add_argument("--start-delay", type=float, default=1.0,
                        help="s to wait before the first message, for subscribers to connect (default 1)")
    parser.add_argument("--wait-for", nargs="+", metavar="TOPIC", default=[],
                        help="wait (at most 10 s) until these topics have a subscriber (TOPIC:N: N "
                             "subscribers), then start")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Replay the bag to its end; the exit code of the replay node."""
    from rclpy.parameter import Parameter

    from treadgait_ros.nodes import replay

    overrides = [
        Parameter("bag", value=str(args.bag)),
        Parameter("rate", value=float(args.rate)),
        Parameter("loop", value=bool(args.loop)),
        Parameter("start_delay", value=float(args.start_delay)),
    ]
    if args.wait_for:
        overrides.append(Parameter("wait_for", value=list(args.wait_for)))
    if args.topics:
        overrides.append(Parameter("topics", value=list(args.topics)))
    return replay.main(args=[], overrides=overrides)
