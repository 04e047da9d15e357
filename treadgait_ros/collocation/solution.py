"""The result of a solve: time series by name plus how the solver fared.

A Solution holds values on the points of the mesh it was solved on (time in s from 0).
It is plain data: files (treadgait_ros.io.solution_files) and other meshes
(`interpolate`) are made from it without the problem that produced it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from treadgait_ros.errors import InputError


def der_name(state: str) -> str:
    """Series name of the time derivative of a state whose dynamics are implicit."""
    return f"der({state})"


@dataclass
class Solution:
    """time: (n,) s; states/controls/derivatives: name -> (n,) arrays (derivatives named
    der_name(state)); parameters: name -> float.

    objective: the NLP objective; costs: value of each named cost term; iterations, status
    (IPOPT's return status), success, solve_time_s (wall time of the NLP solve, s);
    meta: free-form facts (problem name, scheme, intervals, ...); multipliers: the NLP's
    bound and constraint multipliers ("lam_x", "lam_g" arrays) with the "layout" signature
    of the transcription they belong to, for warm starts of the same NLP layout; coarse: the
    same gait's optimum on a coarser mesh, with its multipliers, for two-level warm starts
    (problems/gait_strategy.two_level_descend), or None.
    """

    time: np.ndarray
    states: dict[str, np.ndarray] = field(default_factory=dict)
    controls: dict[str, np.ndarray] = field(default_factory=dict)
    derivatives: dict[str, np.ndarray] = field(default_factory=dict)
    parameters: dict[str, float] = field(default_factory=dict)
    objective: float = float("nan")
    costs: dict[str, float] = field(default_factory=dict)
    iterations: int = 0
    status: str = "not solved"
    success: bool = False
    solve_time_s: float = 0.0
    meta: dict = field(default_factory=dict)
    multipliers: dict = field(default_factory=dict)
    coarse: Solution | None = None

    def __post_init__(self) -> None:
        self.time = np.asarray(self.time, dtype=float)
        n = self.time.size
        for group in (self.states, self.controls, self.derivatives):
            for name, values in group.items():
                group[name] = np.asarray(values, dtype=float)
                if group[name].shape != (n,):
                    raise InputError(
                        f"series {name!r} has shape {group[name].shape}, time has {n} points"
                    )

    @property
    def duration(self) -> float:
        """Final minus initial time, s."""
        return float(self.time[-1] - self.time[0])

    @property
    def series(self) -> dict[str, np.ndarray]:
        """All time series by name: states, then controls, then derivatives."""
        return {**self.states, **self.controls, **self.derivatives}

    def __getitem__(self, name: str) -> np.ndarray:
        series = self.series
        if name not in series:
            raise InputError(f"solution has no series named {name!r}; it has {sorted(series)}")
        return series[name]

    def __contains__(self, name: str) -> bool:
        return name in self.series

    def interpolate(self, time) -> Solution:
        """The same solution sampled at other times (s, within [time[0], time[-1]]), linearly;
        the multipliers only on the same times, and no coarse counterpart (callers that move a
        solution to another surface or speed move its counterpart themselves)."""
        time = np.asarray(time, dtype=float)

        def resample(group):
            return {k: np.interp(time, self.time, v) for k, v in group.items()}

        return Solution(
            time=time,
            states=resample(self.states),
            controls=resample(self.controls),
            derivatives=resample(self.derivatives),
            parameters=dict(self.parameters),
            objective=self.objective,
            costs=dict(self.costs),
            iterations=self.iterations,
            status=self.status,
            success=self.success,
            solve_time_s=self.solve_time_s,
            meta=dict(self.meta),
            multipliers=dict(self.multipliers) if np.array_equal(time, self.time) else {},
        )

    def at_normalized_time(self, tau) -> dict[str, np.ndarray]:
        """All series sampled at normalized times tau in [0, 1] (0 = start, 1 = end)."""
        tau = np.asarray(tau, dtype=float)
        s = (self.time - self.time[0]) / max(self.duration, 1e-300)
        return {k: np.interp(tau, s, v) for k, v in self.series.items()}
