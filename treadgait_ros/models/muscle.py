"""DeGrooteFregly2016Muscle with a rigid tendon, and its activation dynamics (CasADi).

As opensim-core's DeGrooteFregly2016Muscle (ignore_tendon_compliance = true):
  fiber length along the tendon  lMT - lTs, fiber width  w = lMopt sin(alpha_opt),
  lM = sqrt((lMT - lTs)^2 + w^2), cos(alpha) = (lMT - lTs) / lM,
  vM = vMT cos(alpha), normalized by vmax lMopt,
  tendon force = Fmax (a fL(lM/lMopt) fV(vMn) + fPE(lM/lMopt) + damping vMn) cos(alpha)  [N].
Activation (De Groote et al. 2016 with OpenSim's tanh smoothing b):
  f = tanh(b (e - a)) / 2, z = 1/2 + 3a/2,
  da/dt = ((f + 1/2) / (tau_a z) + (1/2 - f) z / tau_d) (e - a)  [1/s].
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from treadgait_ros.models.spec import MuscleSpec

# Curve constants of opensim-core's DeGrooteFregly2016Muscle.h.
ACTIVE_FL = ((0.8150671134243542, 1.055033428970575, 0.162384573599574, 0.063303448465465),
             (0.433004984392647, 0.716775413397760, -0.029947116970696, 0.200356847296188),
             (0.1, 1.0, 0.353553390593274, 0.0))
KPE = 4.0
MIN_NORM_FIBER_LENGTH = 0.2
D1, D2, D3, D4 = -0.3211346127989808, -8.149, -0.374, 0.8825327733249912


def active_force_length(lm_norm, width_scale: float = 1.0):
    """Active force-length multiplier (sum of three Gaussian-like curves)."""
    x = (lm_norm - 1.0) / width_scale + 1.0
    return sum(b1 * ca.exp(-0.5 * (x - b2) ** 2 / (b3 + b4 * x) ** 2)
               for b1, b2, b3, b4 in ACTIVE_FL)


def passive_force_length(lm_norm, strain_at_one: float):
    """Passive force-length multiplier, zero at the minimum normalized fiber length 0.2."""
    offset = np.exp(KPE * (MIN_NORM_FIBER_LENGTH - 1.0) / strain_at_one)
    return (ca.exp(KPE * (lm_norm - 1.0) / strain_at_one) - offset) / (np.exp(KPE) - offset)


def force_velocity(vm_norm):
    """Force-velocity multiplier; vm_norm in max contraction velocities (lengthening +)."""
    t = D2 * vm_norm + D3
    return D1 * ca.log(t + ca.sqrt(t ** 2 + 1.0)) + D4


def fiber_kinematics(m: MuscleSpec, mt_length, mt_speed):
    """(normalized fiber length, cos of the pennation angle, fiber lengthening speed [m/s],
    normalized fiber speed [max contraction velocities]) of a rigid-tendon muscle at
    muscle-tendon length [m] and lengthening speed [m/s]."""
    width = m.optimal_fiber_length * np.sin(m.pennation_angle_at_optimal)
    along = mt_length - m.tendon_slack_length
    lm = ca.sqrt(along ** 2 + width ** 2)
    cos_alpha = along / lm
    lm_norm = lm / m.optimal_fiber_length
    vm = mt_speed * cos_alpha
    vm_norm = vm / (m.max_contraction_velocity * m.optimal_fiber_length)
    return lm_norm, cos_alpha, vm, vm_norm


def normalized_fiber_forces(m: MuscleSpec, activation, lm_norm, vm_norm):
    """(active a fL fV, passive fPE) fiber forces along the fiber, in max isometric forces
    (the damping force, damping vMn, is in neither)."""
    passive = 0 if m.ignore_passive_fiber_force else passive_force_length(
        lm_norm, m.passive_fiber_strain_at_one_norm_force)
    active = activation * active_force_length(lm_norm, m.active_force_width_scale) * force_velocity(vm_norm)
    return active, passive


def tendon_force_expr(m: MuscleSpec, activation, mt_length, mt_speed):
    """Tendon force [N] of a rigid-tendon muscle at muscle-tendon length [m] and
    lengthening speed [m/s]."""
    lm_norm, cos_alpha, _, vm_norm = fiber_kinematics(m, mt_length, mt_speed)
    active, passive = normalized_fiber_forces(m, activation, lm_norm, vm_norm)
    norm_fiber_force = active + passive + m.fiber_damping * vm_norm
    return m.max_isometric_force * norm_fiber_force * cos_alpha


def activation_rate_expr(m: MuscleSpec, excitation, activation):
    """da/dt [1/s] from excitation e and activation a (both in [0, 1])."""
    f = 0.5 * ca.tanh(m.activation_dynamics_smoothing * (excitation - activation))
    z = 0.5 + 1.5 * activation
    rate = (f + 0.5) / (m.activation_time_constant * z) + (0.5 - f) * z / m.deactivation_time_constant
    return rate * (excitation - activation)
