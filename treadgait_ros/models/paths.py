"""Muscle-tendon path lengths and moment arms from PathPoint, ConditionalPathPoint and
MovingPathPoint.

OpenSim's length is the sum of the straight segments between consecutive *active* points.
A ConditionalPathPoint switches on and off with its coordinate, which puts a jump J (and a
kink) in the length at each end of its range: gradient-based solvers need it smooth.  Here
each conditional point i gets a smooth activity weight

    w_i(q) = s((q - lo_i) / W) * s((hi_i - q) / W),   s(x) = (1 + tanh(x)) / 2,

fixed and moving points have w = 1, and the length is the expectation of OpenSim's length
when every conditional point is independently active with probability w_i:

    L(q, w) = sum_{i<j} w_i w_j prod_{i<k<j} (1 - w_k) |P_j - P_i|.

Moment arms are what OpenSim computes, the geometric ones of the active path, blended the
same way: r = -dL/dq at frozen weights w = w(q), and lengthening speeds are -r qd; muscles act
on the joints through these r, as in OpenSim.  The derivative of the weights is left out: it
would add J / (2 W) to the moment arm at a switch (3.7 mm for the gastrocnemius's 0.37 mm
jump at W = 0.05), so the ramp width W = SWITCH_WIDTH is free of the moment-arm error.  The
length error is up to J/2 at a switch (inherent to any continuous length, since OpenSim's
jumps), the moment-arm error up to half the jump of OpenSim's moment arm (0.42 mm for the
iliopsoas); both are confined to a few W of each switch, and the functions stay smooth.  W
trades how often the errors are met (in 200 random gait states muscle forces are within 0.7 %
at W = 0.05, 1.1 % at 0.1) against the curvature the solver sees.  All equal OpenSim's
whenever every w is 0 or 1.  An end of the range at or beyond the end of its coordinate's
range is left out: inside the coordinate's range it never switches, and outside it (where
OpenSim also freezes moving points) the point stays as it was.  Beyond FAR_WIDTHS = 8
widths from every switch the errors are below 1.2e-7 of the jumps (1 - s(x) < exp(-2x)).
Moving points follow their SimmSpline (times the MultiplierFunction scale) exactly, with
the coordinate clamped to its range as in OpenSim (outside the range OpenSim's own moment
arms and speeds use the unclamped spline slope, inconsistent with its clamped length; ours
stay the derivatives of the length).
"""
from __future__ import annotations

import casadi as ca

from treadgait_ros.models.multibody import Multibody
from treadgait_ros.models.spec import PathPointSpec
from treadgait_ros.models.splines import function_expr

SWITCH_WIDTH = 0.05  # [rad or m] default width W of every conditional point's ramp (config/gait.yaml sets it)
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


def _expected_length(path: tuple[PathPointSpec, ...], positions, weights) -> ca.SX:
    """L(q, w) of the module docstring from point positions and activity weights."""
    length = ca.SX(0)
    for i in range(len(path)):
        between = 1
        for j in range(i + 1, len(path)):
            length += weights[i] * weights[j] * between * ca.norm_2(positions[j] - positions[i])
            if path[j].kind != "conditional":
                break  # an always-active point ends every segment starting at i
            between = between * (1 - weights[j])
    return length


def exact_path_length_expr(mb: Multibody, path: tuple[PathPointSpec, ...]) -> ca.SX:
    """OpenSim's non-smooth muscle-tendon length [m] of one path (SX in q): hard switches."""
    positions = [point_position(mb, p) for p in path]
    return _expected_length(path, positions, [point_weight(mb, p, None) for p in path])


def smoothed_path_expr(mb: Multibody, path: tuple[PathPointSpec, ...], widths) -> tuple:
    """(length [m], moment arms [m or 1] about every coordinate (1, nq)) of one path, SX in q,
    from one expression: L(q, w) and -dL/dq at frozen activity weights (module docstring),
    both evaluated at w = w(q) for the ramp `widths` (see switch_widths)."""
    positions = [point_position(mb, p) for p in path]
    frozen = ca.SX.sym("w", len(path))
    length = _expected_length(path, positions, [frozen[k] for k in range(len(path))])
    weights = ca.vertcat(*[point_weight(mb, p, widths[k]) for k, p in enumerate(path)])
    out = ca.substitute([length, -ca.jacobian(length, mb.q)], [frozen], [weights])
    return out[0], out[1]


def switch_widths(mb: Multibody, path: tuple[PathPointSpec, ...], width: float = SWITCH_WIDTH) -> list:
    """Ramp widths (W_lo, W_hi) [rad or m] of each conditional path point: `width`, or
    None for an end at or beyond its coordinate's range (never reached inside it); None for
    points that are not conditional."""
    ranges = {c.name: c.range for c in mb.spec.coordinates}
    widths = []
    for p in path:
        if p.kind != "conditional":
            widths.append(None)
            continue
        lo, hi = ranges[p.coordinate]
        inside = (p.active_range[0] > lo, p.active_range[1] < hi)
        widths.append(tuple(width if keep else None for keep in inside))
    return widths
