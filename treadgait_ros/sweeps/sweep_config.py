"""A sweep's grid from YAML (ROS parameter format), checked whole before anything is solved.

    treadgait_sweep:
      ros__parameters:
        belt_speeds: [0.8, 1.2, 1.6]      # m/s, tied belts (split belts do not exist yet)
        surfaces: [treadmill]             # treadmill (belt speed) and/or overground (walking speed)
        muscle_groups: {plantarflexors: [soleus_r, gastroc_r, soleus_l, gastroc_l]}
        strength: {plantarflexors: [1.0, 0.7]}   # a grid axis per muscle or group: max force x factor
        mass_scale: [1.0, 1.1]            # a grid axis: every body's mass and inertia x factor
        edits: {}                         # named edits (model-edits format), crossed with the axes
                                          # e.g. {achilles: {compliant_tendons: [plantarflexors]}}
        settings: {intervals: 50}         # overrides of config/gait.yaml's parameters
        starts: 1                         # the first N starts of the strategy, cold and warm

The cases are every edit (named edits x strength levels x mass scales) x surface x speed. Edits
name muscles or groups; every name is checked against the model, every speed by the gait
service (config/gait.yaml speed_limits), every setting by the gait settings.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from pathlib import Path

from treadgait_ros.errors import InputError
from treadgait_ros.models import ModelEdits
from treadgait_ros.models.edits import EDIT_KEYS, SCALE_MAPS
from treadgait_ros.models.spec import ModelSpec
from treadgait_ros.models.osim_reader import read_osim
from treadgait_ros.planning import GaitService
from treadgait_ros.problems.gait_settings import GaitSettings, load_gait_settings
from treadgait_ros.problems.gait_strategy import first_starts
from treadgait_ros.problems.gait_structure import check_bilateral_compliance
from treadgait_ros.problems.surface import SurfaceKind
from treadgait_ros.settings import default_parameters, load_parameters, merged_parameters

YAML_NODE = "treadgait_sweep"
GAIT_NODE = "treadgait_gait"
KEYS = ("belt_speeds", "surfaces", "muscle_groups", "strength", "mass_scale", "edits", "settings", "starts")
UNEDITED = "unedited"   # a case of no sweep edit: the settings' model (its model_edits) as it is


@dataclass(frozen=True, eq=False)
class SweepEdit:
    """One model edit of the grid: a readable name and its ModelEdits (the settings' model_edits
    followed by the sweep's: muscle names expanded,
    factors of 1 left out, so an edit of nothing is the unedited model; compliant_tendons every
    muscle whose tendon is compliant in the edited model, `all` and groups expanded). Each is
    one object of the plan (compared by identity)."""

    name: str
    edits: ModelEdits


@dataclass(frozen=True)
class SweepCase:
    """One solve: an edit, a surface kind and a speed [m/s] (belt or walking speed)."""

    edit: SweepEdit
    surface: SurfaceKind
    speed: float


@dataclass(frozen=True)
class SweepPlan:
    """The checked grid: gait parameters (config/gait.yaml's, overridden, starts cut to N) and
    their settings, the edits, surfaces, speeds [m/s] ascending, and the cases in grid order."""

    parameters: dict
    settings: GaitSettings
    edits: tuple[SweepEdit, ...]
    surfaces: tuple[SurfaceKind, ...]
    speeds: tuple[float, ...]
    cases: tuple[SweepCase, ...]


def _list(params: dict, key: str, default, where: str | None = None) -> list:
    value, where = params.get(key, default), where or key
    if not isinstance(value, (list, tuple)):
        raise InputError(f"sweep {where} must be a list, got {value!r}")
    if not value:
        raise InputError(f"empty grid: sweep {where} is empty")
    return list(value)


def _mapping(params: dict, key: str) -> dict:
    value = params.get(key) or {}
    if not isinstance(value, dict):
        raise InputError(f"sweep {key} must be a mapping, got {value!r}")
    return value


def _expand(scales: dict, groups: dict, where: str) -> dict:
    """Muscle factors with group names replaced by their muscles (factors multiply)."""
    out: dict = {}
    for name, factor in scales.items():
        for muscle in groups.get(name, [name]):
            out[muscle] = out.get(muscle, 1.0) * ModelEdits({muscle: factor}).muscle_force_scale[muscle]
    return {muscle: factor for muscle, factor in out.items() if factor != 1.0}


def _named_edit(name: str, spec: dict, groups: dict) -> ModelEdits:
    """One named edit of a sweep (the model-edits format, muscle groups allowed); InputError
    naming a key that format does not have."""
    unknown = sorted(set(spec) - set(EDIT_KEYS))
    if unknown:
        raise InputError(f"sweep edits.{name}: unknown key(s) {unknown} "
                         f"(known: {', '.join(EDIT_KEYS)})")
    tendons = spec.get("compliant_tendons") or []
    if not isinstance(tendons, (list, tuple)):
        raise InputError(f"sweep edits.{name}.compliant_tendons must be a list of muscles or groups "
                         f"(or [all]), got {tendons!r}")
    tendons = [muscle for n in tendons for muscle in (groups.get(n, [n]) if isinstance(n, str) else [n])]
    strains = {muscle: strain for n, strain in _mapping(spec, "tendon_strain").items()
               for muscle in groups.get(n, [n])}
    return ModelEdits(_expand(_mapping(spec, "muscle_force_scale"), groups, name), spec.get("mass_scale", 1.0),
                      compliant_tendons=tuple(tendons), tendon_strain=strains,
                      **{what: _mapping(spec, what) for what in SCALE_MAPS[1:]})


def _edits(params: dict, model: ModelSpec, base: ModelEdits | None) -> tuple[SweepEdit, ...]:
    """Named edits x strength axes x mass axis, each after the settings' own edits `base` (None:
    none) and checked against the model's muscles and contacts."""
    muscles = [m.name for m in model.muscles]
    groups = _mapping(params, "muscle_groups")
    for group, members in groups.items():
        if not isinstance(members, (list, tuple)) or not members:
            raise InputError(f"sweep muscle_groups.{group} must be a non-empty list of muscles, got {members!r}")
    named = [(name, _named_edit(name, spec or {}, groups))
             for name, spec in _mapping(params, "edits").items()] or [(None, ModelEdits())]
    axes = [[(f"{key}={float(f):g}", ModelEdits(_expand({key: f}, groups, key))) for f in
             _list(_mapping(params, "strength"), key, None, f"strength.{key}")] for key in _mapping(params, "strength")]
    if "mass_scale" in params:
        axes.append([(f"mass={float(m):g}", ModelEdits(mass_scale=m)) for m in _list(params, "mass_scale", None)])
    out, seen = [], {}
    for combo in itertools.product(named, *axes):
        edits = base or ModelEdits()
        for _, part in combo:
            edits = edits.merged(part)
        edits = replace(edits, muscle_force_scale={m: f for m, f in edits.muscle_force_scale.items() if f != 1.0})
        unknown = [m for m in dict.fromkeys([*edits.muscle_force_scale, *edits.compliant_tendons])
                   if m not in muscles and m != "all"]
        if unknown:
            raise InputError(f"sweep edits: unknown muscle(s) {unknown} (muscles: {', '.join(muscles)}; "
                             f"groups: {', '.join(groups) or 'none'})")
        name = ", ".join(label for label, _ in combo if label) or UNEDITED
        try:
            compliant = tuple(m.name for m in edits.apply(model).muscles if not m.ignore_tendon_compliance)
            if compliant:
                check_bilateral_compliance(muscles, compliant)
        except InputError as err:
            raise InputError(f"sweep edits {name!r}: {err}") from None
        edits = replace(edits, compliant_tendons=compliant)
        if edits in seen.values():
            other = next(k for k, v in seen.items() if v == edits)
            raise InputError(f"sweep edits {other!r} and {name!r} are the same edit")
        seen[name] = edits
        out.append(SweepEdit(name, edits))
    return tuple(out)


