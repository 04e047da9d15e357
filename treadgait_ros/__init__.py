"""treadgait_ros: predictive treadmill gait by direct collocation (library, CLI, ROS 2 nodes).

The numerical core (collocation, models, problems, metrics, io, plotting) imports nothing
from ROS; the nodes in treadgait_ros.nodes are thin layers over it.
"""
__version__ = "0.1.0"
