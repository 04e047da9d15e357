"""Disk cache of solved gaits, keyed by model, model edits, solver settings and treadmill surface.

Layout: `<folder>/<model stem>-<key>/<surface>.json`, one entry per surface: `speed_<mm/s>`
for tied belts, `_right_<mm/s>` added for split belts (the left belt's speed first),
`_grade_<0.01 deg>` for a grade; speeds rounded to 1 mm/s (STEPS_PER_MPS), grades to 0.01 deg
(GRADE_STEPS_PER_DEG). A tied entry holds the half cycle, a split one the full stride.
Transitions (problems.gait_transition) are entries `transition_<from mm/s>_<to mm/s>_<ramp ms>`
(`_grade_...` on a grade) with their solution and measures. `key`
hashes the model file's bytes, the edits and every gait setting that changes a solution (all
but `speed_limits` and `grade_limits`, with the model and reference files by content), so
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
from treadgait_ros.models.paths import SWITCH_WIDTH
from treadgait_ros.problems.gait_settings import GaitSettings
from treadgait_ros.problems.surface import Surface, SurfaceKind

STEPS_PER_MPS = 1000       # cache resolution: speeds within 0.5 mm/s of a step share its entry
GRADE_STEPS_PER_DEG = 100  # and grades within 0.005 deg
FORMAT = 1                 # entry file format; part of the key
_ENTRY = re.compile(r"^speed_(\d+)(?:_right_(\d+))?(?:_grade_(-?\d+))?\.json$")
_SOLUTION_INDEPENDENT = ("speed_limits", "grade_limits")   # settings that never change a solution


def file_digest(path: Path) -> str:
    """sha256 (hex) of a file's bytes; InputError naming it if it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as err:
        raise InputError(f"cannot read {path} to key the solution cache: {err}") from None


def model_id(model_file: Path, edits: ModelEdits | None = None, switch_width: float = SWITCH_WIDTH) -> str:
    """`<file stem>@<12 hex of its sha256>`, `+switch@<width>` for a conditional-point ramp other
    than the default, `+edits@<8 hex>` for edits other than none: names a model by its file's
    name and content, its smoothing and its edits."""
    name = f"{Path(model_file).stem}@{file_digest(model_file)[:12]}"
    if switch_width != SWITCH_WIDTH:
        name += f"+switch@{switch_width:g}"
    if edits is None or edits == ModelEdits():
        return name
    text = json.dumps(edits.identity(), sort_keys=True)
    return f"{name}+edits@{hashlib.sha256(text.encode('utf-8')).hexdigest()[:8]}"


def cache_key(settings: GaitSettings, edits: ModelEdits | None = None) -> str:
    """Hex key (24 digits) of everything but the speed that determines a solution: the model's
    edits (None: the settings' model_edits files') by what they edit, not by file paths."""
    facts = {k: v for k, v in asdict(settings).items() if k not in _SOLUTION_INDEPENDENT + ("model_edits",)}
    facts["model_file"] = file_digest(settings.model_file)
    facts["reference_file"] = file_digest(settings.reference_file)
    edits = edits if edits is not None else settings.read_edits()
    facts["edits"] = (edits or ModelEdits()).identity()
    facts["format"] = FORMAT
    text = json.dumps(facts, sort_keys=True, default=list)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:24]


def speed_key(speed: float) -> int:
    """The speed [m/s] in mm/s, rounded: the entry it belongs to."""
    return int(round(float(speed) * STEPS_PER_MPS))


def key_speed(key: int) -> float:
    """The speed [m/s] of an entry's key."""
    return key / STEPS_PER_MPS


def treadmill_surface(surface) -> Surface:
    """A treadmill Surface as it is, or the tied level belt of a speed [m/s]."""
    return surface if isinstance(surface, Surface) else Surface(SurfaceKind.TREADMILL, float(surface))


def surface_key(surface) -> str:
    """The entry name of a treadmill surface (or of a tied level speed [m/s]): 'speed_1200',
    'speed_500_right_1000', 'speed_1200_grade_500'. Surfaces with one key share an entry."""
    s = treadmill_surface(surface)
    name = f"speed_{speed_key(s.speed)}"
    if s.split:
        name += f"_right_{speed_key(s.right_speed)}"
    return name + _grade_suffix(s.grade_deg)


def _grade_suffix(grade_deg: float) -> str:
    """'_grade_<0.01 deg>' of an entry name, '' when level (to the cache's resolution)."""
    grade = int(round(grade_deg * GRADE_STEPS_PER_DEG))
    return f"_grade_{grade}" if grade else ""


def keyed_surface(surface) -> Surface:
    """The surface an entry holds: speeds and grade rounded to the cache's resolution."""
    s = treadmill_surface(surface)
    return Surface(SurfaceKind.TREADMILL, key_speed(speed_key(s.speed)),
                   None if s.right_speed is None else key_speed(speed_key(s.right_speed)),
                   round(s.grade_deg * GRADE_STEPS_PER_DEG) / GRADE_STEPS_PER_DEG)


