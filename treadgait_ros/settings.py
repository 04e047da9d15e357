"""Settings from config/ YAML files in ROS parameter format (`node: {ros__parameters: {...}}`).

The same files feed the CLI (read here) and the nodes (as --params-file), so every default
lives in one place.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from treadgait_ros.errors import InputError

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_DIR = PACKAGE_DIR / "data"


def config_dir() -> Path:
    """config/ of the source tree, else the installed share/treadgait_ros/config."""
    source = PACKAGE_DIR.parent / "config"
    if source.is_dir():
        return source
    import sys

    installed = Path(sys.prefix) / "share" / "treadgait_ros" / "config"
    if installed.is_dir():
        return installed
    raise InputError(f"no config folder found at {source} or {installed}")


def load_parameters(path, node: str) -> dict:
    """The ros__parameters mapping of `node` in a ROS parameter YAML file (or of '/**')."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such settings file: {path}")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as err:
        raise InputError(f"{path}: not valid YAML ({err})") from None
    for key in (node, "/**"):
        section = data.get(key) if isinstance(data, dict) else None
        if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
            return section["ros__parameters"]
    raise InputError(f"{path}: no '{node}: ros__parameters:' section")


def default_parameters(file_name: str, node: str) -> dict:
    """load_parameters on a file of the package's config folder."""
    return load_parameters(config_dir() / file_name, node)
