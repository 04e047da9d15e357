"""Static checks of the repository: the linter (ruff, configured in ruff.toml) passes, package.xml
declares the ROS packages the code imports (and no others), and the speed limits have one
definition and one check."""
import ast
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROS_PACKAGE = re.compile(r"^(rclpy|launch|launch_ros|ament_index_python|\w+_msgs|\w+_srvs|\w+_interfaces)$")


def test_ruff_passes():
    run = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", str(ROOT)], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


def _imported_top_levels(folders) -> set[str]:
    names = set()
    for folder in folders:
        for path in (ROOT / folder).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.Import):
                    names |= {alias.name.split(".")[0] for alias in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names.add(node.module.split(".")[0])
    return names


def test_package_xml_declares_the_ros_packages_the_code_imports():
    declared = {e.text for e in ET.parse(ROOT / "package.xml").getroot().iter("exec_depend")}
    ros_declared = {name for name in declared if not name.startswith("python3-")}
    imported = {name for name in _imported_top_levels(["treadgait_ros", "launch"]) if ROS_PACKAGE.match(name)}
    assert imported - ros_declared == set(), "imported, not declared"
    assert ros_declared - imported == set(), "declared, not imported"


def test_speed_limits_have_one_definition_and_one_check():
    """The admissible speeds are written once (config/gait.yaml speed_limits) and checked by one
    function (GaitSettings.check_speed); no node, schedule or problem keeps limits of its own."""
    configs = {p.name: p.read_text() for p in (ROOT / "config").rglob("*.yaml")}
    defining = [name for name, text in configs.items() if re.search(r"^\s*(speed_limits|max_speed|min_speed):", text, re.M)]
    assert defining == ["gait.yaml"]
    sources = {p: p.read_text() for p in (ROOT / "treadgait_ros").rglob("*.py")}
    checks = [p.name for p, text in sources.items() if re.search(r"def check_speed\b", text)]
    assert checks == ["gait_settings.py"]
    literal_limits = [p.name for p, text in sources.items() if re.search(r"(max|min)_speed\s*=", text)]
    assert literal_limits == []
