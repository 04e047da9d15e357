"""Replay node: republishes a rosbag2 bag's messages, exact bytes, at their recorded pace.

Each topic gets a publisher of its recorded type with a QoS matching the recorded publishers'
(so /robot_description stays transient local), all made before the first message. Publishing
starts `start_delay` s after the `wait_for` topics have subscribers (`/topic:N`: N of them);
`rate` scales the pace;
the node exits after the last message (or loops).
"""
from __future__ import annotations

import sys
import time

from rclpy.node import Node
from rclpy.parameter import Parameter

from treadgait_ros.errors import InputError
from treadgait_ros.nodes import declare, message_class
from treadgait_ros.nodes.lifecycle import close, create, flush, spin_while
from treadgait_ros.nodes.qos import matching_qos, profiles_from_yaml
from treadgait_ros.recording.reader import BagReader

TICK = 0.005  # s, period of the publishing timer


def _subscriber_counts(entries) -> dict[str, int]:
    """`/topic` or `/topic:N` entries -> {topic: subscribers needed (1 by default)}."""
    counts = {}
    for entry in entries:
        topic, colon, n = entry.partition(":")
        if colon and not (n.isdigit() and int(n) >= 1):
            raise InputError(f"parameter 'wait_for': '{entry}' must be /topic or /topic:N with N >= 1")
        counts[topic] = int(n) if colon else 1
    return counts


class ReplayNode(Node):
    """Publishes the messages of `bag` whose topic is in `topics` (all if empty)."""

    def __init__(self, **node_options):
        super().__init__("replay", **node_options)
        self.reader = BagReader(declare(self, "bag", "", "bag folder (or .mcap file) to replay"))
        self.rate = declare(self, "rate", 1.0, "pace relative to the recording (2.0: twice as fast)")
        self.loop = declare(self, "loop", False, "start again after the last message")
        self.only = set(declare(self, "topics", Parameter.Type.STRING_ARRAY, "topics to replay; unset: all")
                        or [])
        self.delay = declare(self, "start_delay", 1.0, "s to wait before the first message (for discovery)")
        self.wait_for = _subscriber_counts(declare(
            self, "wait_for", Parameter.Type.STRING_ARRAY,
            "topics that must have a subscriber (/topic:N: N) before the first message") or [])
        self.wait_timeout = declare(self, "wait_timeout", 10.0, "s to wait for those subscribers at most")
        if not self.rate > 0:
            raise InputError(f"parameter 'rate' must be > 0, got {self.rate}")
        self.publishers_by_topic: dict[str, object] = {}
        topics = self.reader.scan()
        if not any(topic.count for topic in topics.values()):
            raise InputError(f"bag '{self.reader.path}': holds no readable message")
        for topic in topics.values():   # every publisher first: subscribers match while we wait
            self._publisher(topic.name, topic.type_name)
        self.published = 0
        self.done = False
        self.waiting_since = time.monotonic()
        self.next = None   # the next message to publish, once started
        self.create_timer(TICK, self._tick)
        self.get_logger().info(f"replaying {self.reader.path} ({len(self.reader.files)} files) at x{self.rate}")

    def _restart(self, start: float) -> None:
        """Begin (again) at the bag's first message, due at monotonic time start."""
        self.messages = self.reader.messages()
        self.next = next(self.messages)
        self.start, self.first_ns = start, self.next.log_time_ns

    def _ready(self, now: float) -> bool:
        """True once every `wait_for` topic has its subscribers (or the wait timed out)."""
        missing = [t for t, n in self.wait_for.items() if self.publishers_by_topic.get(t) is None
                   or self.publishers_by_topic[t].get_subscription_count() < n]
        if missing and now - self.waiting_since < self.wait_timeout:
            return False
        if missing:
            self.get_logger().warning(f"no subscriber after {self.wait_timeout:.1f} s on {', '.join(missing)}; replaying")
        self.wait_for = {}
        return True

    def _tick(self) -> None:
        """Publish every message that is due (once the awaited subscribers are there)."""
        now = time.monotonic()
        if self.next is None and not self.done:
            if not self._ready(now):
                return
            self._restart(now + self.delay)
        while self.next is not None and self._due(self.next) <= now:
            publisher = self._publisher(self.next.topic, self.next.type_name)
            if publisher is not None:
                publisher.publish(bytes(self.next.data))
                self.published += 1
            self.next = next(self.messages, None)
        if self.next is None:
            if self.reader.truncated:
                self.get_logger().warning(f"stopped early in truncated files: {self.reader.truncated}")
            if self.loop:
                self._restart(now)
            else:
                self.done = True

    def _due(self, message) -> float:
        """Monotonic time at which message is due."""
        return self.start + (message.log_time_ns - self.first_ns) * 1e-9 / self.rate

    def _publisher(self, topic: str, type_name: str):
        """The publisher of topic (made on first use); None for a topic not replayed."""
        if topic not in self.publishers_by_topic:
            self.publishers_by_topic[topic] = None
            if self.only and topic not in self.only:
                return None
            try:
                cls = message_class(type_name)
            except InputError as err:
                self.get_logger().error(f"cannot replay {topic}: {err}")
                return None
            profiles = profiles_from_yaml(self.reader.topics[topic].qos_profiles)
            self.publishers_by_topic[topic] = self.create_publisher(cls, topic, matching_qos(profiles))
        return self.publishers_by_topic[topic]


def main(args=None, overrides: list[Parameter] | None = None) -> int:
    """Run a replay to its end (`treadgait replay BAG`): exit 0 when done or interrupted, 2 for bad input.

    overrides: parameter values that take precedence over --ros-args ones.
    """
    node = create("replay", lambda: ReplayNode(parameter_overrides=overrides or []), args)
    if node is None:
        return 2
    try:
        spin_while(node, lambda: not node.done, TICK)
        if node.done:
            node.get_logger().info(f"replayed {node.published} messages")
            flush(node.publishers_by_topic.values())  # the last messages reach every subscriber
    finally:
        close(node)
    return 0


if __name__ == "__main__":
    sys.exit(main())
