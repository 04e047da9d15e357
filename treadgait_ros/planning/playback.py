"""Real-time playback of the current gait: wall time -> configuration, speeds, per-foot GRF, belt.

The full stride loops with its own period. Its forward coordinate (pelvis_tx) is detrended by
the stride's drift, so the loop closes and the model stays on the belt. A new gait swapped in
starts at the same fraction of its cycle; until then (and while a solve runs) the last good gait
keeps playing. Before any gait the model stands in its rest configuration. Each belt's position
[m, ground x] integrates the played gait's velocity of that belt (split belts: each its own),
so stance feet move with the stripes.
A transition (problems.gait_transition: the old gait's stride start to the new gait's, under a
belt-speed ramp) plays as one non-periodic segment between the two loops: it starts at the old
loop's next stride start and hands over to the new loop at the phase it ends on (the stride
start, or half a stride after an odd number of steps), its forward coordinate corrected
linearly so that it ends where the new loop's detrended one is (no jump); the belts follow its
ramp meanwhile. Thread-safe: swap() and transition() may come from the solver thread while
sample() runs on a timer.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from treadgait_ros.errors import InputError
from treadgait_ros.planning.plan import GaitPlan
from treadgait_ros.metrics.playback_jumps import GAIT_PREFIX, TRANSITION_PREFIX
from treadgait_ros.problems.gait_structure import gait_structure
from treadgait_ros.problems.surface import Surface, SurfaceKind
from treadgait_ros.models.naming import speed_path
from treadgait_ros.visualization import configurations, rest_configuration, wrench_to_ros
from treadgait_ros.visualization.frames import vector_to_ros

FEET = {"left": "l", "right": "r"}


@dataclass(frozen=True)
class PlaybackSample:
    """One instant: q (nq,) [rad or m] and qd (nq,) [rad/s or m/s] in model.coordinate_names order;
    wrench[foot] = (force (3,) [N], torque (3,) [N m] about the treadmill origin), ROS axes, for
    foot 'left' / 'right'; cop[foot] (3,) [m] its centre of pressure, ROS axes, treadmill frame;
    belt_x[side] [m] displacement along x of the belt under foot 'l' / 'r'; phase_s [s] into the
    stride; surface of the played gait (None: rest pose)."""

    q: np.ndarray
    qd: np.ndarray
    wrench: dict
    belt_x: dict
    phase_s: float
    surface: Surface | None
    cop: dict

    @property
    def speed(self) -> float | None:
        """Belt speed [m/s] of the played gait (split belts: the left's; None: rest pose)."""
        return None if self.surface is None else self.surface.speed

    def belt_speed(self, side: str) -> float:
        """Speed [m/s] of the belt under foot `side` (0 at rest)."""
        return 0.0 if self.surface is None else self.surface.side_speed(side)


class _Loop:
    """A stride as periodic arrays: time (n,) from 0 s, period [s], q/qd (n, nq), wrench arrays,
    the surface it is walked on."""

    def __init__(self, model, forward: int, plan: GaitPlan):
        stride = plan.stride
        self.surface = plan.surface
        self.time = stride.time - stride.time[0]
        self.period = float(self.time[-1])
        self.q = configurations(model, stride.states)
        self.qd = np.column_stack([stride[speed_path(model, c)] for c in model.coordinate_names])
        drift = self.q[-1, forward] - self.q[0, forward]
        self.q[:, forward] -= drift * self.time / self.period
        self.qd[:, forward] -= drift / self.period
        self.wrench = {foot: wrench_to_ros(plan.outputs[f"grf_{side}"], plan.outputs[f"cop_{side}"])
                       for foot, side in FEET.items()}
        self.cop = {foot: vector_to_ros(plan.outputs[f"cop_{side}"]) for foot, side in FEET.items()}

    def at(self, phase: float):
        """Index i and weight w of the linear interpolation at phase [s]: (1 - w) row i + w row i+1."""
        i = int(np.clip(np.searchsorted(self.time, phase, side="right") - 1, 0, self.time.size - 2))
        span = self.time[i + 1] - self.time[i]
        return i, float(np.clip((phase - self.time[i]) / span, 0.0, 1.0)) if span > 0 else 0.0

    def surface_at(self, phase: float) -> Surface:
        """The surface under the feet at phase [s]."""
        return self.surface

    def lerp(self, phase: float):
        """(q, qd, wrench, cop) at phase [s], linearly interpolated."""
        i, w = self.at(phase)

        def mix(rows):
            return (1.0 - w) * rows[i] + w * rows[i + 1]

        return (mix(self.q), mix(self.qd), {foot: (mix(f), mix(t)) for foot, (f, t) in self.wrench.items()},
                {foot: mix(c) for foot, c in self.cop.items()})


class _Segment(_Loop):
    """A transition as arrays like a loop's, played once: `period` is its duration; it ends on
    `end` at phase `end_phase` [s]."""

    def __init__(self, model, forward: int, transition, end: _Loop, end_phase: float):
        sol = transition.solution
        self.ramp, self.end, self.end_phase = transition.ramp, end, end_phase
        self.surface = Surface(SurfaceKind.TREADMILL, transition.ramp.end)
        self.time = sol.time - sol.time[0]
        self.period = float(self.time[-1])
        self.q = configurations(model, sol.states)
        self.qd = np.column_stack([sol[speed_path(model, c)] for c in model.coordinate_names])
        target = end.lerp(end_phase)[0][forward]
        gap = target - self.q[-1, forward]
        self.q[:, forward] += gap * self.time / self.period
        self.qd[:, forward] += gap / self.period
        self.wrench = {foot: wrench_to_ros(transition.outputs[f"grf_{side}"], transition.outputs[f"cop_{side}"])
                       for foot, side in FEET.items()}
        self.cop = {foot: vector_to_ros(transition.outputs[f"cop_{side}"]) for foot, side in FEET.items()}

    def surface_at(self, phase: float) -> Surface:
        """Tied belts at the ramp's speed at phase [s]."""
        return Surface(SurfaceKind.TREADMILL, float(self.ramp.speed(phase)))


class GaitPlayback:
    """Samples the current gait of one model at wall times [s] (any monotonic clock)."""

    def __init__(self, model):
        self.model = model
        self._forward = list(model.coordinate_names).index(gait_structure(model).forward_coordinate)
        self._rest = rest_configuration(model)
        self._loop: _Loop | None = None
        self._origin = 0.0        # clock time at which the current loop's phase is 0
        self._next: _Segment | None = None   # a transition waiting for the loop's next stride start
        self._belt_x = {side: 0.0 for side in FEET.values()}
        self._last: float | None = None
        self._lock = threading.Lock()

    @property
    def surface(self) -> Surface | None:
        """Treadmill surface of the gait playing (None: rest pose)."""
        with self._lock:
            return self._loop.surface if self._loop else None

    @property
    def speed(self) -> float | None:
        """Belt speed [m/s] of the gait playing (split belts: the left's; None: rest pose)."""
        surface = self.surface
        return None if surface is None else surface.speed

    @property
    def playing(self) -> str:
        """What plays: 'transition <from> -> <to> m/s' (also while it waits for the stride
        start), 'gait <belts label>', or '' (the rest pose)."""
        with self._lock:
            segment = self._next or (self._loop if isinstance(self._loop, _Segment) else None)
            if segment is not None:
                return f"{TRANSITION_PREFIX}{segment.ramp.speeds}"
            return f"{GAIT_PREFIX}{self._loop.surface.belts_label}" if self._loop else ""

    @property
    def in_transition(self) -> bool:
        """A transition waits for its stride start or plays."""
        with self._lock:
            return self._next is not None or isinstance(self._loop, _Segment)

    def swap(self, plan: GaitPlan, now: float) -> None:
        """Play `plan` from clock time now [s], at the cycle fraction the old gait had reached
        (a transition waiting or playing is dropped)."""
        loop = _Loop(self.model, self._forward, plan)
        with self._lock:
            self._advance(now)
            fraction = 0.0
            if self._loop is not None:
                fraction = ((now - self._origin) % self._loop.period) / self._loop.period
            self._loop, self._origin, self._next = loop, now - fraction * loop.period, None

    def transition(self, transition, end: GaitPlan, now: float) -> float:
        """Play a transition (problems.gait_transition.TransitionResult) from the playing gait
        at its next stride start after clock time now [s], then `end` (the gait it ends on);
        returns the clock time it starts at. The playing gait must be the transition's start
        (a gait at another speed: InputError)."""
        with self._lock:
            self._advance(now)
            if self._loop is None or isinstance(self._loop, _Segment) or \
                    abs(self._loop.surface.speed - transition.ramp.start) > 5e-4 or self._loop.surface.split:
                raise InputError(f"a transition from {transition.ramp.start:g} m/s needs that gait playing")
            end_loop = _Loop(self.model, self._forward, end)
            odd = transition.measures["steps"] % 2 == 1
            self._next = _Segment(self.model, self._forward, transition, end_loop,
                                  0.5 * end_loop.period if odd else 0.0)
            cycles = np.ceil((now - self._origin) / self._loop.period)
            return self._origin + cycles * self._loop.period

    def _advance(self, now: float) -> None:
        """Move the belts to clock time now, and the loops on: a waiting transition starts at
        the stride start it waits for, a finished one hands over to its end loop (caller holds
        the lock)."""
        while self._loop is not None:
            boundary = None
            if self._next is not None:
                since = max(now if self._last is None else self._last, self._origin) - self._origin
                boundary = self._origin + np.ceil(since / self._loop.period) * self._loop.period
            elif isinstance(self._loop, _Segment):
                boundary = self._origin + self._loop.period
            if boundary is None or boundary > now:
                break
            self._move_belts(boundary)
            if self._next is not None:
                self._loop, self._origin, self._next = self._next, boundary, None
            else:
                segment = self._loop
                self._loop, self._origin = segment.end, boundary - segment.end_phase
        self._move_belts(now)

    def _move_belts(self, now: float) -> None:
        """Move the belts to clock time now at the played gait's belt speeds (caller holds the lock)."""
        if self._last is not None and self._loop is not None and now > self._last:
            mid = 0.5 * (self._last + now) - self._origin   # midpoint rule over the step
            surface = self._loop.surface_at(mid if isinstance(self._loop, _Segment) else 0.0)
            for side in self._belt_x:
                self._belt_x[side] -= surface.side_speed(side) * (now - self._last)
        self._last = now if self._last is None else max(self._last, now)

    def sample(self, now: float) -> PlaybackSample:
        """The state of the playback at clock time now [s]."""
        with self._lock:
            self._advance(now)
            loop = self._loop
            if loop is None:
                zero = np.zeros(3)
                return PlaybackSample(self._rest.copy(), np.zeros_like(self._rest),
                                      {foot: (zero, zero) for foot in FEET}, dict(self._belt_x), 0.0, None,
                                      {foot: zero for foot in FEET})
            phase = now - self._origin
            if not isinstance(loop, _Segment):
                phase %= loop.period
            q, qd, wrench, cop = loop.lerp(phase)
            return PlaybackSample(q, qd, wrench, dict(self._belt_x), phase, loop.surface_at(phase), cop)
