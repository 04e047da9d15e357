"""Model edits as data: scale muscles' maximum isometric forces (impairments), the body mass,
and the stiffness and dissipation of contacts (the foot-ground compliance, e.g. a shoe); make
tendons compliant and set how far they stretch.

YAML (config/model_edits_example.yaml, config/model_edits_soft_heels.yaml), ROS parameter format:
    model_edits:
      ros__parameters:
        mass_scale: 1.1                      # every body's mass and inertia times 1.1
        muscle_force_scale: {soleus_r: 0.5}  # max_isometric_force times 0.5
        contact_stiffness_scale: {contactHeel_r: 0.5}    # SmoothSphereHalfSpaceForce stiffness x 0.5
        contact_dissipation_scale: {contactHeel_r: 2.0}  # its dissipation x 2
        compliant_tendons: [soleus_r, soleus_l]          # these muscles' tendons compliant ("all": every one)
        tendon_strain: {soleus_r: 0.1}                   # a compliant tendon's strain at max isometric force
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
SCALE_MAPS = ("muscle_force_scale", "contact_stiffness_scale", "contact_dissipation_scale")
EDIT_KEYS = ("mass_scale", "compliant_tendons", "tendon_strain", *SCALE_MAPS)   # every key of the format
MAX_TENDON_STRAIN = 0.2   # of the slack length; measured tendons stretch 2-10 % at max isometric force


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
    of mass unchanged, so the mass distribution keeps its shape);
    `contact_stiffness_scale` and `contact_dissipation_scale` map SmoothSphereHalfSpaceForce
    names to factors on their stiffness (N/m^2) and dissipation (s/m); `tendon_strain` maps
    muscles with compliant tendons to the tendon's strain at max isometric force (fraction of
    its slack length; the .osim file's otherwise, 0.049 in the bundled models)."""

    muscle_force_scale: dict[str, float] = field(default_factory=dict)
    mass_scale: float = 1.0
    contact_stiffness_scale: dict[str, float] = field(default_factory=dict)
    contact_dissipation_scale: dict[str, float] = field(default_factory=dict)
    # muscles whose tendon becomes compliant (ignore_tendon_compliance false, the strain at one
    # normalized force the .osim file's); ("all",) for every muscle
    compliant_tendons: tuple[str, ...] = ()
    tendon_strain: dict[str, float] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "mass_scale", _positive(self.mass_scale, "mass_scale"))
        tendons = self.compliant_tendons
        if isinstance(tendons, str) or not all(isinstance(n, str) for n in (tendons or ())):
            raise InputError(f"compliant_tendons must list muscle names (or 'all'), got {tendons!r}")
        object.__setattr__(self, "compliant_tendons", tuple(sorted(set(tendons or ()))))
        for what in SCALE_MAPS:
            scales = getattr(self, what)
            if not isinstance(scales, dict):
                raise InputError(f"{what} must map names to factors, got {scales!r}")
            object.__setattr__(self, what, {str(k): _positive(v, f"{what}[{k}]") for k, v in scales.items()})
        if not isinstance(self.tendon_strain, dict):
            raise InputError(f"tendon_strain must map muscle names to strains, got {self.tendon_strain!r}")
        strains = {str(k): _positive(v, f"tendon_strain[{k}]") for k, v in self.tendon_strain.items()}
        for name, strain in strains.items():
            if strain > MAX_TENDON_STRAIN:
                raise InputError(f"tendon_strain[{name}] must be at most {MAX_TENDON_STRAIN} (a fraction of "
                                 f"the slack length), got {strain!r}")
        object.__setattr__(self, "tendon_strain", strains)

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
        unknown = set(params) - set(EDIT_KEYS)
        if unknown:
            raise InputError(f"{path}: unknown model edit(s) {sorted(unknown)} "
                             f"(known: {', '.join(EDIT_KEYS)})")
        return cls(mass_scale=params.get("mass_scale", 1.0),
                   compliant_tendons=params.get("compliant_tendons") or (),
                   tendon_strain=params.get("tendon_strain") or {},
                   **{what: params.get(what) or {} for what in SCALE_MAPS})

    @classmethod
    def from_yamls(cls, paths) -> ModelEdits | None:
        """The edits of YAML files applied in order, each after the ones before (merged); None
        for none."""
        edits = None
        for path in paths:
            edits = cls.from_yaml(path) if edits is None else edits.merged(cls.from_yaml(path))
        return edits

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
        """These edits followed by `other` (factors multiply; other's tendon strains win)."""
        maps = {}
        for what in SCALE_MAPS:
            scales = dict(getattr(self, what))
            for name, factor in getattr(other, what).items():
                scales[name] = scales.get(name, 1.0) * factor
            maps[what] = scales
        return ModelEdits(mass_scale=self.mass_scale * other.mass_scale,
                          compliant_tendons=self.compliant_tendons + other.compliant_tendons,
                          tendon_strain={**self.tendon_strain, **other.tendon_strain}, **maps)

    def apply(self, spec: ModelSpec) -> ModelSpec:
        """The edited spec; InputError for a muscle or contact name the model does not have, or
        a tendon strain set on a rigid tendon."""
        muscle_names, contact_names = [m.name for m in spec.muscles], [c.name for c in spec.contacts]
        checks = [("muscle_force_scale", "muscle", muscle_names), ("tendon_strain", "muscle", muscle_names)] + \
            [(w, "contact", contact_names) for w in SCALE_MAPS[1:]]
        for what, kind, names in checks:
            unknown = [n for n in getattr(self, what) if n not in names]
            if unknown:
                raise InputError(f"{what}: unknown {kind}(s) {unknown} in model "
                                 f"'{spec.name}' ({kind}s: {', '.join(names) or 'none'})")
        contacts = tuple(
            dataclasses.replace(c, stiffness=c.stiffness * self.contact_stiffness_scale.get(c.name, 1.0),
                                dissipation=c.dissipation * self.contact_dissipation_scale.get(c.name, 1.0))
            for c in spec.contacts)
        compliant = set(muscle_names) if "all" in self.compliant_tendons else set(self.compliant_tendons)
        unknown = sorted(compliant - set(muscle_names))
        if unknown:
            raise InputError(f"compliant_tendons: unknown muscle(s) {unknown} in model "
                             f"'{spec.name}' (muscles: {', '.join(muscle_names) or 'none'})")
        muscles = tuple(
            dataclasses.replace(m, max_isometric_force=m.max_isometric_force
                                * self.muscle_force_scale.get(m.name, 1.0),
                                ignore_tendon_compliance=m.ignore_tendon_compliance and m.name not in compliant,
                                tendon_strain_at_one_norm_force=self.tendon_strain.get(
                                    m.name, m.tendon_strain_at_one_norm_force))
            for m in spec.muscles)
        rigid = sorted(m.name for m in muscles if m.name in self.tendon_strain and m.ignore_tendon_compliance)
        if rigid:
            raise InputError(f"tendon_strain: the tendons of {rigid} are rigid (ignore_tendon_compliance); "
                             "list them in compliant_tendons")
        s = self.mass_scale
        bodies = tuple(dataclasses.replace(b, mass=b.mass * s,
                                           inertia=tuple(i * s for i in b.inertia))
                       for b in spec.bodies)
        return dataclasses.replace(spec, muscles=muscles, bodies=bodies, contacts=contacts)

    def identity(self) -> dict:
        """The facts that name these edits in cache keys and model ids: muscles and mass
        always, contacts when edited (so the keys of edits made before contact edits existed
        stay as they were)."""
        facts = {"muscle_force_scale": dict(self.muscle_force_scale), "mass_scale": self.mass_scale}
        facts.update({what: dict(getattr(self, what)) for what in SCALE_MAPS[1:] if getattr(self, what)})
        if self.compliant_tendons:
            facts["compliant_tendons"] = list(self.compliant_tendons)
        if self.tendon_strain:
            facts["tendon_strain"] = dict(sorted(self.tendon_strain.items()))
        return facts

    def as_dict(self) -> dict:
        """Plain data (JSON-able), e.g. to hand to the OpenSim oracle."""
        return {"mass_scale": self.mass_scale, "compliant_tendons": list(self.compliant_tendons),
                "tendon_strain": dict(self.tendon_strain), **{what: dict(getattr(self, what)) for what in SCALE_MAPS}}
