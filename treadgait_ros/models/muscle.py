"""DeGrooteFregly2016Muscle with a rigid or a compliant tendon, and its activation dynamics (CasADi).

As opensim-core's DeGrooteFregly2016Muscle (ignore_tendon_compliance = true):
  fiber length along the tendon  lMT - lTs, fiber width  w = lMopt sin(alpha_opt),
  lM = sqrt((lMT - lTs)^2 + w^2), cos(alpha) = (lMT - lTs) / lM,
  vM = vMT cos(alpha), normalized by vmax lMopt,
  tendon force = Fmax (a fL(lM/lMopt) fV(vMn) + fPE(lM/lMopt) + damping vMn) cos(alpha)  [N].
Activation (De Groote et al. 2016 with OpenSim's tanh smoothing b):
  f = tanh(b (e - a)) / 2, z = 1/2 + 3a/2,
  da/dt = ((f + 1/2) / (tau_a z) + (1/2 - f) z / tau_d) (e - a)  [1/s].
Compliant tendon (ignore_tendon_compliance = false), in the implicit form of De Groote et al.
2016 (formulation 3) that Moco solves (tendon_compliance_dynamics_mode 'implicit'): the
normalized tendon force ft is a state, its time derivative dft a control, and
  ft - (a fL fV + fPE + damping vMn) cos(alpha) = 0
a path constraint, the fiber's length and speed following from the tendon's (lT = lTs fT^-1(ft),
vT = lTs dft / fT'); tendon force = Fmax ft [N]. Curve and bounds as opensim-core's
DeGrooteFregly2016Muscle.h (below; test/test_tendon_compliance.py checks it against OpenSim).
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


def fiber_kinematics(m: MuscleSpec, mt_length, mt_speed, tendon_length=None):
    """(normalized fiber length, cos of the pennation angle, fiber lengthening speed [m/s],
    normalized fiber speed [max contraction velocities]) at muscle-tendon length [m] and
    lengthening speed [m/s] (less the tendon's), the tendon tendon_length [m] long (default:
    rigid, its slack length)."""
    width = m.optimal_fiber_length * np.sin(m.pennation_angle_at_optimal)
    along = mt_length - (m.tendon_slack_length if tendon_length is None else tendon_length)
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


# --- compliant tendon (implicit form of De Groote et al. 2016, as Moco solves it) -------------
# Tendon force-length curve of opensim-core's DeGrooteFregly2016Muscle.h (c2 = c3 so that the
# force is 0 at zero strain; De Groote et al. 2016 had 0.995 and 0.250):
#   fT(lTn) = c1 exp(kT (lTn - c2)) - c3,  kT = ln((1 + c3) / c1) / (1 + strain_at_one - c2),
# lTn the tendon length in tendon slack lengths, fT the tendon force in max isometric forces.
TENDON_C1, TENDON_C2, TENDON_C3 = 0.200, 1.0, 0.200
# Bounds of the normalized tendon force state (opensim-core's m_min/maxNormTendonForce).
MIN_NORM_TENDON_FORCE, MAX_NORM_TENDON_FORCE = 0.0, 5.0


def tendon_stiffness_parameter(strain_at_one: float) -> float:
    """kT of the tendon force-length curve, dimensionless: fT(1 + strain_at_one) = 1."""
    return float(np.log((1.0 + TENDON_C3) / TENDON_C1) / (1.0 + strain_at_one - TENDON_C2))


def tendon_force_length(lt_norm, strain_at_one: float):
    """Normalized tendon force fT (max isometric forces) at tendon length lt_norm (slack lengths)."""
    k = tendon_stiffness_parameter(strain_at_one)
    return TENDON_C1 * ca.exp(k * (lt_norm - TENDON_C2)) - TENDON_C3


def tendon_length_at_force(ft_norm, strain_at_one: float):
    """The inverse curve: tendon length (slack lengths) at normalized tendon force ft_norm."""
    k = tendon_stiffness_parameter(strain_at_one)
    return ca.log((ft_norm + TENDON_C3) / TENDON_C1) / k + TENDON_C2


def compliant_fiber_kinematics(m: MuscleSpec, mt_length, mt_speed, ft_norm, dft_norm):
    """(normalized fiber length, cos of the pennation angle, normalized fiber speed [max
    contraction velocities], tendon length [m]) of a compliant-tendon muscle at muscle-tendon
    length [m] and lengthening speed [m/s], with normalized tendon force ft_norm and its time
    derivative dft_norm [1/s]:
      lT = lTs fT^-1(ft), vT = lTs dft / fT'(lT / lTs)  (differentiating fT(lT / lTs) in time),
      fiber along the tendon lMT - lT, its speed vMT - vT, projected on the fiber by cos(alpha)."""
    strain = m.tendon_strain_at_one_norm_force
    k = tendon_stiffness_parameter(strain)
    lt_norm = tendon_length_at_force(ft_norm, strain)
    # fT'(lTn) = c1 kT exp(kT (lTn - c2)) = kT (fT + c3)
    vt_norm = dft_norm / (k * (ft_norm + TENDON_C3))
    lt, vt = m.tendon_slack_length * lt_norm, m.tendon_slack_length * vt_norm
    lm_norm, cos_alpha, _, vm_norm = fiber_kinematics(m, mt_length, mt_speed - vt, lt)
    return lm_norm, cos_alpha, vm_norm, lt


def tendon_equilibrium_residual(m: MuscleSpec, activation, mt_length, mt_speed, ft_norm, dft_norm):
    """Fiber-tendon equilibrium residual, in max isometric forces: normalized tendon force minus
    the fiber force along the tendon (opensim-core's calcEquilibriumResidual); 0 on the path."""
    lm_norm, cos_alpha, vm_norm, _ = compliant_fiber_kinematics(m, mt_length, mt_speed, ft_norm, dft_norm)
    active, passive = normalized_fiber_forces(m, activation, lm_norm, vm_norm)
    return ft_norm - (active + passive + m.fiber_damping * vm_norm) * cos_alpha
