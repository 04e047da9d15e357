"""A rosbag2 bag writer: MCAP files (profile ros2, schema ros2msg, CDR messages, zstd chunks).

Messages are exact CDR bytes (e.g. from a raw subscription). A chunk goes to the operating
system when it reaches `chunk_size` bytes or on `flush()`, so a killed process leaves every
flushed chunk readable (see reader.py). A file is split when, after a flush, it has reached
`max_file_size` bytes, or before a message `max_file_duration` s after the file's first one.
`max_total_size` bytes is a quota on the whole bag (what a full disk would impose): the write
that crosses it raises BagFullError with everything before it kept. close() writes each file's
summary and metadata.yaml (rosbag2 version 9).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from treadgait_ros.errors import InputError, ResourceError
from treadgait_ros.recording.typedefs import MessageDefinitions

ROSBAG2_VERSION = 9
LIBRARY = "treadgait_ros recording"
# Bytes a message adds to a chunk besides its data: its record header (31) and index entry (16).
RECORD_OVERHEAD = 47


class BagFullError(ResourceError):
    """The bag reached its size quota (max_total_size) or the disk is full; recorded data is kept."""


@dataclass
class _Topic:
    """A topic of the bag: name, type `pkg/msg/Name`, offered QoS profiles, message count."""

    name: str
    type_name: str
    qos_profiles: list[dict]
    count: int = 0


@dataclass
class _File:
    """One MCAP file of the bag and its bookkeeping (times in ns since the epoch)."""

    path: Path
    stream: object
    writer: Writer
    schemas: dict[str, int] = field(default_factory=dict)    # type name -> schema id
    channels: dict[str, int] = field(default_factory=dict)   # topic -> channel id
    count: int = 0
    start_ns: int | None = None
    end_ns: int = 0
    pending: int = 0   # bytes (data and record overhead) added to the open chunk since the last flush


class BagWriter:
    """Writes one rosbag2 bag directory `path` (which must not exist yet)."""

    def __init__(
        self,
        path: str | Path,
        *,
        chunk_size: int = 1 << 20,
        max_file_size: int = 0,
        max_file_duration: float = 0.0,
        max_total_size: int = 0,
        definitions: MessageDefinitions | None = None,
    ):
        self.path = Path(path)
        if self.path.exists():
            raise InputError(f"bag '{self.path}': exists already, not overwriting")
        for name, value in (("chunk_size", chunk_size), ("max_file_size", max_file_size),
                            ("max_total_size", max_total_size), ("max_file_duration", max_file_duration)):
            if not value >= 0:
                raise InputError(f"bag '{self.path}': {name} must be >= 0, got {value!r}")
        self.path.mkdir(parents=True)
        self.chunk_size = chunk_size
        self.max_file_size = max_file_size
        self.max_file_duration_ns = int(max_file_duration * 1e9)
        self.max_total_size = max_total_size
        self.definitions = definitions or MessageDefinitions()
        self.topics: dict[str, _Topic] = {}
        self._closed_files: list[dict] = []
        self._file: _File | None = None
        self._full = False

    # -- topics and messages ---------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, qos_profiles: list[dict] | None = None) -> None:
        """Declare a topic before writing to it; raises InputError for an unknown type.

        qos_profiles: the publishers' offered QoS, one recording.qos.qos_dict each; replay
        publishes alike from them.
        """
        if name in self.topics:
            if self.topics[name].type_name != type_name:
                raise InputError(f"topic '{name}': already in the bag as {self.topics[name].type_name}, not {type_name}")
            return
        self.definitions.get(type_name)
        self.topics[name] = _Topic(name, type_name, list(qos_profiles or []))
        if self._file is not None:
            self._register(self._file, self.topics[name])

    def write(self, topic: str, data: bytes, timestamp_ns: int) -> None:
        """Append one message's CDR bytes, received at timestamp_ns [ns since the epoch]."""
        if self._full:
            raise BagFullError(f"bag '{self.path}': full, message on '{topic}' not written")
        if topic not in self.topics:
            raise InputError(f"topic '{topic}': not declared with add_topic")
        current = self._current_file()
        if (self.max_file_duration_ns and current.start_ns is not None
                and timestamp_ns - current.start_ns >= self.max_file_duration_ns):
            self._finish_file()
            current = self._current_file()
        current.writer.add_message(
            channel_id=current.channels[topic], log_time=timestamp_ns, data=bytes(data),
            publish_time=timestamp_ns, sequence=self.topics[topic].count,
        )
        self.topics[topic].count += 1
        current.count += 1
        current.start_ns = timestamp_ns if current.start_ns is None else min(current.start_ns, timestamp_ns)
        current.end_ns = max(current.end_ns, timestamp_ns)
        current.pending += len(data) + RECORD_OVERHEAD
        if current.pending >= self.chunk_size:
            self.flush()

    @property
    def message_count(self) -> int:
        """Messages written so far, all topics."""
        return sum(topic.count for topic in self.topics.values())

    @property
    def size(self) -> int:
        """Bytes of the bag's files on disk (what the last flush or close left there)."""
        return sum(path.stat().st_size for path in self.files if path.exists())

    @property
    def files(self) -> list[Path]:
        """The MCAP files of the bag so far, in order."""
        names = [entry["path"] for entry in self._closed_files]
        return [self.path / n for n in names] + ([self._file.path] if self._file else [])

    def flush(self) -> None:
        """Write the open chunk to the operating system; split or stop at the size limits."""
        if self._file is None or self._file.pending == 0:
            return
        try:
            self._file.writer.flush()
        except OSError as err:
            self._full = True
            raise BagFullError(f"bag '{self.path}': cannot write {self._file.path.name} ({err.strerror})") from err
        self._file.pending = 0
        if self.max_total_size and self.size >= self.max_total_size:
            self._full = True
            raise BagFullError(
                f"bag '{self.path}': size limit max_total_size = {self.max_total_size} bytes reached "
                f"({self.size} bytes, {self.message_count} messages kept); recording stopped"
            )
        if self.max_file_size and self._file.path.stat().st_size >= self.max_file_size:
            self._finish_file()

    def close(self) -> None:
        """Finish the open file and write metadata.yaml; the bag is then complete."""
        if self._file is not None:
            try:
                self._finish_file()
            except OSError as err:
                raise BagFullError(f"bag '{self.path}': cannot finish its last file ({err.strerror})") from err
        write_metadata(self.path, self._metadata())

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- files -----------------------------------------------------------------------------
    def _current_file(self) -> _File:
        """The open MCAP file, opened (with every declared topic) on first use."""
        if self._file is None:
            path = self.path / f"{self.path.name}_{len(self._closed_files)}.mcap"
            stream = path.open("wb")
            # Chunks are closed by flush() only: never by the writer on its own.
            writer = Writer(stream, chunk_size=1 << 62, compression=CompressionType.ZSTD)
            writer.start(profile="ros2", library=LIBRARY)
            self._file = _File(path, stream, writer)
            for topic in self.topics.values():
                self._register(self._file, topic)
        return self._file

    def _register(self, file: _File, topic: _Topic) -> None:
        """Add the topic's schema and channel to file (schemas shared by topics of one type)."""
        definition = self.definitions.get(topic.type_name)
        if topic.type_name not in file.schemas:
            file.schemas[topic.type_name] = file.writer.register_schema(
                name=topic.type_name, encoding="ros2msg", data=definition.text.encode("utf-8"))
        qos = yaml.safe_dump(topic.qos_profiles, sort_keys=False) if topic.qos_profiles else ""
        file.channels[topic.name] = file.writer.register_channel(
            topic=topic.name, message_encoding="cdr", schema_id=file.schemas[topic.type_name],
            metadata={"offered_qos_profiles": qos, "topic_type_hash": definition.type_hash},
        )

    def _finish_file(self) -> None:
        """Write the open file's summary and footer; the next message opens the next file."""
        file, self._file = self._file, None
        self._closed_files.append(file_entry(file.path.name, file.start_ns or 0, file.end_ns, file.count))
        try:
            file.writer.finish()
        except OSError:
            _close_after_failure(file.stream)
            raise
        file.stream.close()

    def _metadata(self) -> dict:
        """The rosbag2 metadata.yaml document of the closed files."""
        return metadata_document(self._closed_files, [
            {"name": t.name, "type": t.type_name, "qos_profiles": t.qos_profiles,
             "type_hash": self.definitions.get(t.type_name).type_hash, "count": t.count}
            for t in self.topics.values()])


