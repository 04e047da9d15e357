"""The QoS profiles of the nodes, by name, and QoS between the graph and bags (offered profiles as
rosbag2 stores them, and profiles to match)."""
from __future__ import annotations

import yaml
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from treadgait_ros.recording.qos import qos_dict

DEPTH = 100  # messages a recorder or replay subscription/publisher may queue

# the last message stays for late joiners: solutions, trajectories, robot description, tf_static
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# commands, status and playback streams: reliable, volatile, a short queue
STREAM = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def offered_profiles(endpoints) -> list[dict]:
    """The offered QoS of each publisher (rclpy TopicEndpointInfo) as rosbag2 version 9 writes it."""
    return [
        qos_dict(
            history=info.qos_profile.history.name.lower(),
            depth=info.qos_profile.depth,
            reliability=info.qos_profile.reliability.name.lower(),
            durability=info.qos_profile.durability.name.lower(),
            liveliness=info.qos_profile.liveliness.name.lower(),
        )
        for info in endpoints
    ]


def matching_qos(profiles: list[dict]) -> QoSProfile:
    """A profile compatible with every offered one: reliable / transient local only if all are."""
    reliable = bool(profiles) and all(p.get("reliability") == "reliable" for p in profiles)
    latched = bool(profiles) and all(p.get("durability") == "transient_local" for p in profiles)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=DEPTH,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def profiles_from_yaml(text: str) -> list[dict]:
    """Offered profiles from the YAML text a bag's channel stores ([] if none)."""
    return list(yaml.safe_load(text) or []) if text else []
