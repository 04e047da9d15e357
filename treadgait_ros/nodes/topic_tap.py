"""Raw subscriptions of a node to the topics it wants, made as they appear in the graph: the
recorder's and the live view's way in. Each topic gets a QoS compatible with its publishers'
(nodes/qos.matching_qos) and delivers the CDR bytes as published."""
from __future__ import annotations

import time
from collections.abc import Callable

from treadgait_ros.errors import InputError
from treadgait_ros.nodes import message_class
from treadgait_ros.nodes.qos import matching_qos, offered_profiles


def resolve_topics(node, topics, parameter: str = "topics") -> list[str]:
    """Fully qualified names: relative ones in the node's namespace (its suite's), absolute ones
    as given; InputError naming the parameter for an invalid name."""
    try:
        return [node.resolve_topic_name(t) for t in topics]
    except Exception as err:  # rclpy's name validation: InvalidTopicNameException and kin
        raise InputError(f"parameter '{parameter}': {err}") from None


class TopicTap:
    """Subscribes `node` to each of `wanted` once it exists: on_topic(topic, type_name,
    offered QoS profiles) first (an InputError there skips the topic, logged), then
    on_message(topic, CDR bytes, receive time [ns since epoch]) for every message. discover()
    searches the graph (call it from a timer); a topic still missing after `timeout` s is
    warned about once, and still watched for."""

    def __init__(self, node, wanted: list[str], on_topic: Callable, on_message: Callable, timeout: float,
                 verb: str = "recording"):
        """verb: what the node does with the topics, in its log lines ('recording', 'serving')."""
        self.node, self.wanted, self.verb = node, list(wanted), verb
        self.on_topic, self.on_message = on_topic, on_message
        self.subscriptions: dict[str, object] = {}   # topic -> subscription (None: skipped)
        self.started, self.timeout, self.warned = time.monotonic(), timeout, False

    def discover(self) -> None:
        """Subscribe to every wanted topic that has appeared; warn once about the missing ones."""
        types = dict(self.node.get_topic_names_and_types())
        for topic in self.wanted:
            if topic not in self.subscriptions and topic in types:
                self._subscribe(topic, types[topic])
        missing = [t for t in self.wanted if t not in self.subscriptions]
        if missing and not self.warned and time.monotonic() - self.started > self.timeout:
            self.warned = True
            self.node.get_logger().warning(
                f"not seen after {self.timeout:.1f} s: {', '.join(missing)}; {self.verb} the others, still watching")

    def _subscribe(self, topic: str, type_names: list[str]) -> None:
        logger = self.node.get_logger()
        if len(type_names) > 1:
            logger.warning(f"topic {topic} has several types {type_names}; {self.verb} {type_names[0]}")
        type_name = type_names[0]
        profiles = offered_profiles(self.node.get_publishers_info_by_topic(topic))
        try:
            self.on_topic(topic, type_name, profiles)
            cls = message_class(type_name)
        except InputError as err:
            logger.error(f"{topic}: not {self.verb} it: {err}")
            self.subscriptions[topic] = None
            return
        self.subscriptions[topic] = self.node.create_subscription(
            cls, topic, lambda data, name=topic: self.on_message(name, data, time.time_ns()),
            matching_qos(profiles), raw=True)
