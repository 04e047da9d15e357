"""Which protocol stage asks the planner for a transition (planning.stage_ramp): a running stage
that ramps tied level belts away from the playing gait's speed; a first status only while its
stage still ramps; nothing for split, graded or refused stages."""
from types import SimpleNamespace

import pytest

from treadgait_ros.errors import InputError
from treadgait_ros.planning.stage_ramp import stage_ramp
from treadgait_ros.problems.gait_transition import SpeedRamp
from treadgait_ros.problems.surface import Surface, SurfaceKind

PLAYING = Surface(SurfaceKind.TREADMILL, 1.0)


def status(**changes):
    """A ProtocolStatus's fields: a stage ramping to 1.2 m/s over 2 s, 0.5 s into it."""
    fields = dict(ramp=2.0, stage_elapsed=0.5, target_speed=1.2, target_right_speed=1.2, target_incline=0.0)
    return SimpleNamespace(**{**fields, **changes})


def check(v):
    if v > 2.0:
        raise InputError(f"belt speed {v} outside [0.5, 2]")
    return v


def ask(msg, running=True, first=False, playing=PLAYING, in_transition=False):
    return stage_ramp(msg, running, first, playing, in_transition, check)


def test_a_running_ramp_stage_asks_for_the_transition_from_the_playing_gait():
    assert ask(status()) == SpeedRamp(1.0, 1.2, 2.0)
    # heard of late, it still counts after its ramp when an earlier stage was heard
    assert ask(status(stage_elapsed=30.0)) == SpeedRamp(1.0, 1.2, 2.0)


def test_a_first_status_counts_only_while_its_stage_ramps():
    assert ask(status(stage_elapsed=1.9), first=True) == SpeedRamp(1.0, 1.2, 2.0)
    assert ask(status(stage_elapsed=2.0), first=True) is None
    assert ask(status(stage_elapsed=25.0), first=True) is None


@pytest.mark.parametrize("msg, kwargs", [
    (status(), {"running": False}),
    (status(ramp=0.0), {}),
    (status(), {"playing": None}),
    (status(), {"in_transition": True}),
    (status(), {"playing": Surface(SurfaceKind.TREADMILL, 1.0, 1.2)}),       # split belts playing
    (status(), {"playing": Surface(SurfaceKind.TREADMILL, 1.0, grade_deg=5.0)}),
    (status(target_right_speed=1.4), {}),                                     # the stage splits the belts
    (status(target_incline=3.0), {}),
    (status(target_speed=1.0003, target_right_speed=1.0003), {}),             # the playing speed already
    (status(target_speed=2.5, target_right_speed=2.5), {}),                   # refused: logged on its topic
])
def test_stages_that_ask_for_no_transition(msg, kwargs):
    assert ask(msg, **kwargs) is None
