"""The joint-angle jumps of a played motion (metrics.playback_jumps), on synthetic playback: a
smooth speed change is no jump, however much faster the new gait moves; a hand-over to the
wrong angle or to the wrong angular velocity is one; a swap is kept apart from steady walking,
a late tick is left out."""
import numpy as np

from treadgait_ros.metrics.playback_jumps import playback_jumps

RATE, REPORTS = 50.0, 2.0   # Hz of joint_states and of the planner's diagnostics


def played(jump_at=None, jump=0.0, swap_at=None, kink=0.0, ramp=(4.0, 8.0), jitter=0.0):
    """(t, angles, reports): 12 s at RATE of a hip swinging at 1 Hz, then through a transition
    to 1.5 Hz over `ramp` (s; continuous phase), then the 1.5 Hz gait; a jump of `jump` rad and
    a change of angular velocity of `kink` rad/s at `jump_at` s, optionally a swap to another
    gait label at `swap_at` s; sample times off by up to `jitter` s (the angles at those times)."""
    t = np.arange(0.0, 12.0, 1.0 / RATE) + np.random.default_rng(0).uniform(-jitter, jitter, int(12.0 * RATE))
    frequency = np.interp(t, list(ramp), [1.0, 1.5])
    phase = 2 * np.pi * np.concatenate([[0.0], np.cumsum(0.5 * (frequency[1:] + frequency[:-1]) * np.diff(t))])
    q = 0.4 * np.sin(phase)
    if jump_at is not None:
        q = q + (jump + kink * (t - jump_at)) * (t >= jump_at)
    reports = []
    for r in np.arange(0.0, 12.0, 1.0 / REPORTS):
        text = "gait 0.700 m/s" if r < 4.0 else "transition 0.700 -> 1.200 m/s" if r < 8.0 else "gait 1.200 m/s"
        if swap_at is not None and r >= swap_at:
            text = "gait 1.300 m/s"
        reports.append((float(r), text))
    return t, q[:, None], reports


def test_a_smooth_transition_is_no_jump():
    jumps = playback_jumps(*played())
    (x,) = jumps.transitions
    assert x.label == "0.700 -> 1.200 m/s" and x.smooth
    assert x.start_s == 3.5 and x.end_s == 8.0     # a report period beyond its first and last report
    # the 1.5 Hz gait's angular acceleration is 0.4 (2 pi 1.5)^2 rad/s^2 at most: a jump of that
    # times (1 / 50 s)^2, 0.0142 rad, where its steps reach 0.4 * 2 pi * 1.5 / 50 = 0.075 rad
    assert 0.013 < jumps.steady_largest_jump_rad <= 0.4 * (2 * np.pi * 1.5 / RATE) ** 2 + 1e-12
    assert x.largest_jump_rad <= 1.01 * jumps.steady_largest_jump_rad
    assert x.jumps > 150 and x.steady_jumps > 300
    assert np.isnan(jumps.swap_largest_jump_rad)


def test_a_quick_transition_is_no_jump_and_jittered_ticks_are_none():
    """A transition that reaches the new gait's speed within 0.5 s moves faster than the old gait
    and takes larger steps than it: no jump. Ticks 4 ms off their 20 ms period (the angles at the
    times they came) are none either."""
    jumps = playback_jumps(*played(ramp=(4.0, 4.5), jitter=0.004))
    (x,) = jumps.transitions
    assert x.smooth and jumps.steady_largest_jump_rad < 0.02


def test_a_jump_at_a_hand_over_is_found():
    """A hand-over 0.05 rad off (smaller than a step of either gait) or 2 rad/s off in angular
    velocity (0.04 rad a tick)."""
    for jump, kink in ((0.05, 0.0), (0.0, 2.0)):
        jumps = playback_jumps(*played(jump_at=4.1, jump=jump, kink=kink))
        (x,) = jumps.transitions
        assert not x.smooth and x.largest_jump_rad > 0.035 > 2 * jumps.steady_largest_jump_rad


def test_a_swap_is_kept_apart_from_steady_walking():
    jumps = playback_jumps(*played(jump_at=10.23, jump=0.3, swap_at=10.5))
    assert jumps.swap_largest_jump_rad > 0.25
    assert jumps.steady_largest_jump_rad < 0.02
    assert jumps.transitions[0].smooth


def test_a_late_tick_is_left_out():
    t, q, reports = played()
    late = np.delete(np.arange(t.size), [300, 301, 302])   # 60 ms without a sample, in steady walking
    jumps = playback_jumps(t[late], q[late], reports)
    assert jumps.steady_largest_jump_rad < 0.02


def test_a_late_report_does_not_split_a_transition():
    t, q, reports = played()
    late = [r for r in reports if not 5.0 < r[0] < 6.5]   # the status timer stalled for 2 s
    jumps = playback_jumps(t, q, late)
    (x,) = jumps.transitions
    assert x.start_s == 3.5 and x.end_s == 8.0
