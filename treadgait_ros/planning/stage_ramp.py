"""Which protocol stage asks the planner for a speed transition (pure Python, no ROS).

A ProtocolStatus (msg_defs/msg/ProtocolStatus.msg) names its stage; a stage that ramps the
tied, level belts away from the speed of the gait playing is a transition from that gait to
the stage's (problems/gait_transition.SpeedRamp). The planner asks once per stage, on its first
status. A status that is the first the planner hears of any stage counts only while that stage
is still ramping (its stage_elapsed under its ramp): a planner that joins a protocol late, or
hears of it late (slow discovery), does not start a transition for a ramp that is over.
"""
from __future__ import annotations

from treadgait_ros.errors import InputError
from treadgait_ros.problems.gait_transition import SpeedRamp

SAME_SPEED = 5e-4   # m/s: a stage this close to the playing gait's speed asks for no transition


def stage_ramp(status, running: bool, first: bool, playing, in_transition: bool, check_speed) -> SpeedRamp | None:
    """The SpeedRamp a new stage asks for, or None.

    status: a ProtocolStatus (or anything with its ramp [s], stage_elapsed [s], target_speed and
    target_right_speed [m/s], target_incline [deg]); running: its state is RUNNING; first: no
    status was heard before; playing: the Surface of the gait playing (None: none);
    in_transition: a transition plays now; check_speed(v) -> v, raising InputError for a speed
    the planner refuses (that command is refused and logged on its own topic: None here)."""
    if not running or status.ramp <= 0 or playing is None or in_transition:
        return None
    if first and status.stage_elapsed >= status.ramp:
        return None
    if playing.split or playing.grade_deg or status.target_right_speed != status.target_speed \
            or status.target_incline or abs(status.target_speed - playing.speed) < SAME_SPEED:
        return None
    try:
        return SpeedRamp(playing.speed, check_speed(status.target_speed), float(status.ramp))
    except InputError:
        return None
