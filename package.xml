<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>treadgait_ros</name>
  <version>0.1.0</version>
  <description>Predictive treadmill gait by direct-collocation optimal control, with ROS 2 planner, protocol and recorder nodes.</description>
  <maintainer email="treadgait@example.org">treadgait_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- what the nodes import -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>treadgait_msgs</exec_depend>
  <!-- what launch/treadgait_demo.launch.py imports (a full ROS install: not in these pip wheels) -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- casadi, mcap, rosbags and foxglove-sdk have no rosdep keys on every platform: pip-installed from requirements.txt -->

  <test_depend>python3-pytest</test_depend>
  <!-- the linter of the test command (ruff.toml) is pip-installed from requirements.txt -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
