"""Belt-speed schedules: validation names stage and field; belt_speed(t) follows the ramps; the clock."""
from pathlib import Path

import pytest

from treadgait_ros.errors import InputError
from treadgait_ros.protocols.clock import ProtocolClock, State
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.protocols.schedule import load_schedule, schedule_from_dict

SCHEDULES = Path(__file__).resolve().parents[1] / "config" / "schedules"


def test_example_schedules_load_and_follow_their_stages():
    demo = load_schedule(SCHEDULES / "speeds_0.7_1.2_1.8.yaml")
    assert [s.speed for s in demo.stages] == [0.7, 1.2, 1.8]
    assert demo.total_duration == pytest.approx(410.0)
    assert demo.belt_speed(0.0) == pytest.approx(0.7)
    assert demo.belt_speed(21.0) == pytest.approx(0.95)   # halfway through the 2 s ramp 0.7 -> 1.2
    assert demo.belt_speed(409.0) == pytest.approx(1.8)
    assert demo.belt_speed(1e9) == pytest.approx(1.8)     # holds past the end
    intervals = load_schedule(SCHEDULES / "intervals_ramped.yaml")
    assert intervals.repeats == 3 and intervals.total_duration == pytest.approx(75.0)
    assert intervals.belt_speed(2.5) == pytest.approx(0.5)    # first ramp from 0 to 1.0 over 5 s
    # second pass: stage 0 ramps from the previous pass's 1.6 down to 1.0
    assert intervals.belt_speed(25.0 + 2.5) == pytest.approx(1.3)
    where = intervals.position(25.0 + 16.0)
    assert (where.repeat_index, where.stage_index, where.stage_elapsed) == (1, 1, pytest.approx(1.0))
    assert intervals.position(75.0).finished and not intervals.position(74.9).finished


def test_belt_speed_is_piecewise_linear_and_continuous():
    schedule = schedule_from_dict(
        {"start_speed": 0.2, "stages": [{"speed": 1.0, "duration": 4, "ramp": 4}, {"speed": 0.6, "duration": 2, "ramp": 1}]}
    )
    samples = [schedule.belt_speed(0.01 * k) for k in range(601)]
    assert max(abs(b - a) for a, b in zip(samples, samples[1:])) <= 0.4 * 0.01 + 1e-12
    assert schedule.belt_speed(2.0) == pytest.approx(0.6)
    assert schedule.belt_speed(4.5) == pytest.approx(0.8)


@pytest.mark.parametrize(
    ("stages", "expected"),
    [
        ([{"speed": 1.0, "duration": 5}, {"speed": float("nan"), "duration": 5}], r"stage 1: field 'speed'"),
        ([{"speed": -1.0, "duration": 5}], r"stage 0: field 'speed' must be finite and >= 0"),
        ([{"speed": 1.0, "duration": 0}], r"stage 0: field 'duration' must be finite and > 0"),
        ([{"speed": 1.0, "duration": 5}, {"speed": 1.0, "duration": 2, "ramp": 3}], r"stage 1: field 'ramp' = 3.0 s is longer"),
        ([{"speed": 1.0, "duration": 5}, {"speed": "fast", "duration": 5}], r"stage 1: field 'speed' must be a number, got 'fast'"),
        ([{"speed": 1.0}], r"stage 0: missing field 'duration'"),
        ([{"speed": 1.0, "duration": 5, "rampe": 1}], r"stage 0: unknown field 'rampe'"),
        ([{"speed": 1.0, "duration": 5}, [1.0, 5]], r"stage 1: must be a mapping"),
        ([{"speed": 100.0, "duration": 5}], r"stage 0: field 'speed' = 100.0 m/s is outside the admissible range"),
        ([{"speed": 1.0, "duration": 5, "right_speed": 3.0}], r"stage 0: field 'right_speed' = 3.0 m/s is outside"),
        ([{"speed": 1.0, "duration": 5, "right_speed": -0.5}], r"stage 0: field 'right_speed' must be finite and >= 0"),
        ([{"speed": 1.0, "duration": 5, "incline": 40}], r"stage 0: field 'incline' = 40.0 deg is outside"),
        ([{"speed": 1.0, "duration": 5, "incline": "steep"}], r"stage 0: field 'incline' must be a finite number"),
    ],
)
def test_bad_stages_name_stage_and_field(stages, expected):
    settings = load_gait_settings()
    with pytest.raises(InputError, match=expected):
        schedule_from_dict({"stages": stages}, check_speed=settings.check_speed, check_grade=settings.check_grade)


