"""Each foot's ground reaction force as an arrow from its centre of pressure, for the 3D view
(visualization_msgs/Marker ARROW with two points), in the treadmill frame, ROS axes."""
from __future__ import annotations

import numpy as np

METERS_PER_BODY_WEIGHT = 0.5   # arrow length of a force of one body weight [m]
COLORS = {"left": (0.2, 0.5, 1.0, 0.9), "right": (1.0, 0.4, 0.1, 0.9)}   # RGBA of each foot's arrow


def grf_arrow(force, cop, body_weight: float, threshold: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(tail, head) [m] of the arrow of `force` (3,) [N] at `cop` (3,) [m]: METERS_PER_BODY_WEIGHT
    per body weight [N]; None while the force is below `threshold` [N] (foot in swing)."""
    force, cop = np.asarray(force, dtype=float), np.asarray(cop, dtype=float)
    if not np.linalg.norm(force) > threshold:
        return None
    return cop, cop + force * (METERS_PER_BODY_WEIGHT / body_weight)
