"""Recorder node: records configured topics, exact bytes, into a rosbag2 MCAP bag.

Each topic's type and its publishers' QoS come from the graph; a raw subscription gives the
CDR bytes as published. A configured topic that has not appeared after `topic_timeout` s is
warned about and still watched for. Chunks reach the disk every `flush_period` s (or per
`chunk_size` bytes), so a killed recorder loses at most that. SIGINT / SIGTERM close the bag
(summary and metadata.yaml); reaching `max_total_size`, or a disk that refuses a write, ends the
recording with an error and exit code 1, keeping everything written before.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import rclpy
from rclpy.node import Node

from treadgait_ros.errors import InputError
from treadgait_ros.graph import BELT_SPEED_TOPIC, PROTOCOL_STATUS_TOPIC
from treadgait_ros.nodes import declare
from treadgait_ros.nodes.lifecycle import close, create, spin_while
from treadgait_ros.nodes.topic_tap import TopicTap, resolve_topics
from treadgait_ros.recording.writer import BagFullError, BagWriter


class RecorderNode(Node):
    """Subscribes to `topics` as they appear and writes every message to one bag."""

    def __init__(self):
        super().__init__("recorder")
        topics = declare(self, "topics", [BELT_SPEED_TOPIC, PROTOCOL_STATUS_TOPIC], "topics to record")
        self.wanted = resolve_topics(self, topics)
        output = declare(self, "output", "", "bag folder to create; empty: bags/treadgait_<UTC time>")
        timeout = declare(self, "topic_timeout", 5.0, "s, warn about a topic not seen by then")
        discovery = declare(self, "discovery_period", 0.5, "s, how often the graph is searched")
        flush = declare(self, "flush_period", 1.0, "s, how often the open chunk goes to disk")
        if not output:
            output = time.strftime("bags/treadgait_%Y%m%d_%H%M%S", time.gmtime())
        for name, value in (("topic_timeout", timeout), ("discovery_period", discovery), ("flush_period", flush)):
            if not value > 0:
                raise InputError(f"parameter '{name}' must be > 0 s, got {value}")
        self.writer = BagWriter(
            Path(output),
            chunk_size=declare(self, "chunk_size", 1 << 20, "bytes of messages per chunk (before zstd)"),
            max_file_size=declare(self, "max_bag_size", 0, "bytes per file before a split; 0: no limit"),
            max_file_duration=declare(self, "max_bag_duration", 0.0, "s per file before a split; 0: no limit"),
            max_total_size=declare(self, "max_total_size", 0, "bytes of the whole bag (disk quota); 0: none"),
        )
        self.error: str | None = None
        self.tap = TopicTap(self, self.wanted, self._add_topic, self._record, timeout)
        self.create_timer(discovery, self.tap.discover)
        self.create_timer(flush, self._flush)
        self.get_logger().info(f"recording {', '.join(self.wanted)} into {self.writer.path} (if this "
                               f"process is killed: treadgait bag-repair {self.writer.path})")

    def _add_topic(self, topic: str, type_name: str, profiles: list[dict]) -> None:
        """A topic's entry in the bag (InputError: its type's definition cannot be found)."""
        self.writer.add_topic(topic, type_name, profiles)
        self.get_logger().info(f"recording {topic} [{type_name}]")

    def _record(self, topic: str, data: bytes, time_ns: int) -> None:
        """Write one message's bytes, stamped with the receive time [ns since epoch]."""
        if self.error is None:
            self._guard(lambda: self.writer.write(topic, data, time_ns))

    def _flush(self) -> None:
        """Send the open chunk to disk."""
        if self.error is None:
            self._guard(self.writer.flush)

    def _guard(self, action) -> None:
        """Run a bag operation; on BagFullError stop recording and remember the error."""
        try:
            action()
        except BagFullError as err:
            self.error = str(err)
            self.get_logger().error(self.error)

    def close(self) -> str:
        """Close the bag (summary, metadata.yaml); a line saying what it holds."""
        try:
            self.writer.close()
            outcome = f"bag {self.writer.path} closed"
        except BagFullError as err:
            self.error = outcome = str(err)
        return (f"{outcome}: {self.writer.message_count} messages, {len(self.writer.files)} files, "
                f"{self.writer.size} bytes")


def main(args=None) -> int:
    """Console script `recorder`: exit 0 on SIGINT / SIGTERM, 1 if the bag filled, 2 for bad parameters."""
    node = create("recorder", RecorderNode, args)
    if node is None:
        return 2
    try:
        spin_while(node, lambda: node.error is None)
    finally:
        summary = node.close()
        close(node)
    # after shutdown: a plain logger, since the node's /rosout publisher is gone
    logger = rclpy.logging.get_logger("recorder")
    (logger.error if node.error else logger.info)(summary)
    return 1 if node.error else 0


if __name__ == "__main__":
    sys.exit(main())
