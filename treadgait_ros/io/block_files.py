"""Files of one block motion: solutions (.sto, .csv), GRFs (.sto, .csv), measures (.json)."""
from __future__ import annotations

import json
from pathlib import Path

from treadgait_ros.io.solution_files import write_solution
from treadgait_ros.io.tables import write_columns

GRF_COLUMNS = ("force_vx", "force_vy", "force_vz", "force_px", "force_py", "force_pz")


def grf_columns(contact: str, grf) -> dict:
    """ExternalLoads-style columns (<contact>_force_vx ... _pz) of an (n, 6) GRF array."""
    return {f"{contact}_{c}": grf[:, i] for i, c in enumerate(GRF_COLUMNS)}


def write_block_motion(model, result, directory) -> list[Path]:
    """Everything of a MotionResult into directory (created); returns the files written."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    contact = model.contact_names[0]
    written = []
    for stage, sol, grf in (("tracking", result.tracking, result.tracking_grf),
                            ("predicted", result.predicted, result.predicted_grf)):
        for suffix in (".sto", ".csv", ".json"):
            written.append(write_solution(sol, directory / f"{stage}_solution{suffix}"))
        written += write_columns(directory / f"{stage}_grf", sol.time, grf_columns(contact, grf))
    measures = directory / "measures.json"
    measures.write_text(json.dumps(result.measures, indent=1))
    written.append(measures)
    return written
