"""OpenSim storage (.sto) files: tab-separated columns under a key=value header.

Written in the version-1 layout OpenSim's Storage and TimeSeriesTable readers both accept
(`version=1`, `nRows`, `nColumns`, `inDegrees`, `endheader`, then `time` and the columns).
Read: that layout and the version-3 one Moco writes, LF or CRLF line ends.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from treadgait_ros.errors import InputError


@dataclass
class StoTable:
    """time: (n,) s; columns: label -> (n,) values; metadata: header key -> value strings."""

    time: np.ndarray
    columns: dict[str, np.ndarray]
    metadata: dict[str, str] = field(default_factory=dict)

    @property
    def in_degrees(self) -> bool:
        """True when rotational columns are in degrees (header inDegrees=yes)."""
        return self.metadata.get("inDegrees", "no").strip().lower() == "yes"


def write_sto(path, time, columns: dict, *, name: str = "", in_degrees: bool = False,
              metadata: dict | None = None) -> Path:
    """Write columns (label -> (n,) values) against time (s) to path; returns the path."""
    path = Path(path)
    time = np.asarray(time, dtype=float).ravel()
    labels = list(columns)
    data = np.column_stack([time] + [np.asarray(columns[k], dtype=float).ravel() for k in labels])
    header = [name] if name else []
    header += ["version=1", f"nRows={data.shape[0]}", f"nColumns={data.shape[1]}",
               f"inDegrees={'yes' if in_degrees else 'no'}"]
    header += [f"{k}={v}" for k, v in (metadata or {}).items()]
    header += ["endheader", "\t".join(["time"] + labels)]
    rows = ["\t".join(_fmt(v) for v in row) for row in data]
    path.write_text("\n".join(header + rows) + "\n")
    return path


def _fmt(value: float) -> str:
    return "nan" if math.isnan(value) else repr(float(value))


def read_sto(path) -> StoTable:
    """Read a .sto (or .mot) file; InputError names the file and line when it is malformed."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such .sto file: {path}")
    lines = path.read_text().splitlines()
    metadata, i = {}, 0
    while i < len(lines) and lines[i].strip().lower() != "endheader":
        line = lines[i].strip()
        if "=" in line:
            key, _, value = line.partition("=")
            metadata[key.strip()] = value.strip()
        i += 1
    if i >= len(lines) - 1:
        raise InputError(f"{path}: no 'endheader' line followed by column labels")
    labels = [c.strip() for c in lines[i + 1].split("\t") if c.strip()]
    if not labels or labels[0].lower() != "time":
        raise InputError(f"{path}: first column must be 'time', got {labels[:1]}")
    rows = []
    for lineno, line in enumerate(lines[i + 2:], start=i + 3):
        if not line.strip():
            continue
        fields = [f for f in line.strip().split("\t")]
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise InputError(f"{path}:{lineno}: non-numeric value in {fields}") from None
        if len(values) != len(labels):
            raise InputError(f"{path}:{lineno}: {len(values)} values for {len(labels)} columns")
        rows.append(values)
    data = np.array(rows, dtype=float).reshape(-1, len(labels))
    return StoTable(
        time=data[:, 0],
        columns={label: data[:, j + 1] for j, label in enumerate(labels[1:])},
        metadata=metadata,
    )
