"""Repair a bag its recorder never finished (killed, power lost): like `ros2 bag reindex`.

Each MCAP file of the bag folder that lacks its summary or footer is rewritten from its readable
records (every message of its complete chunks, with its times and sequence number; schemas and
channels as recorded) into a complete file of the same name, with chunk indexes, summary and
footer; the original is kept beside it as `<name>.mcap.broken`. A complete file is left as it
is. Then metadata.yaml is written anew from all the files (rosbag2 version 9).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Header, Message, Schema
from mcap.writer import CompressionType, Writer

from treadgait_ros.errors import InputError
from treadgait_ros.recording.reader import mcap_records, split_files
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
    except (McapError, ValueError, OSError, EOFError):
        return False


def rewrite(path: Path, target: Path) -> int:
    """Write the readable records of `path` as a complete MCAP file `target`; messages kept."""
    count = 0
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
                count += 1
        if not started:
            writer.start(profile="ros2", library=LIBRARY)
        writer.finish()
    return count


def _scan(path: Path, topics: dict) -> dict:
    """metadata.yaml's entry of one complete file; its topics added to `topics` (by name)."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    start, end, count = None, 0, 0
    for record in mcap_records(path):
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
            if record.topic not in topics:
                qos = record.metadata.get("offered_qos_profiles", "")
                topics[record.topic] = {
                    "name": record.topic, "type": schemas[record.schema_id].name,
                    "qos_profiles": (yaml.safe_load(qos) or []) if qos else [],
                    "type_hash": record.metadata.get("topic_type_hash", ""), "count": 0}
        elif isinstance(record, Message):
            topics[channels[record.channel_id].topic]["count"] += 1
            start = record.log_time if start is None else min(start, record.log_time)
            end = max(end, record.log_time)
            count += 1
    return file_entry(path.name, start or 0, end, count)


def repair_bag(folder: str | Path) -> list[FileRepair]:
    """Repair the bag in `folder` (see the module docstring); what was done to each file.
    InputError for a folder without MCAP files or a file that is not MCAP."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"bag '{folder}': no such folder")
    paths = split_files(folder)
    if not paths:
        raise InputError(f"bag '{folder}': holds no .mcap file")
    done = []
    for path in paths:
        if is_complete(path):
            done.append(FileRepair(path.name, False, -1))
            continue
        tmp = path.with_name(path.name + ".repairing")
        count = rewrite(path, tmp)
        os.replace(path, path.with_name(path.name + ".broken"))
        os.replace(tmp, path)
        done.append(FileRepair(path.name, True, count))
    topics: dict[str, dict] = {}
    files = [_scan(path, topics) for path in paths]
    write_metadata(folder, metadata_document(files, list(topics.values())))
    return [d if d.rewritten else FileRepair(d.name, False, f["message_count"])
            for d, f in zip(done, files)]
