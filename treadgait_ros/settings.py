"""Settings from config/ YAML files in ROS parameter format (`node: {ros__parameters: {...}}`).

The same files feed the CLI (read here) and the nodes (as --params-file), so every default
lives in one place.
"""
from __future__ import annotations

import copy
import sys
from pathlib import Path

import yaml

from treadgait_ros.errors import InputError

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_DIR = PACKAGE_DIR / "data"


def config_dir() -> Path:
    """The package's config/ folder: the source tree's, else the share/treadgait_ros/config of
    an install (a colcon install prefix, which holds lib/pythonX.Y/site-packages/treadgait_ros,
    or a Python environment's prefix)."""
    source = PACKAGE_DIR.parent
    candidates = [source / "config"] if (source / "package.xml").is_file() else []
    share = Path("share") / "treadgait_ros" / "config"
    prefixes = ([PACKAGE_DIR.parents[3]] if len(PACKAGE_DIR.parents) > 3 else []) + [Path(sys.prefix)]
    candidates += [prefix / share for prefix in prefixes]
    for path in candidates:
        if path.is_dir():
            return path
    raise InputError("no config folder found at " + ", ".join(str(p) for p in candidates))


def load_parameters(path, node: str) -> dict:
    """The ros__parameters mapping of `node` in a ROS parameter YAML file (or of '/**/node', '/**')."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such settings file: {path}")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as err:
        raise InputError(f"{path}: not valid YAML ({err})") from None
    for key in (node, f"/**/{node}", "/**"):
        section = data.get(key) if isinstance(data, dict) else None
        if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
            return section["ros__parameters"]
    raise InputError(f"{path}: no '{node}: ros__parameters:' section")


def default_parameters(file_name: str, node: str) -> dict:
    """load_parameters on a file of the package's config folder."""
    return load_parameters(config_dir() / file_name, node)


FREE_MAPPINGS = ("bounds", "joints")   # keyed by a model's coordinates or joints: any key may be added


def merged_parameters(base: dict, overrides: dict, where: str, key_path: tuple[str, ...] = ()) -> dict:
    """base with overrides applied recursively; InputError naming a key that base lacks (but
    under a mapping named in FREE_MAPPINGS), and `where` (a file) with the key's path."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if key not in base and (not key_path or key_path[-1] not in FREE_MAPPINGS):
            at = ".".join((where, *key_path))
            raise InputError(f"{at}: unknown setting {key!r} (known: {', '.join(map(str, base))})")
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            out[key] = merged_parameters(base[key], value, where, (*key_path, key))
        else:
            out[key] = value
    return out


def layered_parameters(paths, file_name: str, node: str) -> dict:
    """The package's config/<file_name> parameters of `node` with those of each file in `paths`
    (one path, a sequence laid in order, or None: the package's alone) laid over them key by key,
    so that a settings file need hold only what it changes. A path is taken as given, else as a
    file of that name in the package's config folder."""
    params = default_parameters(file_name, node)
    if paths is None or isinstance(paths, (str, Path)):
        paths = [] if paths is None else [paths]
    for path in paths:
        path = config_file(path)
        params = merged_parameters(params, load_parameters(path, node), str(path))
    return params


def config_file(path: str | Path) -> Path:
    """A settings file's path: as given, else the file of that name in the package's config
    folder (when there is one there); as given when neither exists, for the reader to name."""
    path = Path(path).expanduser()
    if not path.is_file() and not path.is_absolute() and (config_dir() / path).is_file():
        return config_dir() / path
    return path
