"""ROS 2 nodes: thin adapters between the graph (topics, services) and the library.

The graph's names are in treadgait_ros.graph (relative: namespaces and remapping work).
"""
from __future__ import annotations

import importlib
import os
import re
from pathlib import Path

from treadgait_ros.errors import InputError
from treadgait_ros.settings import config_dir

def resolve_config_file(value: str, subfolder: str, parameter: str) -> Path:
    """A file named by a parameter: the path as given, else under config/<subfolder>/."""
    if not value:
        raise InputError(f"parameter '{parameter}' is empty: name a file")
    candidates = [Path(value), config_dir() / subfolder / value]
    for path in candidates:
        if path.is_file():
            return path
    raise InputError(f"parameter '{parameter}' = '{value}': no such file (looked in "
                     + ", ".join(str(p) for p in candidates) + ")")


def message_class(type_name: str):
    """The Python class of a ROS message type `pkg/msg/Name`; InputError if it cannot be imported."""
    package, kind, name = (type_name.split("/") + ["", ""])[:3]
    try:
        return getattr(importlib.import_module(f"{package}.{kind}"), name)
    except (ImportError, AttributeError, ValueError) as err:
        raise InputError(f"message type '{type_name}': cannot import its Python class ({err})") from err


def use_loopback_defaults() -> None:
    """Keep DDS on this machine unless the environment says otherwise (call before rclpy.init)."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(config_dir() / "fastdds_loopback.xml"))


def speed_limits_value(value) -> tuple[float, float]:
    """The speed_limits parameter as a pair [m/s]; InputError naming the parameter otherwise."""
    if len(value) != 2:
        raise InputError(f"parameter 'speed_limits' must be [lower, upper] m/s, got {list(value)}")
    return float(value[0]), float(value[1])


def declare_gait_settings(node, limits_description: str, dynamic: bool = False):
    """Declare `gait_config` (a gait settings YAML laid over config/gait.yaml; empty: that alone) and `speed_limits`
    (default: those settings'); the settings with those limits (InputError for bad ones)."""
    from treadgait_ros.problems.gait_settings import load_gait_settings
    from treadgait_ros.settings import layered_parameters

    config = declare(node, "gait_config", "", "gait settings YAML (treadgait_gait) laid over config/gait.yaml; "
                     "empty: config/gait.yaml")
    gait = load_gait_settings(layered_parameters(config or None, "gait.yaml", "treadgait_gait"))
    limits = declare(node, "speed_limits", list(gait.speed_limits), limits_description, dynamic=dynamic)
    return gait.with_overrides(speed_limits=speed_limits_value(limits))


def declare(node, name: str, default, description: str, *, low=None, high=None, dynamic: bool = False,
            any_type: bool = False):
    """Declare a parameter of node: its value. The descriptor carries the description, the
    admissible range [low, high] (numbers) and read_only unless `dynamic` (then the node's
    set-parameters callback decides); `any_type`: the value may have another type than the
    default's (the caller checks it). A value of the wrong type (e.g. 20 for a float) or out of
    range is an InputError naming the parameter."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

    descriptor = ParameterDescriptor(description=description, read_only=not dynamic, dynamic_typing=any_type)
    if low is not None:
        if isinstance(default, int) and not isinstance(default, bool):
            descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high),
                                                                  step=0.0)]
    try:
        return node.declare_parameter(name, default, descriptor).value
    except InvalidParameterTypeException as err:
        raise InputError(f"parameter '{name}': {err}") from err
    except InvalidParameterValueException as err:
        given = re.search(r"value \((.*?)\) for parameter", str(err))
        raise InputError(f"parameter '{name}' must lie in [{low}, {high}], got "
                         f"{given.group(1) if given else 'another value'}") from None
