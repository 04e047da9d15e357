"""The timeline of a recorded planner run: belt-speed commands, published solutions, played vertical GRFs."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)


def timeline_figure(run, path: Path) -> Path:
    """Belt-speed commands [m/s], published solutions and the played vertical GRFs [BW] over
    the recording of a planning.recorded_run.RecordedRun (s since its first message)."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(11.0, 6.0))
    if run.commands:
        top.plot(*zip(*run.commands), label="belt-speed command")
    top.plot([t for t, _ in run.gaits], [g.speed for _, g in run.gaits], "o", label="gait solution published")
    top.set_ylabel("belt speed (m/s)")
    top.legend()
    for foot, series in run.vertical_grf_bw.items():
        if series:
            bottom.plot(*zip(*series), lw=0.8, label=f"grf/{foot} force z")
    bottom.set_ylabel("played vertical GRF (BW)")
    bottom.set_xlabel("time since the first recorded message (s)")
    if bottom.lines:
        bottom.legend()
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
