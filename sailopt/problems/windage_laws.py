"""Windage laws of the station simulator (:mod:`sailopt.problems.simulation`).

A windage law is a CasADi-compatible function ``law(model, motion, wind) → u`` of the body motion
(:class:`~sailopt.physics.dynamics.BodyMotion`) and the wind [V (m/s), α (rad)]: a constant
windage (:func:`constant_windage_law`) or the sail opened on the downwind stroke
(:func:`in_phase_windage_law`, with the rated-speed ceiling :func:`windage_ceiling`).
:func:`windage_actuator_rate` is the rate-limited actuator that follows a law's command and
:func:`downwind_speed_m_s` the aerodynamic centre's downwind speed the in-phase law switches on.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from sailopt import backend as B
from sailopt.physics.dynamics import BodyMotion, StationModel, aero_centre_arm_m, effective_windage
from sailopt.physics.rotations import downwind_unit_vector

WindageLaw = Callable[[StationModel, BodyMotion, object], object]


def constant_windage_law(windage: float) -> WindageLaw:
    """u(t) = ``windage`` (-), checked against the model's [u_min, 1] when used.

    Parameters
    ----------
    windage : float
        The windage u (-).

    Returns
    -------
    callable
        The law ``law(model, motion, wind) → u``.
    """
    value = float(windage)

    def law(model: StationModel, motion: BodyMotion, wind):
        effective_windage(model, value, 0.0)  # range check only
        return value
    return law


def downwind_speed_m_s(model: StationModel, motion: BodyMotion, wind):
    """v_dw = v_ac · d̂(α) (m/s): downwind speed of the aerodynamic centre.

    Parameters
    ----------
    model : StationModel
        The station.
    motion : BodyMotion
        Pose and twist.
    wind : array_like or SX/MX
        [V (m/s), α (rad)].

    Returns
    -------
    float or SX/MX
        v_dw in m/s.
    """
    v_ac = motion.v_m_s + B.cross(motion.omega_rad_s, aero_centre_arm_m(model, motion.R))
    return B.dot(v_ac, downwind_unit_vector(wind[1]))


def windage_ceiling(wind_speed_m_s, rated_speed_m_s: float | None):
    """The windage schedule's upper value u_max(V) (-).

    1 up to the rated speed V_r, then ≈ (V_r/V)² so that the aerodynamic load stops growing with
    V² (the sail is vented, seed 000 §1); smooth in V: u_max = V_r² / (V_r² + smooth_max(V² − V_r²,
    0)).

    Parameters
    ----------
    wind_speed_m_s : float or SX/MX
        V in m/s.
    rated_speed_m_s : float or None
        V_r in m/s; None gives 1.

    Returns
    -------
    float or SX/MX
        u_max (-).
    """
    if rated_speed_m_s is None:
        return 1.0
    vr2 = rated_speed_m_s * rated_speed_m_s
    return vr2 / (vr2 + B.smooth_max(wind_speed_m_s * wind_speed_m_s - vr2, 0.0, 0.05 * vr2))


def windage_actuator_rate(u_command, u_applied, rate_max_per_s: float,
                          time_constant_s: float = 0.05):
    """Rate of the windage actuator u̇_a = r tanh((u_cmd − u_a)/(r τ)) (1/s).

    It follows the command with time constant τ where the rate allows and never faster than r,
    the design's ``windage_rate_max_per_s`` (numbers or CasADi SX).

    Parameters
    ----------
    u_command, u_applied : float or SX
        Commanded and applied windage (-).
    rate_max_per_s : float
        r in 1/s.
    time_constant_s : float, optional
        τ in s.

    Returns
    -------
    float or SX
        u̇_a in 1/s.
    """
    r = float(rate_max_per_s)
    return r * B.tanh((u_command - u_applied) / (r * float(time_constant_s)))


def in_phase_windage_law(width_m_s: float = 0.05,
                         rated_speed_m_s: float | None = None) -> WindageLaw:
    """u = u_min + (u_max(V) − u_min)·σ(v_dw/ε): open downwind, closed to u_min upwind.

    Sail open while the aerodynamic centre moves downwind, closed to u_min on the upwind stroke;
    the force then works with the motion (physics.md: net power needs the force modulated in
    phase with the motion).

    Parameters
    ----------
    width_m_s : float, optional
        ε in m/s.
    rated_speed_m_s : float, optional
        V_r of :func:`windage_ceiling` in m/s (u_max = 1 when None).

    Returns
    -------
    callable
        The law ``law(model, motion, wind) → u``.
    """
    if not (math.isfinite(width_m_s) and width_m_s > 0):
        raise ValueError(f"width_m_s must be finite and > 0 m/s, got {width_m_s!r}")
    if rated_speed_m_s is not None and not (math.isfinite(rated_speed_m_s)
                                            and rated_speed_m_s > 0):
        raise ValueError(f"rated_speed_m_s must be finite and > 0 m/s, got {rated_speed_m_s!r}")

    def law(model: StationModel, motion: BodyMotion, wind):
        u_min = model.windage_min
        u_max = B.smooth_max(windage_ceiling(wind[0], rated_speed_m_s), u_min, 0.01) \
            if rated_speed_m_s is not None else 1.0
        return u_min + (u_max - u_min) * B.sigmoid(downwind_speed_m_s(model, motion, wind),
                                                   width_m_s)
    return law
