"""treadgait_ros: predictive treadmill gait by direct collocation (library, CLI, ROS 2 nodes).

The numerical core (collocation, models, problems, metrics, io, plotting) imports nothing
from ROS; the nodes in treadgait_ros.nodes are thin layers over it.
"""
import os

# IPOPT's MUMPS calls OpenBLAS, whose idle threads spin against the threads that evaluate the
# collocation points (40 gait iterations on 2 cores: 8.7 s of system time, 0.7 s with one
# BLAS thread, and 12 % less wall time). Read when casadi loads its OpenBLAS, so set here
# before anything imports casadi; a value the user set wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"
