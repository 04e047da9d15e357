"""Message definitions for bags: the ros2msg text (with dependencies) and RIHS01 type hash of a type.

Standard types come from rosbags' Jazzy typestore; any other (e.g. treadgait_msgs) is read from
`<prefix>/share/<pkg>/msg/<Name>.msg` under the prefixes of AMENT_PREFIX_PATH, with the other
messages it references, so the hashes match the rosidl-generated ones.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from treadgait_ros.errors import InputError

_TYPE_NAME = re.compile(r"^([A-Za-z]\w*)/msg/([A-Za-z]\w*)$")
_CONTAINERS = (Nodetype.ARRAY, Nodetype.SEQUENCE)


@dataclass(frozen=True)
class MessageDefinition:
    """One type as a bag stores it: name `pkg/msg/Name`, ros2msg text, RIHS01 hash."""

    type_name: str
    text: str
    type_hash: str


class MessageDefinitions:
    """Looks up message definitions; prefixes default to AMENT_PREFIX_PATH's entries."""

    def __init__(self, prefixes: list[str | Path] | None = None):
        if prefixes is None:
            prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
        self.prefixes = [Path(p) for p in prefixes]
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        self._cache: dict[str, MessageDefinition] = {}

    def get(self, type_name: str) -> MessageDefinition:
        """The definition of `pkg/msg/Name`; InputError naming the type if it cannot be found."""
        if type_name not in self._cache:
            if not _TYPE_NAME.match(type_name):
                raise InputError(f"message type '{type_name}': expected the form pkg/msg/Name")
            self._ensure(type_name)
            text, _ = self.typestore.generate_msgdef(type_name, ros_version=2)
            self._cache[type_name] = MessageDefinition(type_name, text, self.typestore.hash_rihs01(type_name))
        return self._cache[type_name]

    def _ensure(self, type_name: str) -> None:
        """Register type_name and, recursively, the message types its fields name."""
        if type_name in self.typestore.fielddefs:
            return
        package, _, name = type_name.split("/")
        parsed = get_types_from_msg(self._find(package, name).read_text(encoding="utf-8"), type_name)
        self.typestore.register(parsed)
        for _, fields in parsed.values():
            for _, (kind, detail) in fields:
                element = detail if kind == Nodetype.NAME else detail[0][1] if kind in _CONTAINERS else None
                if isinstance(element, str) and _TYPE_NAME.match(element):
                    self._ensure(element)

    def _find(self, package: str, name: str) -> Path:
        """The .msg file of package/name under the prefixes."""
        for prefix in self.prefixes:
            path = prefix / "share" / package / "msg" / f"{name}.msg"
            if path.is_file():
                return path
        searched = ", ".join(str(p) for p in self.prefixes) or "(AMENT_PREFIX_PATH is empty)"
        raise InputError(f"message type '{package}/msg/{name}': no {name}.msg under share/{package}/msg in {searched}")
