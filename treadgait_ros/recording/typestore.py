"""Message types of a bag from its own schemas, so bags decode without ROS installed."""
from __future__ import annotations

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from treadgait_ros.recording.reader import BagReader


def bag_typestore(reader: BagReader):
    """A rosbags typestore (Jazzy's types) that also knows every type the bag's schemas define
    (call after the reader has read or scanned the bag)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    for topic in reader.topics.values():
        if topic.type_name not in store.fielddefs:
            types = get_types_from_msg(topic.definition, topic.type_name)
            store.register({k: v for k, v in types.items() if k not in store.fielddefs})
    return store
