"""The state of a running protocol: start / pause / resume / stop over protocol time [s].

Protocol time advances only while running; callers feed it wall-clock seconds from a monotonic
clock, so the class is pure and testable without ROS.
"""
from __future__ import annotations

from enum import IntEnum

from treadgait_ros.errors import InputError
from treadgait_ros.protocols.schedule import Schedule


class State(IntEnum):
    """Protocol states; the values equal treadgait_msgs/ProtocolStatus STATE_* constants."""

    IDLE = 0
    RUNNING = 1
    PAUSED = 2
    FINISHED = 3
    STOPPED = 4


class ProtocolClock:
    """Protocol time and state of one schedule; every method takes the monotonic time `now` [s]."""

    def __init__(self, schedule: Schedule):
        self.schedule = schedule
        self.state = State.IDLE
        self._elapsed = 0.0          # s of protocol time accumulated before the last resume
        self._since: float | None = None  # monotonic time of the last start/resume while running

    def elapsed(self, now: float) -> float:
        """Protocol time [s] at monotonic time now; the state becomes FINISHED once t passes the end."""
        t = self._elapsed + (now - self._since if self._since is not None else 0.0)
        if t >= self.schedule.total_duration and self.state is State.RUNNING:
            self._elapsed, self._since, self.state = self.schedule.total_duration, None, State.FINISHED
        return min(t, self.schedule.total_duration)

    def _require(self, now: float, action: str, *allowed: State) -> None:
        """InputError naming the action and the current state unless the state is one of allowed."""
        self.elapsed(now)
        if self.state not in allowed:
            raise InputError(f"cannot {action}: protocol is {self.state.name}")

    def start(self, now: float) -> str:
        """Start from the beginning (from IDLE, FINISHED or STOPPED); returns what happened."""
        self._require(now, "start", State.IDLE, State.FINISHED, State.STOPPED)
        self._elapsed, self._since, self.state = 0.0, now, State.RUNNING
        return "started"

    def pause(self, now: float) -> str:
        """Freeze protocol time; the belt holds its speed."""
        self._require(now, "pause", State.RUNNING)
        self._elapsed, self._since, self.state = self.elapsed(now), None, State.PAUSED
        return f"paused at t = {self._elapsed:.3f} s"

    def resume(self, now: float) -> str:
        """Continue a paused protocol."""
        self._require(now, "resume", State.PAUSED)
        self._since, self.state = now, State.RUNNING
        return f"resumed at t = {self._elapsed:.3f} s"

    def stop(self, now: float) -> str:
        """End a running or paused protocol before its end."""
        self._require(now, "stop", State.RUNNING, State.PAUSED)
        self._elapsed, self._since, self.state = self.elapsed(now), None, State.STOPPED
        return f"stopped at t = {self._elapsed:.3f} s"
