"""Read a rosbag2 MCAP bag, also one its recorder never finished.

Files come from metadata.yaml when it exists, else every `*.mcap` in the folder in split order.
Each file is read as a stream of records, so one without summary or footer (a killed recorder)
or cut short mid-record gives every message of its complete chunks; `truncated` lists such files.
"""
from __future__ import annotations

import re
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from collections.abc import Callable, Iterator

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from zstandard import ZstdError

from treadgait_ros.errors import InputError


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: topic, type `pkg/msg/Name`, CDR bytes, receive time [ns since epoch]."""

    topic: str
    type_name: str
    data: bytes
    log_time_ns: int


@dataclass
class BagTopic:
    """A topic as recorded: type, schema text (ros2msg), offered QoS (rosbag2 YAML text), count,
    RIHS01 type hash (the channel's topic_type_hash; empty when it has none)."""

    name: str
    type_name: str
    definition: str
    qos_profiles: str
    count: int = 0
    type_hash: str = ""


class BagReader:
    """A bag folder (or a single .mcap file). Iterate `messages()`; afterwards `topics` holds what
    was read and `truncated` the files that ended mid-record."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.metadata: dict | None = None
        self.topics: dict[str, BagTopic] = {}
        self.truncated: list[Path] = []
        if self.path.is_file():
            self.files = [self.path]
            return
        if not self.path.is_dir():
            raise InputError(f"bag '{self.path}': no such folder or file")
        meta = self.path / "metadata.yaml"
        if meta.is_file():
            self.metadata = yaml.safe_load(meta.read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
            self.files = [self.path / name for name in self.metadata["relative_file_paths"]]
        else:
            self.files = split_files(self.path)
            if not self.files:
                raise InputError(f"bag '{self.path}': holds neither metadata.yaml nor a .mcap file")

    def messages(self) -> Iterator[BagMessage]:
        """Every readable message in file order (time order within a file)."""
        self.topics, self.truncated = {}, []
        for path in self.files:
            yield from self._read_file(path)

    def scan(self) -> dict[str, BagTopic]:
        """Read the whole bag once; its topics (with message counts)."""
        for _ in self.messages():
            pass
        return self.topics

    def read_all(self) -> list[BagMessage]:
        """All readable messages as a list."""
        return list(self.messages())

    def _read_file(self, path: Path) -> Iterator[BagMessage]:
        """Messages of one file, stopping quietly at a cut-off record (noted in `truncated`)."""
        schemas: dict[int, Schema] = {}
        channels: dict[int, Channel] = {}
        for record in mcap_records(path, lambda: self.truncated.append(path)):
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                channels[record.id] = record
                self._note_topic(record, schemas[record.schema_id])
            elif isinstance(record, Message):
                channel = channels[record.channel_id]
                self.topics[channel.topic].count += 1
                yield BagMessage(channel.topic, schemas[channel.schema_id].name,
                                 record.data, record.log_time)

    def _note_topic(self, channel: Channel, schema: Schema) -> None:
        """Record a channel's topic the first time it is seen."""
        if channel.topic not in self.topics:
            self.topics[channel.topic] = BagTopic(
                channel.topic, schema.name, schema.data.decode("utf-8"),
                channel.metadata.get("offered_qos_profiles", ""),
                type_hash=channel.metadata.get("topic_type_hash", ""))


MCAP_MAGIC = b"\x89MCAP0\r\n"


def mcap_records(path: Path, truncated: Callable[[], None] | None = None) -> Iterator:
    """The records of one MCAP file in file order, chunks decompressed (CRCs checked), up to
    the first record cut off or corrupt, where it stops and calls `truncated()`; so does a file
    cut before the end of its magic (a writer killed as it began: no records). InputError for
    a file that does not begin as MCAP."""
    with path.open("rb") as stream:
        start = stream.read(len(MCAP_MAGIC))
        if start != MCAP_MAGIC:
            if len(start) < len(MCAP_MAGIC) and MCAP_MAGIC.startswith(start):
                if truncated is not None:
                    truncated()
                return
            raise InputError(f"'{path}': not an MCAP file (no MCAP magic at its start)")
        stream.seek(0)
        try:
            yield from StreamReader(stream, validate_crcs=True).records
        except (McapError, struct.error, ZstdError, zlib.error, EOFError):
            if truncated is not None:
                truncated()


def split_files(folder: Path) -> list[Path]:
    """The `*.mcap` files of a bag folder in split order."""
    return sorted(folder.glob("*.mcap"), key=_split_index)


def _split_index(path: Path) -> tuple[int, str]:
    """Sort key of a split file `<bag>_<i>.mcap`: i, then the name."""
    match = re.search(r"_(\d+)\.mcap$", path.name)
    return (int(match.group(1)) if match else -1, path.name)
