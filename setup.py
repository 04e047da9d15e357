"""ament_python package treadgait_ros: solver library, CLI and ROS 2 nodes."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "treadgait_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["data/*/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", glob("config/*.yaml") + glob("config/*.xml")),
        ("share/" + PACKAGE + "/config/schedules", glob("config/schedules/*.yaml")),
        ("share/" + PACKAGE + "/config/foxglove", glob("config/foxglove/*.json")),
        ("share/" + PACKAGE + "/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="treadgait_ros developers",
    maintainer_email="treadgait@example.org",
    description="Predictive treadmill gait by direct collocation, with ROS 2 nodes.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "treadgait = treadgait_ros.cli.main:main",
            "protocol = treadgait_ros.nodes.protocol:main",
            "recorder = treadgait_ros.nodes.recorder:main",
            "planner = treadgait_ros.nodes.planner:main",
            "live = treadgait_ros.nodes.live:main",
        ],
    },
)
