"""Jumps in a played motion: the largest joint-angle step between consecutive samples during
each transition the planner played, against the largest in its steady walking.

Samples are the played joint angles [rad] at the player's clock times [s]. Pairs whose time
step is not within half a period of the median are left out (a late tick moves further).
What played comes from the planner's reports ((t [s], text) pairs, GaitPlayback.playing): a
sample played what the last report before it said. A transition's window runs from one report
period before its first report to one after its last, so that both hand-overs (from the old
gait at its stride start, to the new gait) fall in it. Steady walking: the pairs outside every
transition window and more than a report period from any change of the reported gait (a
swap, whose pairs are reported apart).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TRANSITION_PREFIX, GAIT_PREFIX = "transition ", "gait "   # what a report says plays (GaitPlayback.playing)


@dataclass(frozen=True)
class TransitionSteps:
    """One played transition: what it joined, its window [s], the largest joint-angle step
    between consecutive samples in it and in steady walking [rad], and how many pairs each
    held."""

    label: str
    start_s: float
    end_s: float
    largest_step_rad: float
    steady_largest_step_rad: float
    pairs: int
    steady_pairs: int

    @property
    def smooth(self) -> bool:
        """No step in the transition's window is larger than steady walking's largest."""
        return self.largest_step_rad <= self.steady_largest_step_rad


@dataclass(frozen=True)
class PlaybackSteps:
    """Every transition's steps, steady walking's largest step [rad] (nan: none) and the
    largest step at a swap between two gaits [rad] (nan: none)."""

    transitions: list[TransitionSteps]
    steady_largest_step_rad: float
    swap_largest_step_rad: float


def _period(reports) -> float:
    """s between consecutive reports (median; 0 for fewer than two)."""
    times = np.array([t for t, _ in reports])
    return float(np.median(np.diff(times))) if times.size > 1 else 0.0


def _windows(reports: list[tuple[float, str]]) -> list[tuple[str, float, float]]:
    """(label, start, end) [s] of each run of consecutive reports of one transition (however
    late a report came: a stalled status timer does not split it), widened by a report period."""
    period = _period(reports)
    out, previous = [], None
    for t, text in reports:
        if text.startswith(TRANSITION_PREFIX):
            label = text[len(TRANSITION_PREFIX):]
            if previous == text:
                out[-1] = (label, out[-1][1], t)
            else:
                out.append((label, t, t))
        previous = text
    return [(label, a - period, b + period) for label, a, b in out]


def _swaps(reports: list[tuple[float, str]]) -> list[tuple[float, float]]:
    """(start, end) [s] around each change between two reported gaits, widened by a period."""
    period = _period(reports)
    return [(a - period, b + period) for (a, x), (b, y) in zip(reports, reports[1:])
            if x != y and x.startswith(GAIT_PREFIX) and y.startswith(GAIT_PREFIX)]


def _largest(step, pairs) -> float:
    return float(step[pairs].max()) if pairs.any() else float("nan")


def playback_steps(times, angles, reports: list[tuple[float, str]]) -> PlaybackSteps:
    """The steps of samples at `times` (n,) [s] with `angles` (n, joints) [rad], against the
    planner's `reports` (time-ordered; module docstring)."""
    t = np.asarray(times, dtype=float)
    q = np.asarray(angles, dtype=float).reshape(t.size, -1)
    if t.size < 3:
        return PlaybackSteps([], float("nan"), float("nan"))
    dt = np.diff(t)
    step = np.max(np.abs(np.diff(q, axis=0)), axis=1)
    on_time = np.abs(dt - np.median(dt)) < 0.5 * np.median(dt)

    def within(a, b):
        return on_time & (t[1:] >= a) & (t[:-1] <= b)

    windows = _windows(reports)
    inside, swapped = np.zeros(step.size, dtype=bool), np.zeros(step.size, dtype=bool)
    for _, a, b in windows:
        inside |= within(a, b)
    for a, b in _swaps(reports):
        swapped |= within(a, b)
    report_times = np.array([r for r, _ in reports])
    index = np.searchsorted(report_times, t[1:], side="right") - 1
    gait = np.array([i >= 0 and reports[i][1].startswith(GAIT_PREFIX) for i in index], dtype=bool)
    steady = on_time & gait & ~inside & ~swapped
    steady_max = _largest(step, steady)
    out = [TransitionSteps(label, a, b, _largest(step, within(a, b)), steady_max, int(within(a, b).sum()),
                           int(steady.sum())) for label, a, b in windows]
    return PlaybackSteps(out, steady_max, _largest(step, swapped & ~inside))
