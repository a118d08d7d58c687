"""Energy bookkeeping of the 12-state station model (:mod:`sailopt.physics.dynamics`).

Kinetic, gravity and leg energies and the power flows at a state; they close the balance
d(T + V_g + V_legs)/dt = P_aero − P_PTO − P_friction + P_preload, P_preload = Σ k e l̇_c with
e = L − L_free + l_c (the work of the preload actuator).
"""

from __future__ import annotations

from typing import NamedTuple

from sailopt import backend as B
from sailopt.physics.body import GRAVITY_M_S2
from sailopt.physics.dynamics import (
    CONTROL_SIZE,
    STATE_SIZE,
    WIND_SIZE,
    StationModel,
    aerodynamic_load,
    controls_vector,
    leg_state_from_motion,
    mass_centre_arm_m,
    motion_from_state,
    point_velocity_m_s,
    world_inertia_kg_m2,
)
from sailopt.physics.inputs import checked_vector, common_kind
from sailopt.physics.legs import (
    electrical_power_W,
    friction_power_W,
    leg_potential_J,
    pto_power_W,
)
from sailopt.physics.platform_geometry import leg_lengths_m


class Energies(NamedTuple):
    """Kinetic, gravity-potential (zero at base height) and leg spring/end-stop energies (J).

    Parameters
    ----------
    kinetic_J, gravity_J, leg_potential_J : float or SX/MX
        The three energies in J.
    """

    kinetic_J: object
    gravity_J: object
    leg_potential_J: object

    @property
    def total_J(self):
        """Their sum, in J."""
        return self.kinetic_J + self.gravity_J + self.leg_potential_J


class Powers(NamedTuple):
    """Power flows at a state (W).

    Parameters
    ----------
    aero_W : float or SX/MX
        Aerodynamic power into the body F·v_ac.
    pto_W, electrical_W : float or SX/MX
        PTO Σ c L̇² and electrical η Σ c L̇².
    friction_W : float or SX/MX
        Friction power.
    preload_W : float or SX/MX
        Preload-actuator power Σ k e l̇_c.
    """

    aero_W: object
    pto_W: object
    electrical_W: object
    friction_W: object
    preload_W: object


# --- energy bookkeeping -----------------------------------------------------------------------


def energies(model: StationModel, x, controls) -> Energies:
    """Kinetic ½ m|v_c|² + ½ ωᵀ I_c ω, gravity m g z_c and Σ leg_potential_J (J).

    Parameters
    ----------
    model : StationModel
        The station.
    x : array_like or SX/MX
        The 12-state [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)].
    controls : array_like or SX/MX
        [u (-); l_c (6, m)]: windage and preloads.

    Returns
    -------
    Energies
        The three energies in J.
    """
    x, controls = common_kind(checked_vector("x", x, STATE_SIZE),
                              checked_vector("controls", controls, CONTROL_SIZE))
    motion = motion_from_state(x)
    m = model.mass.mass_kg
    r = mass_centre_arm_m(model, motion.R)
    v_c = point_velocity_m_s(motion, r)
    omega = motion.omega_rad_s
    kinetic = 0.5 * m * B.dot(v_c, v_c) + 0.5 * B.dot(omega, B.matmul(
        world_inertia_kg_m2(model, motion.R), omega))
    gravity = m * GRAVITY_M_S2 * (motion.p_m[2] + r[2])
    L = leg_lengths_m(model.geometry, motion.p_m, motion.R)
    potential = sum(leg_potential_J(leg, L[i], controls[1 + i]) for i, leg in enumerate(model.legs))
    return Energies(kinetic, gravity, potential)


def powers(model: StationModel, x, controls, wind, preload_rates_m_s=0.0) -> Powers:
    """Power flows (W) at state x: aerodynamic F·v_ac, PTO, electrical, friction, preload.

    PTO, electrical and friction from the legs module; the preload actuator's
    Σ k_i (L_i − L_free,i + l_c,i) l̇_c,i.

    Parameters
    ----------
    model : StationModel
        The station.
    x : array_like or SX/MX
        The 12-state [p (m); roll, pitch, yaw (rad); v_p (m/s); ω (rad/s)].
    controls : array_like or SX/MX
        [u (-); l_c (6, m)]: windage and preloads.
    wind : array_like or SX/MX
        [V (m/s) at the shear reference height, α (rad)].
    preload_rates_m_s : float, array_like or SX/MX, optional
        Preload rates l̇_c in m/s (a scalar or 6).

    Returns
    -------
    Powers
        The power flows in W.
    """
    rates_lc = controls_vector(0.0, preload_rates_m_s)[1:]
    x, controls, wind, rates_lc = common_kind(checked_vector("x", x, STATE_SIZE),
                                        checked_vector("controls", controls, CONTROL_SIZE),
                                        checked_vector("wind", wind, WIND_SIZE), rates_lc)
    motion = motion_from_state(x)
    aero = aerodynamic_load(model, motion, controls[0], wind)
    legs = leg_state_from_motion(model, motion, controls[1:7])
    pto = electrical = friction = preload = 0.0
    for i, leg in enumerate(model.legs):
        rate = legs.rates_m_s[i]
        pto = pto + pto_power_W(leg, rate)
        electrical = electrical + electrical_power_W(leg, rate)
        friction = friction + friction_power_W(leg, rate)
        stretch = legs.lengths_m[i] - leg.free_length_m + controls[1 + i]
        preload = preload + leg.stiffness_N_m * stretch * rates_lc[i]
    return Powers(B.dot(aero.force_N, aero.centre_velocity_m_s), pto, electrical, friction,
                  preload)
