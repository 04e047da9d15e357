"""Muscle metabolic energy rate of Bhargava et al. (2004), smoothed for gradient-based
optimization as OpenSim's Bhargava2004SmoothedMuscleMetabolics with use_smoothing = true,
smoothing_type = tanh (its defaults otherwise), for a rigid-tendon DeGrooteFregly2016Muscle.

Bhargava LJ, Pandy MG, Anderson FC (2004) A phenomenological model for estimating metabolic
energy consumption in muscle contraction. J Biomech 37:81-88. Per muscle, in W:
  mass m = Fmax / sigma * rho * lopt  (sigma 0.25 MPa, rho 1059.7 kg/m^3);
  slow = r sin(pi/2 e), fast = (1 - r)(1 - cos(pi/2 e)), e the excitation, r the slow-twitch
  ratio (0.5, OpenSim's default);
  activation heat     A = m (40 slow + 133 fast)           [W/kg constants];
  maintenance heat    M = m g(lM~) (74 slow + 111 fast), g piecewise linear through (0, 0.5),
                      (0.5, 0.5), (1, 1), (1.5, 0), here with softplus corners (SHARPNESS);
  shortening heat     S = -alpha vM, alpha = 0.25 (F_active + F_passive) when shortening
                      (vM < 0), 0 when lengthening (Anderson 1999);
  work rate           W = -F_active vM (negative work included);
  S is raised so that A + M + S + W >= 0, and the heat A + M + S is at least 1 W/kg;
  rate = heat + W.
The conditionals are tanh steps of OpenSim's smoothing constants (velocity, power and heat
rate: 10). Basal rate (1.2 W/kg of body mass) is not a muscle's: see `basal_rate`.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from treadgait_ros.models.muscle import fiber_kinematics, normalized_fiber_forces
from treadgait_ros.models.spec import MuscleSpec

SPECIFIC_TENSION = 0.25e6            # Pa
DENSITY = 1059.7                     # kg/m^3
SLOW_TWITCH_RATIO = 0.5
ACTIVATION_HEAT = (40.0, 133.0)      # W/kg, slow and fast twitch
MAINTENANCE_HEAT = (74.0, 111.0)     # W/kg, slow and fast twitch
SHORTENING_ALPHA = 0.25              # of the fiber force, while shortening
MIN_HEAT_RATE = 1.0                  # W/kg of muscle
BASAL_RATE = 1.2                     # W/kg of body mass
VELOCITY_SMOOTHING = POWER_SMOOTHING = HEAT_RATE_SMOOTHING = 10.0
SHARPNESS = 500.0                    # 1 / normalized fiber length: softplus corners of g
EPS = 1e-16                          # OpenSim's offset of the fiber speed


def muscle_mass(m: MuscleSpec) -> float:
    """kg, from the muscle's max isometric force and optimal fiber length."""
    return m.max_isometric_force / SPECIFIC_TENSION * DENSITY * m.optimal_fiber_length


def _step(condition, left, right, smoothing):
    """left where condition < 0, right where > 0, a tanh step between (OpenSim's)."""
    return left + (right - left) * (0.5 + 0.5 * ca.tanh(smoothing * condition))


def _ramp(x):
    """max(x, 0) with a softplus corner of width 1 / SHARPNESS (in the form that cannot
    overflow; smooth, as the kinks of fmax and fabs cancel)."""
    return ca.fmax(x, 0) + ca.log1p(ca.exp(-SHARPNESS * ca.fabs(x))) / SHARPNESS


def fiber_length_dependence(lm_norm):
    """Maintenance heat's dependence on normalized fiber length (OpenSim's piecewise linear
    0.5 up to 0.5, 1 at 1, 0 from 1.5), with smooth corners."""
    return 0.5 + _ramp(lm_norm - 0.5) - 3.0 * _ramp(lm_norm - 1.0) + 2.0 * _ramp(lm_norm - 1.5)


def metabolic_rate_expr(m: MuscleSpec, excitation, activation, mt_length, mt_speed, fiber=None):
    """Metabolic energy rate [W] of one muscle (module docstring) at excitation and activation
    in [0, 1], muscle-tendon length [m] and lengthening speed [m/s]; `fiber`: (normalized fiber
    length, normalized fiber speed) of a compliant tendon's fiber instead of the rigid tendon's."""
    mass = muscle_mass(m)
    if fiber is None:
        lm_norm, _, vm, vm_norm = fiber_kinematics(m, mt_length, mt_speed)
    else:
        lm_norm, vm_norm = fiber
        vm = vm_norm * m.max_contraction_velocity * m.optimal_fiber_length
    active_norm, passive_norm = normalized_fiber_forces(m, activation, lm_norm, vm_norm)
    active = m.max_isometric_force * active_norm
    passive = m.max_isometric_force * (passive_norm + m.fiber_damping * vm_norm)
    slow = SLOW_TWITCH_RATIO * ca.sin(np.pi / 2 * excitation)
    fast = (1 - SLOW_TWITCH_RATIO) * (1 - ca.cos(np.pi / 2 * excitation))
    activation_heat = mass * (ACTIVATION_HEAT[0] * slow + ACTIVATION_HEAT[1] * fast)
    maintenance_heat = mass * fiber_length_dependence(lm_norm) * (
        MAINTENANCE_HEAT[0] * slow + MAINTENANCE_HEAT[1] * fast)
    speed = vm + EPS
    alpha = _step(speed, SHORTENING_ALPHA * (active + passive), 0.0, VELOCITY_SMOOTHING)
    shortening_heat = -alpha * speed
    work_rate = -active * vm
    total = activation_heat + maintenance_heat + shortening_heat + work_rate
    shortening_heat = shortening_heat - _step(-total, 0.0, total, POWER_SMOOTHING)
    heat = activation_heat + maintenance_heat + shortening_heat
    heat = _step(-heat + MIN_HEAT_RATE * mass, heat, MIN_HEAT_RATE * mass, HEAT_RATE_SMOOTHING)
    return heat + work_rate


def basal_rate(body_mass: float) -> float:
    """Whole-body basal metabolic rate [W] of a body mass [kg] (OpenSim's default 1.2 W/kg)."""
    return BASAL_RATE * body_mass
