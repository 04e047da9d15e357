"""The joint-angle steps of a played motion (metrics.playback_steps), on synthetic playback: a
smooth speed change is no jump, a hand-over to the wrong phase is one, a swap is kept apart
from steady walking, a late tick is left out."""
import numpy as np

from treadgait_ros.metrics.playback_steps import playback_steps

RATE, REPORTS = 50.0, 2.0   # Hz of joint_states and of the planner's diagnostics


def played(jump_at=None, jump=0.0, swap_at=None):
    """(t, angles, reports): 12 s at RATE of a hip swinging at 1 Hz, then (from 4 s) through a
    transition to 1.5 Hz over 4 s (continuous phase), then the 1.5 Hz gait; a jump of `jump`
    rad at `jump_at` s, and optionally a swap to another gait label at `swap_at` s."""
    t = np.arange(0.0, 12.0, 1.0 / RATE)
    frequency = np.interp(t, [4.0, 8.0], [1.0, 1.5])
    phase = 2 * np.pi * np.concatenate([[0.0], np.cumsum(frequency[:-1]) / RATE])
    q = 0.4 * np.sin(phase)
    if jump_at is not None:
        q = q + jump * (t >= jump_at)
    reports = []
    for r in np.arange(0.0, 12.0, 1.0 / REPORTS):
        text = "gait 0.700 m/s" if r < 4.0 else "transition 0.700 -> 1.200 m/s" if r < 8.0 else "gait 1.200 m/s"
        if swap_at is not None and r >= swap_at:
            text = "gait 1.300 m/s"
        reports.append((float(r), text))
    return t, q[:, None], reports


def test_a_smooth_transition_is_no_jump():
    steps = playback_steps(*played())
    (x,) = steps.transitions
    assert x.label == "0.700 -> 1.200 m/s" and x.smooth
    assert x.start_s == 3.5 and x.end_s == 8.0     # a report period beyond its first and last report
    # the 1.5 Hz gait moves 0.4 * 2 pi * 1.5 / 50 rad a sample at most
    assert 0.07 < steps.steady_largest_step_rad <= 0.4 * 2 * np.pi * 1.5 / RATE + 1e-12
    assert x.largest_step_rad <= steps.steady_largest_step_rad
    assert x.pairs > 150 and x.steady_pairs > 300
    assert np.isnan(steps.swap_largest_step_rad)


def test_a_jump_at_a_hand_over_is_found():
    steps = playback_steps(*played(jump_at=4.1, jump=0.2))
    (x,) = steps.transitions
    assert not x.smooth and x.largest_step_rad > 0.2


def test_a_swap_is_kept_apart_from_steady_walking():
    steps = playback_steps(*played(jump_at=10.23, jump=0.3, swap_at=10.5))
    assert steps.swap_largest_step_rad > 0.25
    assert steps.steady_largest_step_rad < 0.1
    assert steps.transitions[0].smooth


def test_a_late_tick_is_left_out():
    t, q, reports = played()
    late = np.delete(np.arange(t.size), [300, 301, 302])   # 60 ms without a sample, in steady walking
    steps = playback_steps(t[late], q[late], reports)
    assert steps.steady_largest_step_rad < 0.08


def test_a_late_report_does_not_split_a_transition():
    t, q, reports = played()
    late = [r for r in reports if not 5.0 < r[0] < 6.5]   # the status timer stalled for 2 s
    steps = playback_steps(t, q, late)
    (x,) = steps.transitions
    assert x.start_s == 3.5 and x.end_s == 8.0
