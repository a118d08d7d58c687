"""Seed 000's Fig. 4 maps and its swing-power claim (Sholanov et al. 2020, IJRER, §3.1).

The reactions of :mod:`sailopt.physics.seed000_reactions` (eq. 6 as printed, eqs. 9–11, the
consistent form) on the figure's grid of wind directions and tilts, projected on the platform's
axes; the §3.1 "power transmitted by swinging" P = M_R·ω; and the lever (or coefficient) that
claim needs.  Frame and sign conventions as in :mod:`sailopt.physics.seed000`.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from sailopt import backend as bk
from sailopt.physics.inputs import check_choice, check_positive_scalar, finite_scalar
from sailopt.physics.seed000 import (
    FIG4_WIND_SPEED_M_S,
    SeedWorkingBody,
    check_working_body,
    dynamic_force_N,
)
from sailopt.physics.seed000_reactions import (
    consistent_reactions_unchecked,
    printed_reactions_unchecked,
    tangent_reactions_unchecked,
)

CLAIMED_SWING_POWER_W = 1290.0
CLAIMED_OMEGA_RAD_S = 0.3
"""Seed 000 §3.1: "swinging transmits approximate power of 1290 W" at ω = 0.3 s⁻¹."""

LEVER_FIELDS = ("lever_OrOc_m", "lever_OrOs_m", "c_A", "c_W", "L_s_m")
MODELS = ("printed", "printed_tangent", "consistent")


# --- Fig. 4 -------------------------------------------------------------------------------------


def seed000_fig4_grid():
    """(alphas_rad, phis_rad) of seed 000 Fig. 4: α = kπ/18 and φ = iπ/180, k, i = 1…10.

    The text also says "through π/18" for φ, contradicting iπ/180.

    Returns
    -------
    alphas_rad, phis_rad : numpy.ndarray
        Ten angles each, in rad.
    """
    k = np.arange(1, 11, dtype=float)
    return k * math.pi / 18.0, k * math.pi / 180.0


def _grid_axis(name, values):
    arr = np.asarray(values, dtype=float).ravel()
    if arr.size == 0 or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a non-empty finite 1-D array of angles in rad, "
                         f"got {values!r}")
    return arr


def seed000_fig4_maps(body: SeedWorkingBody, v_W_m_s, alphas_rad, phis_rad, model="printed",
                      accelerations="quasi_static"):
    """Seed 000 Fig. 4 maps: dict of 2-D arrays, shape (n_phi, n_alpha), row i ↔ phis_rad[i].

    Projections: Q contains Z and the downwind direction d = (−sin α, cos α, 0) (α about +Z from
    Y0); R_Y acts along d, R_Z along Z01; the couple acts along ±n, n = (cos α, sin α, 0) the
    normal of Q: +n for the printed models (the seeds' axis SX1, φ1 a right-hand rotation about
    it), −n for the consistent one (φ > 0 tilts downwind, a rotation about −n,
    rotations.tilt_rotation).

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    alphas_rad, phis_rad : array_like
        The grid's wind directions and tilts in rad.
    model : str, optional
        "printed" (eq. 6), "printed_tangent" (eqs. 9–11, the paper's Mathcad algorithm),
        "consistent" (:func:`consistent_reactions`, world axes).
    accelerations : str, optional
        "quasi_static" sets Ẋ2 = 0: the paper does not give them.

    Returns
    -------
    dict of str to numpy.ndarray
        ``R_Y_on_Y01_N``, ``R_Y_on_X01_N`` (a, b), ``R_Z_on_Z01_N`` (c), ``M_R_on_X01_Nm``,
        ``M_R_on_Y01_Nm`` (d, e), the in-plane scalars ``R_Y_N``, ``R_Z_N``, ``M_R_Nm`` and the
        grids ``alpha_rad``, ``phi_rad``.
    """
    check_working_body(body)
    check_choice("model", model, MODELS)
    check_choice("accelerations", accelerations, ("quasi_static",))
    alphas = _grid_axis("alphas_rad", alphas_rad)
    phis = _grid_axis("phis_rad", phis_rad)
    phi, alpha = np.meshgrid(phis, alphas, indexing="ij")
    q_s = dynamic_force_N(body, v_W_m_s)
    acc = (0.0, 0.0, 0.0)
    if model == "printed":
        r_y, r_z, m_r = printed_reactions_unchecked(phi, acc, body, q_s, False)
    elif model == "printed_tangent":
        r_y, r_z, m_r = tangent_reactions_unchecked(phi, acc, body, q_s)
    else:
        r_y, r_z, m_r = consistent_reactions_unchecked(phi, acc, body, q_s, "world")
    r_y, r_z, m_r = (np.broadcast_to(np.asarray(v, dtype=float), phi.shape).copy()
                     for v in (r_y, r_z, m_r))
    axis_sign = -1.0 if model == "consistent" else 1.0
    return {
        "alpha_rad": alpha, "phi_rad": phi,
        "R_Y_N": r_y, "R_Z_N": r_z, "M_R_Nm": m_r,
        "R_Y_on_Y01_N": r_y * np.cos(alpha),
        "R_Y_on_X01_N": -r_y * np.sin(alpha),
        "R_Z_on_Z01_N": r_z,
        "M_R_on_X01_Nm": axis_sign * m_r * np.cos(alpha),
        "M_R_on_Y01_Nm": axis_sign * m_r * np.sin(alpha),
    }


# --- the 1290 W claim ---------------------------------------------------------------------------


def seed000_swing_power_W(M_R_Nm, omega_rad_s=CLAIMED_OMEGA_RAD_S):
    """Seed 000 §3.1's "power transmitted by swinging", P = M_R·ω (W).

    This is the product of a moment and the *peak* angular speed (0.3 s⁻¹ in the paper), an
    instantaneous peak value, NOT a cycle-average power: a swing whose moment and speed are in
    phase over a cycle averages far less (and a constant moment on an oscillation averages zero).

    Parameters
    ----------
    M_R_Nm : float or SX/MX
        M_R in N·m.
    omega_rad_s : float or SX/MX, optional
        ω in rad/s (default 0.3).

    Returns
    -------
    float or SX/MX
        P in W.
    """
    if not bk.is_symbolic(omega_rad_s):
        finite_scalar("omega_rad_s", omega_rad_s)
    if not bk.is_symbolic(M_R_Nm):
        finite_scalar("M_R_Nm", M_R_Nm)
    return M_R_Nm * omega_rad_s


def _moment_at(body, v_W_m_s, phi_rad, model):
    q_s = dynamic_force_N(body, v_W_m_s)
    acc = (0.0, 0.0, 0.0)
    if model == "printed":
        return printed_reactions_unchecked(phi_rad, acc, body, q_s, False)[2]
    if model == "printed_tangent":
        return tangent_reactions_unchecked(phi_rad, acc, body, q_s)[2]
    return consistent_reactions_unchecked(phi_rad, acc, body, q_s, "world")[2]


def lever_needed_for_claim(body: SeedWorkingBody, v_W_m_s=FIG4_WIND_SPEED_M_S,
                           claimed_power_W=CLAIMED_SWING_POWER_W,
                           omega_rad_s=CLAIMED_OMEGA_RAD_S, field="lever_OrOs_m",
                           model="printed", phi_rad=0.0) -> float:
    """Value of ``field`` for which the quasi-static M_R times ω equals the claimed power.

    Default 1290 W at 0.3 rad/s, seed 000 §3.1, all other fields of ``body`` kept.  The paper does
    not give c_A, c_W or the levers, so this shows what its claim requires.  M_R is affine in each
    of these fields (eq. 6, eq. 11 and the consistent form), so two evaluations solve it exactly;
    the result is re-checked.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float, optional
        Mean wind in m/s (default 3).
    claimed_power_W : float, optional
        The claimed power in W.
    omega_rad_s : float, optional
        ω in rad/s.
    field : str, optional
        One of :data:`LEVER_FIELDS`.
    model : str, optional
        One of :data:`MODELS`.
    phi_rad : float, optional
        The tilt φ in rad where M_R is taken.

    Returns
    -------
    float
        The field's value, in its own unit.
    """
    check_working_body(body)
    check_choice("field", field, LEVER_FIELDS)
    check_choice("model", model, MODELS)
    check_positive_scalar("omega_rad_s", omega_rad_s)
    phi = finite_scalar("phi_rad", phi_rad)
    target_Nm = finite_scalar("claimed_power_W", claimed_power_W) / float(omega_rad_s)
    m0 = float(_moment_at(replace(body, **{field: 0.0}), v_W_m_s, phi, model))
    m1 = float(_moment_at(replace(body, **{field: 1.0}), v_W_m_s, phi, model))
    slope = m1 - m0
    if abs(slope) <= 1e-12 * max(abs(m0), abs(target_Nm), 1.0):
        raise ValueError(f"M_R does not depend on field={field!r} for this body (e.g. its "
                         "coefficient is 0); choose another field")
    value = (target_Nm - m0) / slope
    try:
        solved = replace(body, **{field: value})
    except ValueError as exc:
        raise ValueError(f"the claim needs {field}={value!r}, which is not allowed: {exc}") from exc
    residual = float(_moment_at(solved, v_W_m_s, phi, model)) - target_Nm
    if abs(residual) > 1e-9 * max(abs(target_Nm), 1.0):
        raise ValueError(f"M_R is not affine in {field!r} here (residual {residual!r} N·m)")
    return float(value)
