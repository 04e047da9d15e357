"""Solver progress on stderr, so stdout stays free for --json."""
from __future__ import annotations

import sys

from treadgait_ros.collocation import IterationInfo


def print_progress(prefix: str, every: int = 10):
    """A progress(stage, info) callback printing one line every `every` iterations."""

    def report(stage: str, info: IterationInfo) -> None:
        if info.iteration % every == 0:
            print(f"[{prefix} {stage}] iteration {info.iteration:4d}  objective {info.objective:.4e}"
                  f"  infeasibility {info.infeasibility:.2e}  {info.elapsed_s:6.1f} s",
                  file=sys.stderr, flush=True)

    return report
