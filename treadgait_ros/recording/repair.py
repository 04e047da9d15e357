"""Repair a bag its recorder never finished (killed, power lost): like `ros2 bag reindex`.

Each MCAP file of the bag folder that lacks its summary or footer is rewritten from its readable
records (every message of its complete chunks, with its times and sequence number; schemas and
channels as recorded) into a complete file of the same name, with chunk indexes, summary and
footer; the original is kept beside it as `<name>.mcap.broken`. A complete file is left as it
is. Then metadata.yaml is written anew from all the files (rosbag2 version 9).
"""
from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Header, Message, Schema
from mcap.writer import CompressionType, Writer

from treadgait_ros.errors import InputError
from treadgait_ros.recording.reader import BagReader, mcap_records, split_files
from treadgait_ros.recording.writer import LIBRARY, file_entry, metadata_document, write_metadata


@dataclass(frozen=True)
class FileRepair:
    """What repair did to one file: its name, whether it was rewritten, its messages."""

    name: str
    rewritten: bool
    messages: int


def is_complete(path: Path) -> bool:
    """Whether an MCAP file ends with its footer and a readable summary."""
    try:
        with path.open("rb") as stream:
            return make_reader(stream).get_summary() is not None
    except (McapError, ValueError, OSError, EOFError, struct.error):
        return False


def rewrite(path: Path, target: Path) -> None:
    """Write the readable records of `path` as a complete MCAP file `target`."""
    with target.open("wb") as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        schemas: dict[int, int] = {}
        channels: dict[int, int] = {}
        started = False
        for record in mcap_records(path):
            if isinstance(record, Header):
                writer.start(profile=record.profile, library=record.library or LIBRARY)
                started = True
            elif isinstance(record, Schema):
                schemas[record.id] = writer.register_schema(record.name, record.encoding, record.data)
            elif isinstance(record, Channel):
                channels[record.id] = writer.register_channel(
                    record.topic, record.message_encoding, schemas.get(record.schema_id, 0),
                    dict(record.metadata))
            elif isinstance(record, Message) and record.channel_id in channels:
                writer.add_message(channels[record.channel_id], record.log_time, record.data,
                                   record.publish_time, record.sequence)
        if not started:
            writer.start(profile="ros2", library=LIBRARY)
        writer.finish()


def _scan(path: Path, topics: dict) -> dict:
    """metadata.yaml's entry of one complete file; its topics added to `topics` (by name)."""
    reader = BagReader(path)
    times = [m.log_time_ns for m in reader.messages()]
    for topic in reader.topics.values():
        entry = topics.setdefault(topic.name, {
            "name": topic.name, "type": topic.type_name,
            "qos_profiles": (yaml.safe_load(topic.qos_profiles) or []) if topic.qos_profiles else [],
            "type_hash": topic.type_hash, "count": 0})
        entry["count"] += topic.count
    return file_entry(path.name, min(times, default=0), max(times, default=0), len(times))


def repair_bag(folder: str | Path) -> list[FileRepair]:
    """Repair the bag in `folder` (see the module docstring); what was done to each file.
    InputError for a folder without MCAP files or a file that is not MCAP."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"bag '{folder}': no such folder")
    paths = split_files(folder)
    if not paths:
        raise InputError(f"bag '{folder}': holds no .mcap file")
    rewritten = [not is_complete(path) for path in paths]
    for path, cut in zip(paths, rewritten):
        if cut:
            tmp = path.with_name(path.name + ".repairing")
            rewrite(path, tmp)
            os.replace(path, path.with_name(path.name + ".broken"))
            os.replace(tmp, path)
    topics: dict[str, dict] = {}
    files = [_scan(path, topics) for path in paths]
    write_metadata(folder, metadata_document(files, list(topics.values())))
    return [FileRepair(path.name, cut, f["message_count"]) for path, cut, f in zip(paths, rewritten, files)]
