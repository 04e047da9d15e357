"""Model edits as data: scale muscles' maximum isometric forces (impairments) and the body mass.

YAML (config/model_edits_example.yaml), ROS parameter format:
    model_edits:
      ros__parameters:
        mass_scale: 1.1                      # every body's mass and inertia times 1.1
        muscle_force_scale: {soleus_r: 0.5}  # max_isometric_force times 0.5
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from treadgait_ros.errors import InputError
from treadgait_ros.models.spec import ModelSpec

YAML_NODE = "model_edits"


def _positive(value, what: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError) as err:
        raise InputError(f"{what} must be a number, got {value!r}") from err
    if not math.isfinite(number) or number <= 0:
        raise InputError(f"{what} must be a positive finite number, got {value!r}")
    return number


@dataclass(frozen=True)
class ModelEdits:
    """Multipliers applied to a ModelSpec: `muscle_force_scale` maps muscle names to factors
    on max_isometric_force; `mass_scale` multiplies every body's mass and inertia (centres
    of mass unchanged, so the mass distribution keeps its shape)."""

    muscle_force_scale: dict[str, float] = field(default_factory=dict)
    mass_scale: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "mass_scale", _positive(self.mass_scale, "mass_scale"))
        if not isinstance(self.muscle_force_scale, dict):
            raise InputError(f"muscle_force_scale must map muscle names to factors, "
                             f"got {self.muscle_force_scale!r}")
        object.__setattr__(self, "muscle_force_scale", {
            str(k): _positive(v, f"muscle_force_scale[{k}]")
            for k, v in self.muscle_force_scale.items()})

    @classmethod
    def from_yaml(cls, path: str | Path) -> ModelEdits:
        """Read `model_edits: {ros__parameters: {...}}` from a YAML file."""
        path = Path(path)
        if not path.is_file():
            raise InputError(f"model edits file not found: {path}")
        data = yaml.safe_load(path.read_text()) or {}
        params = (data.get(YAML_NODE) or {}).get("ros__parameters") if isinstance(data, dict) else None
        if not isinstance(params, dict):
            raise InputError(f"{path}: expected '{YAML_NODE}: {{ros__parameters: {{...}}}}'")
        unknown = set(params) - {"mass_scale", "muscle_force_scale"}
        if unknown:
            raise InputError(f"{path}: unknown model edit(s) {sorted(unknown)} "
                             f"(known: mass_scale, muscle_force_scale)")
        return cls(muscle_force_scale=params.get("muscle_force_scale") or {},
                   mass_scale=params.get("mass_scale", 1.0))

    @classmethod
    def from_args(cls, muscle_scales: list[str] | None = None,
                  mass_scale: float | None = None) -> ModelEdits:
        """From command-line strings "muscle=factor" and an optional mass scale."""
        scales = {}
        for item in muscle_scales or []:
            name, sep, factor = item.partition("=")
            if not sep or not name:
                raise InputError(f"muscle scale {item!r} must look like NAME=FACTOR")
            scales[name] = factor
        return cls(muscle_force_scale=scales, mass_scale=1.0 if mass_scale is None else mass_scale)

    def merged(self, other: ModelEdits) -> ModelEdits:
        """These edits followed by `other` (factors multiply)."""
        scales = dict(self.muscle_force_scale)
        for name, factor in other.muscle_force_scale.items():
            scales[name] = scales.get(name, 1.0) * factor
        return ModelEdits(scales, self.mass_scale * other.mass_scale)

    def apply(self, spec: ModelSpec) -> ModelSpec:
        """The edited spec; InputError for a muscle name the model does not have."""
        names = [m.name for m in spec.muscles]
        unknown = [n for n in self.muscle_force_scale if n not in names]
        if unknown:
            raise InputError(f"muscle_force_scale: unknown muscle(s) {unknown} in model "
                             f"'{spec.name}' (muscles: {', '.join(names) or 'none'})")
        muscles = tuple(
            dataclasses.replace(m, max_isometric_force=m.max_isometric_force
                                * self.muscle_force_scale.get(m.name, 1.0))
            for m in spec.muscles)
        s = self.mass_scale
        bodies = tuple(dataclasses.replace(b, mass=b.mass * s,
                                           inertia=tuple(i * s for i in b.inertia))
                       for b in spec.bodies)
        return dataclasses.replace(spec, muscles=muscles, bodies=bodies)

    def as_dict(self) -> dict:
        """Plain data (JSON-able), e.g. to hand to the OpenSim oracle."""
        return {"muscle_force_scale": dict(self.muscle_force_scale), "mass_scale": self.mass_scale}
