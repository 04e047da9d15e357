"""A sweep's summary: each measure against speed, one line per model edit (and surface)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)

PANELS = (("objective", "objective (effort per distance)"), ("step_length_m", "step length (m)"),
          ("step_time_s", "step time (s)"), ("peak_vgrf_bw", "peak vertical GRF (BW)"),
          ("peak_hip_extension_deg", "peak hip extension (deg)"),
          ("peak_ankle_plantarflexion_deg", "peak ankle plantarflexion (deg)"))


def sweep_figure(rows: list[dict], path: str | Path, title: str = "Sweep") -> Path:
    """Plot results-table rows (results_table.table_row): converged cases as lines with dots
    against speed [m/s], one line per edit and surface; failed cases as crosses at the bottom."""
    fig, axes = plt.subplots(2, 3, figsize=(13.0, 7.0), sharex=True)
    lines: dict = {}
    for row in rows:
        lines.setdefault((row["edit"], row["surface"]), []).append(row)
    several_surfaces = len({s for _, s in lines}) > 1
    for ax, (name, label) in zip(axes.flat, PANELS):
        for (edit, surface), group in lines.items():
            good = sorted((r["speed_mps"], r[name]) for r in group if r["converged"] and r[name] is not None)
            legend = f"{edit} ({surface})" if several_surfaces else edit
            if good:
                ax.plot(*zip(*good), "o-", label=legend)
            failed = [r["speed_mps"] for r in group if not r["converged"]]
            if failed:
                ax.plot(failed, [ax.get_ylim()[0]] * len(failed), "x", color="k")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("speed (m/s)")
    axes.flat[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