def gait_parameters(overrides: dict, starts) -> dict:
    """config/gait.yaml's parameters with overrides and the strategy's starts cut to `starts`."""
    params = merged_parameters(default_parameters("gait.yaml", GAIT_NODE), overrides, "settings")
    if starts is not None:
        strategy = params["strategy"]
        strategy["starts"] = list(first_starts(tuple(strategy["starts"]), starts))
        strategy["warm_starts"] = list(strategy["warm_starts"][:starts])
    return params


def load_sweep(path: str | Path) -> SweepPlan:
    """The checked plan of a sweep YAML; InputError naming the first bad value (nothing solved)."""
    params = load_parameters(path, YAML_NODE)
    unknown = sorted(set(params) - set(KEYS))
    if unknown:
        raise InputError(f"{path}: unknown sweep parameter(s) {unknown} (known: {', '.join(KEYS)})")
    return plan_sweep(params)


def plan_sweep(params: dict) -> SweepPlan:
    """The checked plan of a sweep's ros__parameters (load_sweep's)."""
    overrides = _mapping(params, "settings")
    gait = gait_parameters(overrides, params.get("starts"))
    settings = load_gait_settings(gait)
    service = GaitService(settings)
    surfaces = tuple(SurfaceKind.parse(s, "sweep surface") for s in _list(params, "surfaces", ["treadmill"]))
    raw = _list(params, "belt_speeds", [])
    for speed in raw:
        if isinstance(speed, (list, tuple)):
            raise InputError(f"sweep belt speed {speed!r}: split belts (a speed per belt) do not exist yet")
    speeds = tuple(sorted({service.surface(v, kind, what="sweep belt speed").speed
                           for v in raw for kind in surfaces}))
    edits = _edits(params, read_osim(settings.model_file), service.edits)
    cases = tuple(SweepCase(e, kind, v) for e in edits for kind in surfaces for v in speeds)
    return SweepPlan(gait, settings, edits, surfaces, speeds, cases)
