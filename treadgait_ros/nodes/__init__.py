"""ROS 2 nodes: thin adapters between the graph (topics, services) and the library.

The names below are the graph's interface; remap them with `--ros-args -r from:=to`.
"""
from __future__ import annotations

import importlib
import os
from pathlib import Path

from treadgait_ros.errors import InputError
from treadgait_ros.settings import config_dir

BELT_SPEED_TOPIC = "/treadmill/belt_speed_cmd"        # std_msgs/Float64, m/s, + = belt moving posteriorly
PROTOCOL_STATUS_TOPIC = "/treadmill/protocol_status"  # treadgait_msgs/ProtocolStatus
PROTOCOL_SERVICE_PREFIX = "/treadmill/protocol/"      # + start | pause | resume | stop (std_srvs/Trigger)
SOLUTION_TOPIC = "/gait/solution"                     # treadgait_msgs/GaitSolution (latched)
TRAJECTORY_TOPIC = "/gait/trajectory"                 # trajectory_msgs/JointTrajectory (latched)
SOLVE_SERVICE = "/gait/solve"                         # treadgait_msgs/SolveGait
JOINT_STATES_TOPIC = "/joint_states"                  # sensor_msgs/JointState, playback
TF_TOPIC, TF_STATIC_TOPIC = "/tf", "/tf_static"       # tf2_msgs/TFMessage
GRF_TOPICS = {"left": "/grf/left", "right": "/grf/right"}  # geometry_msgs/WrenchStamped
DESCRIPTION_TOPIC = "/robot_description"              # std_msgs/String, URDF (latched)
DIAGNOSTICS_TOPIC = "/diagnostics"                    # diagnostic_msgs/DiagnosticArray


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


def declare(node, name: str, default, description: str):
    """Declare a parameter of node with a default and a description; its value. A value of the
    wrong type (e.g. 20 for a float) is an InputError naming the parameter."""
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.exceptions import InvalidParameterTypeException

    try:
        return node.declare_parameter(name, default, ParameterDescriptor(description=description)).value
    except InvalidParameterTypeException as err:
        raise InputError(f"parameter '{name}': {err}") from err
