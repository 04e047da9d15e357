"""ROS 2 launch (real ROS installs): recorder, planner and protocol, as scripts/demo_ros.sh runs them.

    ros2 launch treadgait_ros treadgait_demo.launch.py [schedule_file:=...] [intervals:=12] [bag:=...]

Each node reads its config/*.yaml from the package's share folder; the arguments override a few
parameters. The protocol waits `start_delay` s: discovery, and the planner's warm-up solve of the
first stage's speed (a launch file cannot wait for a log line as scripts/demo_ros.sh does).
"""
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "treadgait_ros"


def generate_launch_description() -> LaunchDescription:
    """Planner, protocol and recorder with the package's config files."""
    config = Path(get_package_share_directory(PACKAGE)) / "config"
    arguments = {
        "schedule_file": ("speeds_0.7_1.2_1.8.yaml", "protocol schedule: a path or a name under config/schedules"),
        "intervals": ("50", "planner mesh intervals of a half cycle (the validated mesh)"),
        "cache_folder": ("~/.cache/treadgait_ros/planner", "planner solution cache"),
        "bag": ("", "bag folder to record; empty: bags/treadgait_<UTC time>"),
        "warmup_speed": ("0.7", "m/s the planner solves before any command (the first stage's)"),
        "start_delay": ("90.0", "s before the protocol starts its schedule (the planner's cold warm-up: about 65 s)"),
    }
    declared = [DeclareLaunchArgument(name, default_value=default, description=text)
                for name, (default, text) in arguments.items()]
    value = {name: LaunchConfiguration(name) for name in arguments}
    return LaunchDescription(declared + [
        Node(package=PACKAGE, executable="recorder", name="recorder", output="screen",
             parameters=[str(config / "recorder.yaml"), {"output": value["bag"]}]),
        Node(package=PACKAGE, executable="planner", name="planner", output="screen",
             parameters=[str(config / "planner.yaml"),
                         {"intervals": value["intervals"], "cache_folder": value["cache_folder"],
                          "warmup_speed": value["warmup_speed"]}]),
        Node(package=PACKAGE, executable="protocol", name="protocol", output="screen",
             parameters=[str(config / "protocol.yaml"),
                         {"schedule_file": value["schedule_file"], "start_delay": value["start_delay"]}]),
    ])
