"""One folder per case under the sweep's --out, named by the case's content.

    OUT/cases/<surface>_<speed mm/s>_<12 hex>/
        stride.sto, half_cycle.json, grf.sto, gait.png, measures.json, ...   (as `treadgait predict`)
        settings.yaml, edits.yaml    the case as `treadgait predict --config --edits` reads it
        attempt_<n>.json             written by the worker before it solves (pid, host, guess);
                                     an earlier run's are removed when the case is submitted again
        case.json                    written last: status finished or failed, attempts, reasons

The key hashes the planner's cache key (model file and reference by content, edits, every
setting that changes a solution), the surface and the speed in mm/s, so a changed model, edit
or setting never reads an old case. Every file is written atomically; a case is finished when
its case.json says so, so a worker killed mid-write leaves an unfinished case, never a wrong one.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import yaml

from treadgait_ros.io.atomic import write_atomic
from treadgait_ros.models.edits import YAML_NODE as EDITS_NODE
from treadgait_ros.planning import cache_key, speed_key
from treadgait_ros.sweeps.sweep_config import GAIT_NODE, SweepCase, SweepPlan

CASES = "cases"
CASE_FILE = "case.json"
ATTEMPT_NOTE = "attempt_{n}.json"
FINISHED, FAILED = "finished", "failed"


def case_key(plan: SweepPlan, case: SweepCase) -> str:
    """`<surface>_<speed in mm/s>_<12 hex>`: the folder name of a case, from its content."""
    facts = [cache_key(plan.settings, case.edit.edits), str(case.surface), speed_key(case.speed)]
    digest = hashlib.sha256(json.dumps(facts).encode("utf-8")).hexdigest()[:12]
    return f"{case.surface}_{speed_key(case.speed):04d}_{digest}"


class CaseStore:
    """The case folders of one sweep output folder."""

    def __init__(self, out: str | Path, plan: SweepPlan):
        self.out, self.plan = Path(out), plan
        self.keys = {case: case_key(plan, case) for case in plan.cases}

    def folder(self, case: SweepCase) -> Path:
        """The folder of a case (not created)."""
        return self.out / CASES / self.keys[case]

    def relative(self, path: Path) -> str:
        """A path inside the output folder, relative to it (how case.json names files)."""
        return Path(path).relative_to(self.out).as_posix()

    def record(self, case: SweepCase) -> dict | None:
        """The case.json of a case, or None (not finished nor failed, or unreadable)."""
        try:
            return json.loads((self.folder(case) / CASE_FILE).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None

    def finished(self, case: SweepCase) -> dict | None:
        """The record of a finished case whose half cycle is on disk, else None."""
        record = self.record(case)
        ok = record is not None and record.get("status") == FINISHED
        return record if ok and (self.folder(case) / "half_cycle.json").is_file() else None

    def notes(self, case: SweepCase) -> list[dict]:
        """The attempt notes in a case's folder (unreadable ones left out), by attempt number."""
        found = []
        for path in self.folder(case).glob(ATTEMPT_NOTE.format(n="*")):
            try:
                found.append(json.loads(path.read_text(encoding="utf-8")))
            except (OSError, ValueError):
                pass
        return sorted(found, key=lambda note: note["attempt"])

    def prepare(self, case: SweepCase) -> Path:
        """Create a case's folder with its settings.yaml and edits.yaml, without an earlier
        run's attempt notes; the folder."""
        folder = self.folder(case)
        folder.mkdir(parents=True, exist_ok=True)
        for note in folder.glob(ATTEMPT_NOTE.format(n="*")):
            note.unlink()
        # the case's whole model edits are in edits.yaml (the settings' model_edits followed by
        # the sweep's), so that `predict --config settings.yaml --edits edits.yaml` applies them once
        parameters = {**self.plan.parameters, "model_edits": []}
        write_atomic(folder / "settings.yaml", yaml.safe_dump({GAIT_NODE: {"ros__parameters": parameters}}))
        write_atomic(folder / "edits.yaml", yaml.safe_dump({EDITS_NODE: {"ros__parameters": case.edit.edits.as_dict()}}))
        return folder

    def write(self, case: SweepCase, files: dict[str, bytes], record: dict) -> Path:
        """A case's result files (name -> bytes), then its case.json, each atomically, into the
        folder `prepare` made when the case was submitted."""
        folder = self.folder(case)
        for name, data in files.items():
            write_atomic(folder / name, data)
        return write_atomic(folder / CASE_FILE, json.dumps(record, indent=1))


def predict_args(out: str | Path, record: dict, dest: str | Path) -> list[str]:
    """The `treadgait predict` arguments that solve a finished case on its own, as the sweep did:
    its settings.yaml and edits.yaml, its speed and surface, and the guess it started from."""
    out = Path(out)
    folder = out / CASES / record["case"]
    args = ["predict", "--belt-speed", repr(record["speed_mps"]), "--config", str(folder / "settings.yaml"),
            "--edits", str(folder / "edits.yaml"), "--out", str(dest), "--json"]
    if record["surface"] == "overground":
        args.append("--overground")
    if record.get("guess_file"):
        args += ["--guess", str(out / record["guess_file"])]
    return args