def test_split_belt_schedule_ramps_each_belt_and_the_grade():
    """The bundled classic (tied, split 2:1, tied) and a graded stage: each belt and the grade
    ramp from the previous stage's values."""
    settings = load_gait_settings()
    classic = load_schedule(SCHEDULES / "split_belt_adaptation.yaml", settings.check_speed, settings.check_grade)
    assert classic.split and not classic.inclined
    assert [s.targets() for s in classic.stages] == [(0.5, 0.5, 0.0), (0.5, 1.0, 0.0), (0.5, 0.5, 0.0)]
    assert classic.command(120.5) == pytest.approx((0.5, 0.75, 0.0))   # halfway through the 1 s split ramp
    assert classic.command(400.0) == pytest.approx((0.5, 1.0, 0.0))
    assert classic.command(720.5) == pytest.approx((0.5, 0.75, 0.0))   # back to tied
    hill = schedule_from_dict({"start_speed": 1.0, "stages": [{"speed": 1.0, "duration": 10, "ramp": 4, "incline": 8}]})
    assert hill.inclined and not hill.split and hill.command(2.0) == pytest.approx((1.0, 1.0, 4.0))


@pytest.mark.parametrize(
    ("document", "expected"),
    [
        ({"stages": []}, r"field 'stages' must be a non-empty list"),
        ({"stages": [{"speed": 1, "duration": 1}], "repeats": 0}, r"field 'repeats' must be an integer >= 1, got 0"),
        ({"stages": [{"speed": 1, "duration": 1}], "repeat": 2}, r"unknown field 'repeat'"),
        ([1, 2], r"must be a mapping"),
    ],
)
def test_bad_schedule_fields(document, expected):
    with pytest.raises(InputError, match=expected):
        schedule_from_dict(document)


def test_unreadable_or_invalid_files(tmp_path):
    with pytest.raises(InputError, match=r"missing.yaml': cannot be read"):
        load_schedule(tmp_path / "missing.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("stages: [ {speed: 1.0, duration: \n")
    with pytest.raises(InputError, match=r"broken.yaml': not valid YAML"):
        load_schedule(broken)


def test_clock_runs_pauses_resumes_stops_and_finishes():
    schedule = schedule_from_dict({"stages": [{"speed": 1.0, "duration": 10.0}]})
    clock = ProtocolClock(schedule)
    assert clock.state is State.IDLE and clock.elapsed(100.0) == 0.0
    clock.start(100.0)
    assert clock.elapsed(103.0) == pytest.approx(3.0)
    clock.pause(103.0)
    assert clock.state is State.PAUSED and clock.elapsed(200.0) == pytest.approx(3.0)
    with pytest.raises(InputError, match="cannot pause: protocol is PAUSED"):
        clock.pause(200.0)
    clock.resume(200.0)
    assert clock.elapsed(205.0) == pytest.approx(8.0)
    assert clock.elapsed(250.0) == pytest.approx(10.0) and clock.state is State.FINISHED
    with pytest.raises(InputError, match="cannot stop: protocol is FINISHED"):
        clock.stop(251.0)
    clock.start(300.0)
    clock.stop(301.5)
    assert clock.state is State.STOPPED and clock.elapsed(400.0) == pytest.approx(1.5)
    with pytest.raises(InputError, match="cannot resume: protocol is STOPPED"):
        clock.resume(400.0)


def test_start_speed_outside_the_limits_is_refused_unless_at_rest():
    check = load_gait_settings().check_speed
    stages = [{"speed": 1.0, "duration": 5}]
    assert schedule_from_dict({"stages": stages, "start_speed": 0.0}, check_speed=check).start_speed == 0.0
    with pytest.raises(InputError, match=r"field 'start_speed' = 2.4 m/s is outside the admissible range"):
        schedule_from_dict({"stages": stages, "start_speed": 2.4}, check_speed=check)
