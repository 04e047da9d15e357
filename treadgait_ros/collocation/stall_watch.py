"""A progress callback that stops an IPOPT descent once it has stalled: its lowest feasible
objective no longer falls. Used by the gait strategy's coarse searches (gait_strategy.descend)
and by the exact finish of convexified descents (solver.SolverOptions.finish_stall)."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

STALL_RELATIVE = 1e-4   # by default, a fall of the lowest feasible objective by less than this fraction of it is no progress
STALL_BAND = 1e-3       # a stalled descent stops at a feasible iterate within this fraction of that lowest
STALLED = "Stopped_Stalled"   # a phase's status when StallWatch stopped it


class Stall(NamedTuple):
    """When a descent counts as stalled (StallWatch(inner, *stall)): `iterations` without a fall
    of its lowest objective by `relative` of it, among iterates whose largest constraint
    violation is at most `feasibility`."""

    iterations: int
    feasibility: float
    relative: float = STALL_RELATIVE


@dataclass
class StallWatch:
    """Progress callback of one IPOPT phase (wrapping `inner`, the caller's, which may be None)
    that asks IPOPT to stop once the descent has stalled: `iterations` iterations have passed
    since the lowest objective among feasible iterates (largest constraint violation at most
    `feasibility`) last fell, in all, by `relative` of it, and the iterate is feasible and within
    STALL_BAND of that lowest. `fired`: the iteration it stopped at (None: it did not).
    Why: the default costs' descents cycled near their optimum, the objective within 0.1 % for
    1450 iterations, their NLP error above the acceptable level (README, known limits)."""

    inner: Callable | None
    iterations: int
    feasibility: float
    relative: float = STALL_RELATIVE
    best: float = field(default=np.inf, init=False)        # the lowest feasible objective so far
    reference: float = field(default=np.inf, init=False)   # ... when it last fell by STALL_RELATIVE (at `since`)
    since: int = field(default=0, init=False)
    fired: int | None = field(default=None, init=False)

    def __call__(self, info) -> bool:
        """True to stop IPOPT: when the caller's callback says so, or the descent has stalled."""
        stop = bool(self.inner(info)) if self.inner is not None else False
        if info.infeasibility > self.feasibility or not np.isfinite(info.objective):
            return stop
        self.best = min(self.best, info.objective)
        if not np.isfinite(self.reference) or self.best < self.reference - self.relative * abs(self.reference):
            self.reference, self.since = self.best, info.iteration
        if (info.iteration - self.since >= self.iterations
                and info.objective <= self.best + STALL_BAND * abs(self.best)):
            self.fired = info.iteration
            return True
        return stop