@dataclass(frozen=True)
class CacheEntry:
    """One cached solve: its treadmill surface (rounded), Solution (tied: the half cycle; split
    belts: the full stride), measures at solve time."""

    surface: Surface
    half: Solution
    measures: dict

    @property
    def speed(self) -> float:
        """Belt speed [m/s] (split belts: the left belt's)."""
        return self.surface.speed


class SolutionCache:
    """Entries of one (model, edits, settings) key under `folder` (created on first write);
    edits None: the settings' model_edits'."""

    def __init__(self, folder: str | Path, settings: GaitSettings, edits: ModelEdits | None = None):
        self.key = cache_key(settings, edits)
        self.folder = Path(folder).expanduser() / f"{Path(settings.model_file).stem}-{self.key}"

    def path(self, surface) -> Path:
        """The entry file of a treadmill surface (or a tied level speed [m/s])."""
        return self.folder / f"{surface_key(surface)}.json"

    def surfaces(self) -> list[Surface]:
        """Surfaces with an entry file: tied before split, level before graded, by speed."""
        if not self.folder.is_dir():
            return []
        out = []
        for m in map(_ENTRY.match, os.listdir(self.folder)):
            if m:
                right = None if m.group(2) is None else key_speed(int(m.group(2)))
                grade = int(m.group(3) or 0) / GRADE_STEPS_PER_DEG
                out.append(Surface(SurfaceKind.TREADMILL, key_speed(int(m.group(1))), right, grade))
        return sorted(out, key=lambda s: (s.split, s.grade_deg, s.speed, s.side_speed("r")))

    def speeds(self) -> list[float]:
        """Speeds [m/s] of the tied level entries, ascending."""
        return [s.speed for s in self.surfaces() if not s.split and not s.grade_deg]

    def __contains__(self, surface) -> bool:
        return self.path(surface).is_file()

    def get(self, surface) -> CacheEntry | None:
        """The entry of a surface (or tied level speed), or None (none, unreadable, or another key)."""
        return self._read(self.path(surface), lambda data: CacheEntry(
            keyed_surface(surface), solution_from_dict(data["half"]), dict(data["measures"])))

    def nearest(self, surface) -> CacheEntry | None:
        """The readable entry closest to a surface (or tied level speed), or None: split
        entries first for split belts (then tied ones: the split solve starts from a tied
        gait), only tied ones for tied belts; then the nearest grade, then the least summed
        distance of the belts' speeds (ties: the slower)."""
        target = treadmill_surface(surface)

        def distance(s: Surface):
            return (s.split != target.split, abs(s.grade_deg - target.grade_deg),
                    abs(s.speed - target.speed) + abs(s.side_speed("r") - target.side_speed("r")), s.speed)

        candidates = [s for s in self.surfaces() if target.split or not s.split]
        for candidate in sorted(candidates, key=distance):
            entry = self.get(candidate)
            if entry is not None:
                return entry
        return None

    def transition_path(self, ramp) -> Path:
        """The entry file of the transition of a problems.gait_transition.SpeedRamp."""
        return self.folder / (f"transition_{speed_key(ramp.start)}_{speed_key(ramp.end)}_{int(round(ramp.ramp * 1000))}"
                              + _grade_suffix(ramp.grade_deg) + ".json")

    def get_transition(self, ramp) -> tuple[Solution, dict] | None:
        """(solution, measures) of a cached transition, or None (none, unreadable, another key)."""
        return self._read(self.transition_path(ramp),
                          lambda data: (solution_from_dict(data["solution"]), dict(data["measures"])))

    def put_transition(self, ramp, solution: Solution, measures: dict) -> Path:
        """Store a transition atomically; its path."""
        return self._write(self.transition_path(ramp), {"measures": measures, "solution": solution_to_dict(solution)})

    def _read(self, path: Path, parse):
        """parse(the entry's JSON) of an entry of this key, or None (none, unreadable, another key)."""
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            return parse(data) if data.get("key") == self.key else None
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return None

    def _write(self, path: Path, fields: dict) -> Path:
        """Store an entry of this key atomically (temp file in the same folder, fsync, rename)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        write_atomic(path, json.dumps({"key": self.key, **fields}))
        return path

    def put(self, surface, half: Solution, measures: dict) -> Path:
        """Store a solve atomically (temp file in the same folder, fsync, rename); its path."""
        s = keyed_surface(surface)
        return self._write(self.path(surface), {"belt_speed_mps": s.speed, "right_belt_speed_mps": s.side_speed("r"),
                                                "grade_deg": s.grade_deg, "measures": measures,
                                                "half": solution_to_dict(half)})
