"""Muscle-tendon path lengths from PathPoint, ConditionalPathPoint and MovingPathPoint.

OpenSim's length is the sum of the straight segments between consecutive *active* points.
A ConditionalPathPoint switches on and off with its coordinate, which puts a jump J (and a
kink) in the length at each end of its range: gradient-based solvers need it smooth.  Here
each conditional point i gets a smooth activity weight

    w_i(q) = s((q - lo_i) / W_lo) * s((hi_i - q) / W_hi),   s(x) = (1 + tanh(x)) / 2,

fixed and moving points have w = 1, and the length is the expectation of OpenSim's length
when every conditional point is independently active with probability w_i:

    L(q) = sum_{i<j} w_i w_j prod_{i<k<j} (1 - w_k) |P_j - P_i|.

It equals OpenSim's length whenever every w is 0 or 1, so it differs only near a switch.
A ramp of width W over a jump J costs a length error up to J/2 and a moment-arm error up
to about J/(2W) at the switch, and its tails reach a few W from it.  Each switch's width
is therefore chosen from its own jump J (measured at the model's default pose):
W = max(|J| / (2 MOMENT_ARM_ERROR), WIDTH_MIN) when that is at most WIDTH_MAX (small jumps:
the gentlest ramp that keeps the moment-arm error near MOMENT_ARM_ERROR); otherwise the
target cannot be met and W = WIDTH_MIN confines the error to the switch's immediate
neighbourhood.  An end of the range at or beyond the end of its coordinate's range is left
out: inside the coordinate's range it never switches, and outside it (where OpenSim also
freezes moving points) the point stays as it was.  Beyond FAR_WIDTHS = 8 widths from every switch the length error is below
1.2e-7 |J| and the moment-arm error below 5e-7 |J| / W (1 - s(x) < exp(-2x)).
Moving points follow their SimmSpline (times the MultiplierFunction scale) exactly, with
the coordinate clamped to its range as in OpenSim (outside the range OpenSim's own moment
arms and speeds use the unclamped spline slope, inconsistent with its clamped length; ours
stay the derivatives of the length).
Moment arms are -dL/dq and lengthening speeds dL/dq qd, both from the same expression.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from treadgait_ros.models.multibody import Multibody
from treadgait_ros.models.spec import PathPointSpec
from treadgait_ros.models.splines import function_expr

MOMENT_ARM_ERROR = 5e-4  # [m] target moment-arm error of a ramp at its switch
WIDTH_MIN = 0.005  # [rad or m] narrowest ramp
WIDTH_MAX = 0.4  # [rad or m] widest ramp
FAR_WIDTHS = 8.0  # "away from a switch": farther than this many ramp widths


def _step(x):
    return 0.5 * (1.0 + ca.tanh(x))


def point_weight(mb: Multibody, point: PathPointSpec, widths):
    """Activity in [0, 1] of a path point (1 for fixed and moving points).

    widths (W_lo, W_hi) [rad or m]: ramps at the ends of a conditional point's range, a
    None entry leaving that end out (it lies outside the coordinate's range); widths None:
    OpenSim's hard switch (active inside the closed range)."""
    if point.kind != "conditional":
        return 1
    q = mb.q[mb.coordinate_index(point.coordinate)]
    lo, hi = point.active_range
    if widths is None:
        return ca.logic_and(q >= lo, q <= hi)
    weight = 1
    if widths[0] is not None:
        weight = weight * _step((q - lo) / widths[0])
    if widths[1] is not None:
        weight = weight * _step((hi - q) / widths[1])
    return weight


def _clamped(mb: Multibody, coordinate: str):
    """The coordinate clamped to its .osim range, as MovingPathPoint::getLocation does."""
    lo, hi = next(c.range for c in mb.spec.coordinates if c.name == coordinate)
    return ca.fmin(ca.fmax(mb.q[mb.coordinate_index(coordinate)], lo), hi)


def point_position(mb: Multibody, point: PathPointSpec) -> ca.SX:
    """Ground position [m] of a path point (SX in q); a moving point's functions see its
    coordinates clamped to their ranges (OpenSim does so: outside the range the point
    stops, and the length has a kink at the range's end)."""
    if point.kind == "moving":
        local = ca.vertcat(*[function_expr(fn, _clamped(mb, coord)) for fn, coord in point.moving])
        return mb.point_expr(point.frame, local)
    return mb.point_expr(point.frame, point.location)


def path_length_expr(mb: Multibody, path: tuple[PathPointSpec, ...], widths=None) -> ca.SX:
    """Muscle-tendon length [m] of one path (SX in q): smoothed with `widths` (one
    (W_lo, W_hi) per path point, see switch_widths), or OpenSim's exact non-smooth length
    with widths None."""
    positions = [point_position(mb, p) for p in path]
    weights = [point_weight(mb, p, None if widths is None else widths[k])
               for k, p in enumerate(path)]
    length = ca.SX(0)
    for i in range(len(path)):
        between = 1
        for j in range(i + 1, len(path)):
            length += weights[i] * weights[j] * between * ca.norm_2(positions[j] - positions[i])
            if path[j].kind != "conditional":
                break  # an always-active point ends every segment starting at i
            between = between * (1 - weights[j])
    return length


def switch_jumps(mb: Multibody, path: tuple[PathPointSpec, ...], q_ref) -> list:
    """Jump [m] of OpenSim's length at each end of each conditional point's range, at pose
    q_ref (other coordinates): one (J_lo, J_hi) per point, None for other points."""
    exact = ca.Function("exact_length", [mb.q], [path_length_expr(mb, path)])
    jumps = []
    for p in path:
        if p.kind != "conditional":
            jumps.append(None)
            continue
        k = mb.coordinate_index(p.coordinate)
        pair = []
        for bound in p.active_range:
            q = np.array(q_ref, float)
            step = 1e-9 * max(1.0, abs(bound))
            q[k] = bound + step
            above = float(exact(q))
            q[k] = bound - step
            pair.append(above - float(exact(q)))
        jumps.append(tuple(pair))
    return jumps


def switch_widths(mb: Multibody, path: tuple[PathPointSpec, ...], q_ref) -> list:
    """Ramp widths (W_lo, W_hi) [rad or m] of each conditional path point from its jumps at
    q_ref; None for an end at or beyond its coordinate's range (never reached inside it)
    and for points that are not conditional."""
    def width(jump: float) -> float:
        gentle = abs(jump) / (2 * MOMENT_ARM_ERROR)
        return float(max(gentle, WIDTH_MIN)) if gentle <= WIDTH_MAX else WIDTH_MIN

    ranges = {c.name: c.range for c in mb.spec.coordinates}
    widths = []
    for p, pair in zip(path, switch_jumps(mb, path, q_ref)):
        if pair is None:
            widths.append(None)
            continue
        lo, hi = ranges[p.coordinate]
        inside = (p.active_range[0] > lo, p.active_range[1] < hi)
        widths.append(tuple(width(j) if keep else None for j, keep in zip(pair, inside)))
    return widths
