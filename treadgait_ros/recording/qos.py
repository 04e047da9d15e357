"""Offered QoS profiles as rosbag2 (metadata version 9) stores them: one mapping per publisher."""
from __future__ import annotations

# rmw's "unspecified" duration, as rosbag2 writes an infinite deadline, lifespan or lease.
INFINITE = {"sec": 2147483647, "nsec": 4294967295}


def qos_dict(
    history: str = "keep_last",
    depth: int = 10,
    reliability: str = "reliable",
    durability: str = "volatile",
    liveliness: str = "automatic",
) -> dict:
    """One offered QoS profile; policy names in lower case as in rosbag2 (e.g. transient_local)."""
    return {
        "history": history,
        "depth": int(depth),
        "reliability": reliability,
        "durability": durability,
        "deadline": dict(INFINITE),
        "lifespan": dict(INFINITE),
        "liveliness": liveliness,
        "liveliness_lease_duration": dict(INFINITE),
        "avoid_ros_namespace_conventions": False,
    }
