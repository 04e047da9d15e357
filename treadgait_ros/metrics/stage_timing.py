"""Was each belt speed's gait ready in time? From a recording's belt-speed commands and the
times its gait solutions were published.

A stage is a run of one commanded speed held for at least `hold_s` (ramps are not stages). Its
gait is in time when a solution for that speed (within `speed_tol`) was published before the
stage ended: during the stage, or before it began (a warm-up, the cache, an earlier stage).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StageTiming:
    """One stage: commanded speed [m/s], start and end [s, the recording's clock], the time of
    the first solution for it published before its end (None: none), and whether it was in time."""

    speed: float
    start_s: float
    end_s: float
    first_gait_s: float | None

    @property
    def in_time(self) -> bool:
        """A gait was published before the stage ended."""
        return self.first_gait_s is not None

    @property
    def wait_s(self) -> float | None:
        """s from the stage's start to its gait (0 when the gait was there before it began)."""
        return None if self.first_gait_s is None else max(0.0, self.first_gait_s - self.start_s)


def stages(commands: list[tuple[float, float]], hold_s: float = 1.0) -> list[tuple[float, float, float]]:
    """(speed, start, end) of each run of equal commanded values (time-ordered (t [s], speed
    [m/s]) pairs) that lasts at least hold_s."""
    out, start = [], 0
    for i in range(1, len(commands) + 1):
        if i == len(commands) or commands[i][1] != commands[start][1]:
            t0, t1 = commands[start][0], commands[i - 1][0]
            if t1 - t0 >= hold_s:
                out.append((commands[start][1], t0, t1))
            start = i
    return out


def stage_timing(commands: list[tuple[float, float]], gaits: list[tuple[float, float]],
                 hold_s: float = 1.0, speed_tol: float = 5e-4) -> list[StageTiming]:
    """The timing of every stage of `commands` against the published `gaits` ((t [s], speed
    [m/s]) pairs, the same clock)."""
    out = []
    for speed, start, end in stages(commands, hold_s):
        times = [t for t, v in gaits if abs(v - speed) <= speed_tol and t <= end]
        out.append(StageTiming(speed, start, end, min(times) if times else None))
    return out
