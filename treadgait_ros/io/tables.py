"""Named columns against time as a .csv, or as both an OpenSim .sto and a .csv."""
from __future__ import annotations

import csv
from pathlib import Path

from treadgait_ros.io.sto import write_sto


def write_csv(path: Path, time, columns: dict) -> Path:
    """Write path as CSV: a header row (`time` then the labels), then one row a sample."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["time"] + list(columns))
        for i, t in enumerate(time):
            writer.writerow([repr(float(t))] + [repr(float(columns[k][i])) for k in columns])
    return path


def write_columns(stem: Path, time, columns: dict, *, in_degrees: bool = False) -> list[Path]:
    """Write <stem>.sto and <stem>.csv (first column `time`, s); returns both paths."""
    stem = Path(stem)
    sto = write_sto(stem.with_suffix(".sto"), time, columns, name=stem.name, in_degrees=in_degrees)
    return [sto, write_csv(stem.with_suffix(".csv"), time, columns)]
