"""Live view: the suite's topics served over Foxglove's WebSocket protocol while they are published.

A LiveView takes the topics raw from the graph (nodes/topic_tap, as the recorder does) and
serves them through a visualization.live_server.LiveServer with the schemas the bags store, so
config/foxglove/treadgait.json works live and on replay. The `live` node (`treadgait live`)
runs one on its own; the planner runs one in its process with `live_view: true`. Topics are
resolved in the node's namespace; the server listens on 127.0.0.1 unless told otherwise.
"""
from __future__ import annotations

import sys
import time

from rclpy.node import Node
from rclpy.parameter import Parameter

from treadgait_ros.graph import SUITE_TOPICS
from treadgait_ros.nodes import declare
from treadgait_ros.nodes.lifecycle import close, create, spin_while
from treadgait_ros.nodes.topic_tap import TopicTap, resolve_topics
from treadgait_ros.recording.typedefs import MessageDefinitions
from treadgait_ros.visualization.live_server import DEFAULT_PORT, LiveServer

DISCOVERY_PERIOD = 0.5   # s between searches of the graph for the topics
RESEND_PERIOD = 0.1      # s between re-sends of latched messages to new subscribers


class LiveView:
    """Serves `topics` (relative names in node's namespace) seen by `node` on host:port."""

    def __init__(self, node, topics, host: str = "127.0.0.1", port: int = DEFAULT_PORT,
                 allow_remote: bool = False, timeout: float = 5.0):
        self.definitions = MessageDefinitions()
        self.server = LiveServer(host, port, allow_remote, name=node.get_fully_qualified_name())
        self.tap = TopicTap(node, resolve_topics(node, topics, "live_topics"), self._add, self._forward, timeout,
                            verb="serving")
        node.create_timer(DISCOVERY_PERIOD, self.tap.discover)
        node.create_timer(RESEND_PERIOD, lambda: self.server.resend_latched(time.time_ns()))
        node.get_logger().info(f"live view on ws://{host}:{self.server.port} (Foxglove: open a connection, "
                               "Foxglove WebSocket; layout config/foxglove/treadgait.json)")

    def _add(self, topic: str, type_name: str, profiles: list[dict]) -> None:
        latched = bool(profiles) and all(p.get("durability") == "transient_local" for p in profiles)
        self.server.add_topic(topic, type_name, self.definitions.get(type_name).text, latched)

    def _forward(self, topic: str, data: bytes, time_ns: int) -> None:
        self.server.log(topic, data, time_ns)

    def close(self) -> None:
        """Stop serving."""
        self.server.stop()


def declare_live_view(node, default_enabled: bool) -> LiveView | None:
    """Declare the live-view parameters of a node and start its LiveView if enabled."""
    enabled = declare(node, "live_view", default_enabled, "serve the suite's topics to Foxglove over WebSocket")
    host = declare(node, "live_host", "127.0.0.1", "address the live view listens on (loopback unless live_allow_remote)")
    port = declare(node, "live_port", DEFAULT_PORT, "port of the live view (0: any free one)", low=0, high=65535)
    allow_remote = declare(node, "live_allow_remote", False, "let the live view listen on a non-loopback address")
    topics = declare(node, "live_topics", list(SUITE_TOPICS), "topics the live view serves")
    return LiveView(node, topics, host, port, allow_remote) if enabled else None


class LiveNode(Node):
    """A node that only serves the live view."""

    def __init__(self, **node_options):
        super().__init__("live", **node_options)
        self.live = declare_live_view(self, True)


def main(args=None, overrides: list[Parameter] | None = None) -> int:
    """Console script `live` (`treadgait live`): serve until SIGINT / SIGTERM; exit 2 for bad input."""
    node = create("live", lambda: LiveNode(parameter_overrides=overrides or []), args)
    if node is None:
        return 2
    try:
        spin_while(node, lambda: True)
    finally:
        if node.live is not None:
            node.live.close()
        close(node)
    return 0


if __name__ == "__main__":
    sys.exit(main())
