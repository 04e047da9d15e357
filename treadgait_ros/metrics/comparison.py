"""Comparing two equally sampled series."""
from __future__ import annotations

import numpy as np


def rmse(a, b) -> float:
    """Root-mean-square difference of equally sampled series."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.sqrt(np.mean((a - b) ** 2)))
