"""Output folders of the CLI: created, writable, or a clear error."""
from __future__ import annotations

import os
from pathlib import Path

from treadgait_ros.errors import InputError


def output_dir(out: Path) -> Path:
    """The folder `out`, created if needed; InputError when it cannot be written."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out} exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"--out {out} cannot be created: {err.strerror}") from None
    if not os.access(out, os.W_OK):
        raise InputError(f"--out {out} is not writable")
    return out
