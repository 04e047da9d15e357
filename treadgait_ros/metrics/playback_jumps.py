"""Jumps in a played motion: during each transition the planner played, the largest jump of a
joint angle, against the largest in its steady walking.

Samples are the played joint angles [rad] at the player's clock times [s]. A jump is the
change of a joint's angular velocity from one step between consecutive samples to the next,
per the mean of their durations, times the median duration squared: (dq_k / dt_k - dq_(k-1) /
dt_(k-1)) / ((dt_k + dt_(k-1)) / 2) x dt^2 [rad], the most of any joint; at even ticks,
|dq_k - dq_(k-1)|, the step against the one its predecessor predicts. A hand-over to the wrong
angle shows as a jump of that size, one to the wrong angular velocity as that velocity's change
times dt; a smooth motion's jumps stay at its angular acceleration times dt^2, however fast it
moves (a faster gait takes larger steps, not larger jumps) and however unevenly it is sampled.
Pairs whose time step is not within half a period of the median are left out
(a late tick moves further), and so are the jumps they take part in.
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
# a transition's window also plays the new gait, whose largest jump is steady walking's up to
# where the ticks fall on its peak acceleration, and the transition's own motion, whose
# accelerations need not stay within the steady gaits' (the transition demo's foot-flat, spread
# over four ticks mid-ramp: 20 % over): a jump stands out by more than this fraction
JUMP_MARGIN = 0.25


@dataclass(frozen=True)
class TransitionJumps:
    """One played transition: what it joined, its window [s], the largest jump (module
    docstring) in it and in steady walking [rad], and how many jumps each held."""

    label: str
    start_s: float
    end_s: float
    largest_jump_rad: float
    steady_largest_jump_rad: float
    jumps: int
    steady_jumps: int

    @property
    def smooth(self) -> bool:
        """No jump in the transition's window exceeds steady walking's largest by JUMP_MARGIN."""
        return self.largest_jump_rad <= (1.0 + JUMP_MARGIN) * self.steady_largest_jump_rad


@dataclass(frozen=True)
class PlaybackJumps:
    """Every transition's jumps, steady walking's largest jump [rad] (nan: none) and the
    largest jump at a swap between two gaits [rad] (nan: none)."""

    transitions: list[TransitionJumps]
    steady_largest_jump_rad: float
    swap_largest_jump_rad: float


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


def _largest(jump, kept) -> float:
    return float(jump[kept].max()) if kept.any() else float("nan")


def playback_jumps(times, angles, reports: list[tuple[float, str]]) -> PlaybackJumps:
    """The jumps of samples at `times` (n,) [s] with `angles` (n, joints) [rad], against the
    planner's `reports` (time-ordered; module docstring). Jump k is of the step from sample
    k + 1 to k + 2 against the step from k to k + 1; a time window holds the jumps it overlaps."""
    t = np.asarray(times, dtype=float)
    q = np.asarray(angles, dtype=float).reshape(t.size, -1)
    if t.size < 4:
        return PlaybackJumps([], float("nan"), float("nan"))
    dt = np.diff(t)
    tick = np.median(dt)
    velocity = np.diff(q, axis=0) / dt[:, None]
    acceleration = np.diff(velocity, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    jump = np.max(np.abs(acceleration), axis=1) * tick ** 2
    on_time = np.abs(dt - tick) < 0.5 * tick
    on_time = on_time[1:] & on_time[:-1]
    first, last = t[:-2], t[2:]   # the samples a jump spans

    def within(a, b):
        return on_time & (last >= a) & (first <= b)

    windows = _windows(reports)
    inside, swapped = np.zeros(jump.size, dtype=bool), np.zeros(jump.size, dtype=bool)
    for _, a, b in windows:
        inside |= within(a, b)
    for a, b in _swaps(reports):
        swapped |= within(a, b)
    report_times = np.array([r for r, _ in reports])

    def gait_at(times_):
        index = np.searchsorted(report_times, times_, side="right") - 1
        return np.array([i >= 0 and reports[i][1].startswith(GAIT_PREFIX) for i in index], dtype=bool)

    steady = on_time & gait_at(first) & gait_at(last) & ~inside & ~swapped
    steady_max = _largest(jump, steady)
    masks = [(label, a, b, within(a, b)) for label, a, b in windows]
    out = [TransitionJumps(label, a, b, _largest(jump, kept), steady_max, int(kept.sum()), int(steady.sum()))
           for label, a, b, kept in masks]
    return PlaybackJumps(out, steady_max, _largest(jump, swapped & ~inside))
