"""Spawn the OpenSim worker (opensim_worker.py) in .venv-opensim and return its results."""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from treadgait_ros.errors import TreadgaitError

WORKER = Path(__file__).with_name("opensim_worker.py")
# The repository root (this file is treadgait_ros/oracle/runner.py).
REPO = Path(__file__).resolve().parents[2]
PYTHON_ENV = "TREADGAIT_OPENSIM_PYTHON"
# Variables of the main venv that would make the other interpreter load wrong libraries.
STRIPPED_ENV = ("LD_LIBRARY_PATH", "_ROS_WHEELS_BOOTSTRAP_COMPLETE", "PYTHONPATH", "PYTHONHOME",
                "VIRTUAL_ENV")


class OracleError(TreadgaitError):
    """OpenSim (the oracle) is missing or failed."""


def opensim_python() -> Path:
    """The interpreter of .venv-opensim ($TREADGAIT_OPENSIM_PYTHON overrides)."""
    python = Path(os.environ.get(PYTHON_ENV, REPO / ".venv-opensim" / "bin" / "python"))
    if not python.exists():
        raise OracleError(f"OpenSim interpreter not found: {python} (run scripts/setup.sh, which "
                          f"creates .venv-opensim with opensim==4.6, or set {PYTHON_ENV})")
    return python


def clean_env() -> dict[str, str]:
    """This process's environment without the variables in STRIPPED_ENV."""
    return {k: v for k, v in os.environ.items() if k not in STRIPPED_ENV}


def run_opensim(model_path: str | Path, coordinate_names, muscle_names, contact_names,
                quantities, q, qd=None, qdd=None, a=None, e=None, contact_qd=None,
                edits: dict | None = None, timing_repeats: int = 0,
                timeout: float = 1800.0, ft=None, dft=None) -> dict[str, np.ndarray]:
    """Evaluate `quantities` (see opensim_worker.py) with OpenSim at N states.

    q, qd, qdd: (N, nq) in the order of coordinate_names; a, e: (N, n_muscles) in the
    order of muscle_names; contact_qd: optional (N, nq) speeds for a second contact-force
    evaluation; edits: ModelEdits.as_dict(); ft, dft: (N, n_muscles) normalized tendon
    forces and their derivatives [1/s] of the compliant muscles (quantity tendon_equilibrium;
    ignored for rigid ones). Returns arrays keyed by quantity.
    """
    q = np.atleast_2d(np.asarray(q, float))
    n = len(q)
    zeros_q = np.zeros_like(q)
    zeros_m = np.zeros((n, len(muscle_names)))
    arrays = {"q": q, "qd": zeros_q if qd is None else np.asarray(qd, float),
              "qdd": zeros_q if qdd is None else np.asarray(qdd, float),
              "a": zeros_m if a is None else np.asarray(a, float),
              "e": zeros_m if e is None else np.asarray(e, float)}
    if contact_qd is not None:
        arrays["contact_qd"] = np.asarray(contact_qd, float)
    arrays["ft"] = zeros_m if ft is None else np.asarray(ft, float)
    arrays["dft"] = zeros_m if dft is None else np.asarray(dft, float)
    settings = {"model": str(Path(model_path).resolve()), "edits": edits or {},
                "quantities": list(quantities), "timing_repeats": int(timing_repeats),
                "coordinate_names": list(coordinate_names), "muscle_names": list(muscle_names),
                "contact_names": list(contact_names)}
    python = opensim_python()
    with tempfile.TemporaryDirectory(prefix="treadgait_oracle_") as tmp:
        request, result = Path(tmp, "request.npz"), Path(tmp, "result.npz")
        np.savez(request, settings=np.array(json.dumps(settings)), **arrays)
        proc = subprocess.run([str(python), str(WORKER), str(request), str(result)],
                              env=clean_env(), capture_output=True, text=True, timeout=timeout)
        if not result.exists():
            raise OracleError(f"OpenSim worker failed (exit {proc.returncode}): "
                              f"{_last_line(proc.stderr or proc.stdout)}")
        with np.load(result) as data:
            out = {k: data[k] for k in data.files}
    if "error" in out:
        raise OracleError(f"OpenSim worker failed: {_last_line(str(out['error']))}")
    return out


def _last_line(text: str) -> str:
    """The last non-empty line of a traceback or log (the error itself)."""
    lines = [line.strip() for line in (text or "").splitlines() if line.strip()]
    return lines[-1] if lines else "no output"
