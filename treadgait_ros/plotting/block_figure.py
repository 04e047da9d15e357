"""Fig. 3 of the paper for one block motion: tracked and predicted states on top, vertical
GRF in body weights below."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from treadgait_ros.models.naming import value_path  # noqa: E402

_LABELS = {"block_tx": ("tx", "m", 1.0), "block_ty": ("ty", "m", 1.0),
           "block_rz": ("rz", "deg", float(np.rad2deg(1.0)))}


def block_figure(model, result, path) -> Path:
    """Write the figure of a MotionResult to path (PNG); returns the path."""
    motion = result.motion
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 6.0), sharex=True)
    label, unit, scale = _LABELS[motion.tracked]
    name = value_path(model, motion.tracked)
    top.plot(result.tracking.time, result.tracking[name] * scale, "k--", label="tracked")
    top.plot(result.predicted.time, result.predicted[name] * scale, "C0-", label="predicted")
    top.set_ylabel(f"{label} ({unit})")
    top.set_title(f"Block {motion.name}: rmse {result.measures['rmse']:.3g} {result.measures['rmse_unit']}")
    top.legend(loc="best")
    bw = result.body_weight
    bottom.plot(result.tracking.time, result.tracking_grf[:, 1] / bw, "k--", label="tracked")
    bottom.plot(result.predicted.time, result.predicted_grf[:, 1] / bw, "C3-", label="predicted")
    bottom.axhline(1.0, color="0.6", lw=0.8)
    bottom.set_ylabel("vertical GRF (BW)")
    bottom.set_xlabel("time (s)")
    bottom.legend(loc="best")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
