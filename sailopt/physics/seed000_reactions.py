"""Seed 000's reactions (Sholanov et al. 2020, IJRER, §3.1 eqs. 6, 8–11), as printed and in a
consistent form: the loads (R_Y, R_Z, M_R) the working body puts on the platform at O1, the
operating point M (eq. 9), the printed tangent (eqs. 10–11) and the Jacobian of eq. 8.

Frame, sign conventions and the readings of the printed equations (the ½ and the J_SX·X23 of
eq. 6, the tangent of eq. 11) as in :mod:`sailopt.physics.seed000`, whose D rows these use.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics.inputs import check_choice
from sailopt.physics.seed000 import (
    AXES,
    SeedWorkingBody,
    check_working_body,
    consistent_moment_row,
    dynamic_force_N,
    printed_rows,
    scalar_angle,
    vector_entries,
)

# --- eqs. 6, 8–11: reactions --------------------------------------------------------------------


def printed_reactions_unchecked(phi, acc, body, q_s, half_as_printed):
    """Eq. 6 without the argument checks: the core of :func:`seed000_reactions`.

    Parameters
    ----------
    phi : float, numpy.ndarray or SX/MX
        Tilt φ in rad (an array maps elementwise).
    acc : sequence of float or SX/MX
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²).
    body : SeedWorkingBody
        The working body.
    q_s : float or SX/MX
        q S_P in N (:func:`dynamic_force_N`).
    half_as_printed : bool
        Keep the printed ½.

    Returns
    -------
    R_Y, R_Z, M_R : float, numpy.ndarray or SX/MX
        In (N, N, N·m).
    """
    d1, d2, d3 = printed_rows(phi, body.c_A, body.c_W, body.lever_OrOc_m, body.lever_OrOs_m)
    r_y = -body.mass_kg * acc[0] + d1 * q_s
    r_z = -body.mass_kg * acc[1] + d2 * q_s - body.weight_N
    base = body.L_s_m * (r_y * bk.cos(phi) + r_z * bk.sin(phi))
    m_r = -body.J_SX_kg_m2 * acc[2] + d3 * q_s - (0.5 if half_as_printed else 1.0) * base
    return r_y, r_z, m_r


def consistent_reactions_unchecked(phi, acc, body, q_s, axes):
    """Consistent eq. 6 without the argument checks: the core of :func:`consistent_reactions`.

    Parameters
    ----------
    phi : float, numpy.ndarray or SX/MX
        Tilt φ in rad (an array maps elementwise).
    acc : sequence of float or SX/MX
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²).
    body : SeedWorkingBody
        The working body.
    q_s : float or SX/MX
        q S_P in N (:func:`dynamic_force_N`).
    axes : str
        "world" or "body".

    Returns
    -------
    R_Y, R_Z, M_R : float, numpy.ndarray or SX/MX
        In (N, N, N·m).
    """
    r_y = body.c_W * q_s - body.mass_kg * acc[0]
    r_z = body.c_A * q_s - body.weight_N - body.mass_kg * acc[1]
    s, c = bk.sin(phi), bk.cos(phi)
    r_y_body, r_z_body = r_y * c - r_z * s, r_y * s + r_z * c
    m3 = consistent_moment_row(phi, body.c_A, body.c_W, body.lever_OrOc_m, body.lever_OrOs_m)
    m_r = m3 * q_s - body.J_SX_kg_m2 * acc[2] + body.L_s_m * r_y_body
    if axes == "body":
        return r_y_body, r_z_body, m_r
    return r_y, r_z, m_r


def _operating_point(acc, body, q_s):
    r_y0 = -body.mass_kg * acc[0] + body.c_W * q_s
    r_z0 = -body.mass_kg * acc[1] + body.c_A * q_s - body.weight_N
    m_r0 = (-body.J_SX_kg_m2 * acc[2]
            + (body.c_A * body.lever_OrOc_m + body.c_W * body.lever_OrOs_m) * q_s
            - body.L_s_m * r_y0)
    return r_y0, r_z0, m_r0


def tangent_reactions_unchecked(phi, acc, body, q_s):
    """Eqs. 9–11 without the argument checks: the core of :func:`seed000_reactions_tangent`.

    Parameters
    ----------
    phi : float, numpy.ndarray or SX/MX
        Tilt φ in rad, ΔX13 from M (an array maps elementwise).
    acc : sequence of float or SX/MX
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²).
    body : SeedWorkingBody
        The working body.
    q_s : float or SX/MX
        q S_P in N (:func:`dynamic_force_N`).

    Returns
    -------
    R_Y, R_Z, M_R : float, numpy.ndarray or SX/MX
        In (N, N, N·m).
    """
    r_y0, r_z0, m_r0 = _operating_point(acc, body, q_s)
    s, c = bk.sin(phi), bk.cos(phi)
    dphi = phi  # ΔX13 from the operating point M, φ = 0 (eq. 9)
    r_y = r_y0 + (body.c_A * c - body.c_W * s) * dphi * q_s
    r_z = r_z0 + (body.c_W * c - body.c_A * s) * dphi * q_s
    m_r = m_r0 + body.L_s_m * (r_y * s - r_z * c) * dphi
    return r_y, r_z, m_r


def seed000_reactions(X1, X2dot, body: SeedWorkingBody, v_W_m_s, half_as_printed=False):
    """Seed 000 eq. 6: (R_Y, R_Z, M_R) from the position and the accelerations.

    R_Y = −m ÿ + D1 q S_P;  R_Z = −m z̈ + D2 q S_P − G;
    M_R = −J_SX φ̈ + D3 q S_P − O1S (R_Y cos φ + R_Z sin φ)·k,
    k = 1 (default: the "· 1/2" of the printed line is read as a typo, eq. 9 has no ½) or
    k = ½ with ``half_as_printed=True``.  The printed line's J_SX·X23 is read as J_SX·Ẋ23.

    Parameters
    ----------
    X1 : array_like or SX/MX
        (y_S, z_S, φ) in (m, m, rad).
    X2dot : array_like or SX/MX
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²).
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    half_as_printed : bool, optional
        Keep the printed ½.

    Returns
    -------
    R_Y, R_Z, M_R : float or SX/MX
        In (N, N, N·m).
    """
    check_working_body(body)
    phi = vector_entries("X1", X1, 3)[2]
    acc = vector_entries("X2dot", X2dot, 3)
    return printed_reactions_unchecked(phi, acc, body, dynamic_force_N(body, v_W_m_s),
                                       half_as_printed)


def consistent_reactions(X1, X2dot, body: SeedWorkingBody, v_W_m_s, axes="world"):
    """Consistent counterpart of eq. 6 (N, N, N·m): loads of the WB on the platform at O1.

    World axes (y downwind, z up): R_Y = c_W q S_P − m ÿ, R_Z = c_A q S_P − G − m z̈;
    ``axes="body"`` returns the mast-frame components R_Y' = R_Y cos φ − R_Z sin φ,
    R_Z' = R_Y sin φ + R_Z cos φ instead.  M_R (φ sense, about −X1) from J φ̈ = M_aero +
    O1S·R_Y' − M_R: M_R = D3_consistent(φ) q S_P − J_SX φ̈ + O1S·R_Y'.

    Parameters
    ----------
    X1 : array_like or SX/MX
        (y_S, z_S, φ) in (m, m, rad).
    X2dot : array_like or SX/MX
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²).
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    axes : str, optional
        "world" (default) or "body".

    Returns
    -------
    R_Y, R_Z, M_R : float or SX/MX
        In (N, N, N·m).
    """
    check_working_body(body)
    check_choice("axes", axes, AXES)
    phi = vector_entries("X1", X1, 3)[2]
    acc = vector_entries("X2dot", X2dot, 3)
    return consistent_reactions_unchecked(phi, acc, body, dynamic_force_N(body, v_W_m_s), axes)


def seed000_operating_point(body: SeedWorkingBody, v_W_m_s, X2dot=(0.0, 0.0, 0.0)):
    """Seed 000 eq. 9, reactions at the operating point M (φ = 0).

    R_Y0 = −m ÿ + c_W q S_P;  R_Z0 = −m z̈ + c_A q S_P − G;
    M_R0 = −J_SX φ̈ + (c_A O_rO_c + c_W O_rO_s) q S_P − O1S·R_Y0.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    X2dot : array_like, optional
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²), default zero.

    Returns
    -------
    R_Y, R_Z, M_R : float or SX/MX
        In (N, N, N·m).
    """
    check_working_body(body)
    acc = vector_entries("X2dot", X2dot, 3)
    return _operating_point(acc, body, dynamic_force_N(body, v_W_m_s))


def seed000_reactions_tangent(phi_rad, body: SeedWorkingBody, v_W_m_s, X2dot=(0.0, 0.0, 0.0)):
    """Seed 000 eqs. 10–11 exactly as printed, ΔX13 = φ from M (φ = 0).

    R_Y = R_Y0 + [c_A cos φ − c_W sin φ] Δφ q S_P;  R_Z = R_Z0 + [c_W cos φ − c_A sin φ] Δφ q S_P;
    M_R = M_R0 + O1S [R_Y sin φ − R_Z cos φ] Δφ, the R_Y, R_Z of row 3 taken from rows 1–2.
    The brackets are ∂D1/∂φ, ∂D2/∂φ of the printed D (its sign carries through), evaluated at the
    current φ rather than at M; row 3 is ∂G3/∂φ with R_Y, R_Z held fixed (no chain term).

    Parameters
    ----------
    phi_rad : float or SX/MX
        Tilt φ in rad.
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    X2dot : array_like, optional
        Accelerations (ÿ_S, z̈_S, φ̈) in (m/s², m/s², rad/s²), default zero.

    Returns
    -------
    R_Y, R_Z, M_R : float or SX/MX
        In (N, N, N·m).
    """
    check_working_body(body)
    phi = scalar_angle("phi_rad", phi_rad)
    acc = vector_entries("X2dot", X2dot, 3)
    return tangent_reactions_unchecked(phi, acc, body, dynamic_force_N(body, v_W_m_s))


def seed000_reaction_jacobian(body: SeedWorkingBody, v_W_m_s, at, X2dot=(0.0, 0.0, 0.0),
                              model="printed", half_as_printed=False):
    """Seed 000 eq. 8: the 3×6 Jacobian ∂(G1, G2, G3)/∂(X1, X2) of eq. 6, by CasADi.

    Accelerations ``X2dot`` held fixed.  Only the φ column is non-zero (G does not depend on y_S,
    z_S or the rates), which is why eq. 11 keeps ΔX13 alone.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    at : array_like
        The state X (6) where it is evaluated.
    X2dot : array_like, optional
        Accelerations (ÿ_S, z̈_S, φ̈), default zero.
    model : str, optional
        "printed" (default) or "consistent" (:func:`consistent_reactions`, world axes).
    half_as_printed : bool, optional
        Keep eq. 6's printed ½.

    Returns
    -------
    numpy.ndarray
        3×6; columns y, z in N/m (N·m/m), φ in N/rad, N·m/rad, rates per (m/s), per (rad/s).
    """
    check_working_body(body)
    check_choice("model", model, ("printed", "consistent"))
    at_values = vector_entries("at", at, 6)
    x = ca.SX.sym("X", 6)
    if model == "printed":
        g = seed000_reactions(x[0:3], X2dot, body, v_W_m_s, half_as_printed)
    else:
        g = consistent_reactions(x[0:3], X2dot, body, v_W_m_s)
    jac = ca.Function("reaction_jacobian", [x], [ca.jacobian(ca.vertcat(*g), x)])
    return np.asarray(jac(np.asarray(at_values)).full(), dtype=float)