def file_entry(name: str, start_ns: int, end_ns: int, count: int) -> dict:
    """metadata.yaml's entry of one file: name, first and last message times [ns since epoch],
    message count."""
    return {"path": name, "starting_time": {"nanoseconds_since_epoch": start_ns},
            "duration": {"nanoseconds": max(0, end_ns - start_ns)}, "message_count": count}


def metadata_document(files: list[dict], topics: list[dict]) -> dict:
    """The rosbag2 metadata.yaml document (version 9) of a bag's files (file_entry each) and
    topics (name, type, qos_profiles: list of dicts, type_hash, count each)."""
    with_messages = [f for f in files if f["message_count"]]
    start = min((f["starting_time"]["nanoseconds_since_epoch"] for f in with_messages), default=0)
    end = max((f["starting_time"]["nanoseconds_since_epoch"] + f["duration"]["nanoseconds"]
               for f in with_messages), default=0)
    return {"rosbag2_bagfile_information": {
        "version": ROSBAG2_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": end - start},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(t["count"] for t in topics),
        "topics_with_message_count": [
            {"topic_metadata": {
                "name": t["name"], "type": t["type"], "serialization_format": "cdr",
                "offered_qos_profiles": t["qos_profiles"], "type_description_hash": t["type_hash"],
            }, "message_count": t["count"]}
            for t in topics
        ],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f["path"] for f in files],
        "files": files,
        "custom_data": {},
        "ros_distro": "jazzy",
    }}


def write_metadata(folder: Path, document: dict) -> Path:
    """Write metadata.yaml into a bag folder atomically."""
    tmp = folder / "metadata.yaml.tmp"
    tmp.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    return tmp.replace(folder / "metadata.yaml")


def _close_after_failure(stream) -> None:
    """Close a file whose last write failed; its buffer cannot be written either, and the
    caller re-raises the first error."""
    try:
        stream.close()
    except OSError:
        pass
