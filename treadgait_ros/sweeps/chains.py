"""Warm starts inside a sweep: per edit and surface, a tree over the speeds.

The middle speed (the lower middle of an even count) is solved cold; each other speed starts
from its neighbour towards the middle (speed continuation, as `study` does), so the two sides
of every edit run in parallel and the edits' trees fill the workers. Work first: a case whose
subtree holds more cases is started before one with fewer (the roots before the leaves).
"""
from __future__ import annotations

from treadgait_ros.sweeps.sweep_config import SweepCase, SweepPlan


def parents(plan: SweepPlan) -> dict[SweepCase, SweepCase | None]:
    """The case each case warm-starts from (None: cold)."""
    out: dict = {}
    for edit in plan.edits:
        for surface in plan.surfaces:
            chain = [c for c in plan.cases if c.edit == edit and c.surface == surface]
            root = (len(chain) - 1) // 2
            for i, case in enumerate(chain):
                out[case] = None if i == root else chain[i + 1] if i < root else chain[i - 1]
    return out


def subtree_sizes(parent: dict[SweepCase, SweepCase | None]) -> dict[SweepCase, int]:
    """How many cases hang from each case (itself included): its scheduling priority."""
    size = dict.fromkeys(parent, 1)
    for case in parent:
        up = parent[case]
        while up is not None:
            size[up] += 1
            up = parent[up]
    return size
