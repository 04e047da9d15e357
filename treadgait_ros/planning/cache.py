"""Disk cache of solved half gait cycles, keyed by model, model edits, solver settings and speed.

Layout: `<folder>/<model stem>-<key>/speed_<mm/s>.json`, one entry per belt speed rounded to
1 mm/s (STEPS_PER_MPS). `key` hashes the model file's bytes, the edits and every gait setting
that changes a solution (all but `speed_limits`, with the model and reference files by content), so
a changed model or mesh never answers from an old entry. Entries are written to a temporary file
and renamed into place, so a killed planner leaves either the old entry or the new one; an entry
that does not parse (or holds another key) reads as missing.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from treadgait_ros.collocation import Solution
from treadgait_ros.errors import InputError
from treadgait_ros.io.atomic import write_atomic
from treadgait_ros.io.solution_files import solution_from_dict, solution_to_dict
from treadgait_ros.models import ModelEdits
from treadgait_ros.problems.gait_settings import GaitSettings

STEPS_PER_MPS = 1000       # cache resolution: speeds within 0.5 mm/s of a step share its entry
FORMAT = 1                 # entry file format; part of the key
_ENTRY = re.compile(r"^speed_(\d+)\.json$")
_SOLUTION_INDEPENDENT = ("speed_limits",)   # settings that never change a solution


def file_digest(path: Path) -> str:
    """sha256 (hex) of a file's bytes; InputError naming it if it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as err:
        raise InputError(f"cannot read {path} to key the solution cache: {err}") from None


def model_id(model_file: Path, edits: ModelEdits | None = None) -> str:
    """`<file stem>@<12 hex of its sha256>`, `+edits@<8 hex>` for edits other than none: names a
    model by its file's name and content and its edits."""
    name = f"{Path(model_file).stem}@{file_digest(model_file)[:12]}"
    if edits is None or edits == ModelEdits():
        return name
    text = json.dumps(asdict(edits), sort_keys=True)
    return f"{name}+edits@{hashlib.sha256(text.encode('utf-8')).hexdigest()[:8]}"


def cache_key(settings: GaitSettings, edits: ModelEdits | None = None) -> str:
    """Hex key (24 digits) of everything but the speed that determines a solution."""
    facts = {k: v for k, v in asdict(settings).items() if k not in _SOLUTION_INDEPENDENT}
    facts["model_file"] = file_digest(settings.model_file)
    facts["reference_file"] = file_digest(settings.reference_file)
    facts["edits"] = asdict(edits or ModelEdits())
    facts["format"] = FORMAT
    text = json.dumps(facts, sort_keys=True, default=list)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:24]


def speed_key(speed: float) -> int:
    """The speed [m/s] in mm/s, rounded: the entry it belongs to."""
    return int(round(float(speed) * STEPS_PER_MPS))


def key_speed(key: int) -> float:
    """The speed [m/s] of an entry's key."""
    return key / STEPS_PER_MPS


@dataclass(frozen=True)
class CacheEntry:
    """One cached solve: belt speed [m/s] (rounded), half-cycle Solution, measures at solve time."""

    speed: float
    half: Solution
    measures: dict


class SolutionCache:
    """Entries of one (model, edits, settings) key under `folder` (created on first write)."""

    def __init__(self, folder: str | Path, settings: GaitSettings, edits: ModelEdits | None = None):
        self.key = cache_key(settings, edits)
        self.folder = Path(folder).expanduser() / f"{Path(settings.model_file).stem}-{self.key}"

    def path(self, speed: float) -> Path:
        """The entry file of a speed [m/s]."""
        return self.folder / f"speed_{speed_key(speed)}.json"

    def speeds(self) -> list[float]:
        """Speeds [m/s] with an entry file, ascending."""
        if not self.folder.is_dir():
            return []
        keys = [int(m.group(1)) for m in map(_ENTRY.match, os.listdir(self.folder)) if m]
        return [key_speed(k) for k in sorted(keys)]

    def __contains__(self, speed: float) -> bool:
        return self.path(speed).is_file()

    def get(self, speed: float) -> CacheEntry | None:
        """The entry of a speed, or None (none, unreadable, or another key)."""
        try:
            data = json.loads(self.path(speed).read_text(encoding="utf-8"))
            if data.get("key") != self.key:
                return None
            return CacheEntry(key_speed(speed_key(speed)), solution_from_dict(data["half"]),
                              dict(data["measures"]))
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return None

    def nearest(self, speed: float) -> CacheEntry | None:
        """The readable entry closest in speed (ties: the slower one), or None for an empty cache."""
        for candidate in sorted(self.speeds(), key=lambda s: (abs(s - speed), s)):
            entry = self.get(candidate)
            if entry is not None:
                return entry
        return None

    def put(self, speed: float, half: Solution, measures: dict) -> Path:
        """Store a solve atomically (temp file in the same folder, fsync, rename); its path."""
        self.folder.mkdir(parents=True, exist_ok=True)
        target = self.path(speed)
        text = json.dumps({"key": self.key, "belt_speed_mps": key_speed(speed_key(speed)),
                           "measures": measures, "half": solution_to_dict(half)})
        write_atomic(target, text)
        return target
