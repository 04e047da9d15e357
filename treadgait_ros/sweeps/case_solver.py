"""One case solved where a worker runs it, as `treadgait predict` would solve it.

A task is plain data (so it travels to any node of a cluster): the gait parameters, the edits,
surface and speed [m/s], the guess's half-cycle JSON text (or None: cold) and where to note the
attempt. The answer is plain data too: the predict files as bytes, the measures, the pid, or
the error that stopped it. Problems are built once per worker process and settings.
"""
from __future__ import annotations

import json
import os
import socket
import tempfile
import time
import traceback
from pathlib import Path

from treadgait_ros.io.atomic import write_atomic
from treadgait_ros.io.gait_files import write_gait_result
from treadgait_ros.io.solution_files import solution_from_dict
from treadgait_ros.models import ModelEdits
from treadgait_ros.planning import GaitService, cache_key
from treadgait_ros.plotting.gait_figure import gait_figure
from treadgait_ros.problems.gait_settings import load_gait_settings

_SERVICES: dict[str, GaitService] = {}   # this worker's services by cache key


def _service(parameters: dict, edits: dict) -> GaitService:
    settings = load_gait_settings(parameters)
    model_edits = ModelEdits(**edits)
    key = cache_key(settings, model_edits)
    if key not in _SERVICES:
        _SERVICES[key] = GaitService(settings, model_edits)
    return _SERVICES[key]


def note_attempt(path: str | None, facts: dict) -> None:
    """Write the attempt's facts (pid, host, guess) where the driver reads them (best effort:
    a node without the output folder just skips it)."""
    if not path:
        return
    try:
        write_atomic(Path(path), json.dumps(facts, indent=1))
    except OSError:
        pass


def solve_case(task: dict) -> dict:
    """Solve one task (see the module docstring); never raises for a failed solve."""
    started = time.monotonic()
    facts = {"attempt": task["attempt"], "pid": os.getpid(), "host": socket.gethostname(),
             "guess": task.get("guess_case"), "threads": os.environ.get("TREADGAIT_THREADS")}
    note_attempt(task.get("attempt_file"), facts)
    try:
        service = _service(task["parameters"], task["edits"])
        surface = service.surface(task["speed"], task["surface"])
        guess = solution_from_dict(json.loads(task["guess_text"])) if task.get("guess_text") else None
        result = service.predict(surface, guess)
        with tempfile.TemporaryDirectory(prefix="treadgait-case-") as tmp:
            write_gait_result(result, tmp)
            label = f"{surface.kind} {surface.speed:g} m/s"
            gait_figure(service.model, {label: result}, Path(tmp) / "gait.png", title=f"Predicted gait, {label}")
            files = {p.name: p.read_bytes() for p in sorted(Path(tmp).iterdir())}
        return {**facts, "files": files, "measures": result.measures, "error": None,
                "wall_s": time.monotonic() - started}
    except Exception as err:  # noqa: BLE001 - an application failure is recorded, never raised
        return {**facts, "files": {}, "measures": None, "wall_s": time.monotonic() - started,
                "error": f"{type(err).__name__}: {err}", "traceback": traceback.format_exc(limit=8)}
