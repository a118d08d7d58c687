"""Seed 000's working-body model (Sholanov et al. 2020, IJRER, §3.1 eqs. 2–11), as printed and
in a consistent form; the reactions (eqs. 6, 8–11) are in
:mod:`sailopt.physics.seed000_reactions`, the Fig. 4 maps and the swing-power claim in
:mod:`sailopt.physics.seed000_fig4`.

Frame (the project's, :mod:`sailopt.physics.rotations`): in the wind plane Q, y is downwind, z up,
φ = X13 the tilt of the mast top toward +y (a rotation about −X1, X1 the normal of Q).  R_Y, R_Z,
M_R are the loads the working body (WB) puts on the platform at O1 (the platform pushes back with
−R, −M_R), which is how they enter eq. 2 (``D q S_P − F`` with ``F ∋ R``).  q S_P = ½ ρ S_P v_W² (N).

What the printed equations do, and what the consistent form changes:

* eq. 4, D: rows 1–2 are ``[c_A sin φ + c_W cos φ, c_A cos φ + c_W sin φ]``.  For a horizontal wind
  the drag (along y, c_W) and the lift (normal to the wind, along z, c_A) do not turn with the mast,
  so their fixed-frame components are (c_W, c_A) for every φ.  A φ-dependence belongs to body-axis
  components (mast-normal y', mast-axial z'): ``[c_W cos φ − c_A sin φ, c_W sin φ + c_A cos φ]``, a
  rotation.  The printed pair has "+" in both rows, so it is no rotation (|D|² = c_A² + c_W² +
  2 c_A c_W sin 2φ): row 2 equals the body-axis z' component, row 1 is the fixed-frame y component
  of a force with body-fixed coefficients.  :func:`consistent_D` gives both proper forms.
* eq. 5 vs eq. 6: eq. 5's ``R_Z − G`` inserted into eq. 2 adds the weight *upward*; eq. 6 and eq. 9
  (said to follow from 2–5) subtract it, as physics does.  Inserting eq. 9 into the printed eq. 2
  leaves z̈ = 2g.  :func:`seed000_state_derivative` keeps eq. 5 literally.
* eq. 5/6 moment row: the moment about S of the platform's force −R at O1 is
  ``+L_s (R_Y cos φ − R_Z sin φ)`` in the φ sense; eq. 5 puts ``L_s (R_Y cos φ + R_Z sin φ)``
  into F, i.e. ``−L_s (R_Y cos φ + R_Z sin φ)`` on the right of eq. 2.  That term is exact if φ1
  is a right-hand rotation about SX1 (mast top tilting *upwind*, the literal "rotation about SX1"),
  but then the drag moment c_W·O_rO_s (drag above S) and D's rows belong to the opposite sense.
  Either way one moment term has the wrong sign: with the drag above S the printed row makes the
  drag moment and the base force's moment cancel, where physically they add up to the mast-base
  moment (drag × height above O1).
* eq. 6's M_R line ends in "· 1/2" and writes J_SX·X23 (a rate) for J_SX·Ẋ23; eq. 9 at φ = 0 has
  neither.  Both read as typos: default without the ½ and with the acceleration, the ½ on request.
* eq. 11 is the tangent of eq. 6 at the operating point M (φ = 0) with the bracket evaluated at the
  current φ, as printed; its row-3 increment is ∂G3/∂φ with R_Y, R_Z held fixed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics.inputs import check_choice, check_positive_scalar, finite_scalar
from sailopt.physics.sail import sail_area_seed_m2

GRAVITY_M_S2 = 9.80665
"""Standard gravity (m/s²), ISO 80000-3."""

FIG4_POWER_W = 1000.0
FIG4_WIND_SPEED_M_S = 3.0
FIG4_MAST_LENGTH_M = 10.0
FIG4_MASS_KG = 120.0
"""Seed 000 Fig. 4 case: 1 kW, 3 m/s, mast 10 m, working body 120 kg (§3.1)."""
SEED_EFFICIENCY = 0.5
"""η of the seeds' sizing (seed 000 §3.1, eq. 1)."""
FIG4_SAIL_AREA_M2 = sail_area_seed_m2(FIG4_POWER_W, SEED_EFFICIENCY, 1.225, FIG4_WIND_SPEED_M_S)
"""S_P = 2N/(ηρv³) = 120.9 m² for the Fig. 4 case (seed 000 eq. 1, ρ = 1.225 kg/m³)."""
AXES = ("world", "body")


# --- validation helpers (skipped for CasADi symbols) ------------------------------------------


def check_working_body(body) -> None:
    """Raise ValueError unless ``body`` is a :class:`SeedWorkingBody`.

    Parameters
    ----------
    body : object
        The working body a seed function was given.
    """
    if not isinstance(body, SeedWorkingBody):
        raise ValueError(f"body must be a SeedWorkingBody, got {body!r}")


def vector_entries(name, vec, n):
    """The n entries of a vector (list/tuple/numpy/DM or CasADi column) as a list of scalars.

    Numbers are checked (finite, exactly n entries) and returned as floats; CasADi symbols (a
    column or a sequence holding one) only have their length checked.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    vec : array_like, casadi.DM or SX/MX
        The vector.
    n : int
        The number of entries it must have.

    Returns
    -------
    list of float or SX/MX
        Its n entries, in the vector's units.
    """
    if bk.is_symbolic(vec):
        if vec.numel() != n:
            raise ValueError(f"{name} must have {n} entries, got shape {vec.shape}")
        return [vec[i] for i in range(n)]
    if isinstance(vec, list | tuple) and any(bk.is_symbolic(v) for v in vec):
        if len(vec) != n:
            raise ValueError(f"{name} must have {n} entries, got {len(vec)}")
        return list(vec)
    arr = np.asarray(vec.full() if isinstance(vec, ca.DM) else vec, dtype=float).ravel()
    if arr.shape != (n,) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite vector of {n} entries, got {vec!r}")
    return [float(a) for a in arr]


def scalar_angle(name, value):
    """An angle argument, checked to be a finite real scalar unless it is a CasADi symbol.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    value : float or SX/MX
        The angle in rad.

    Returns
    -------
    float or SX/MX
        ``value`` unchanged (rad).
    """
    if not bk.is_symbolic(value):
        finite_scalar(name, value)
    return value


def rod_and_tip_mass_properties(mass_kg, mast_length_m, tip_mass_fraction=0.0):
    """(O1S, J_SX) of a WB made of a tip point mass and a slender rod along the mast.

    A point mass ``tip_mass_fraction``·m at the mast top and the rest spread uniformly along the
    mast from O1. Derivation: O1S = f L + (1 − f) L/2; J_S = f m (L − O1S)² + (1 − f) m
    [L²/12 + (L/2 − O1S)²] (parallel axes).  f = 0 gives L/2 and mL²/12; f = 1 gives L and 0.
    The seeds give neither.

    Parameters
    ----------
    mass_kg : float or SX/MX
        m in kg.
    mast_length_m : float or SX/MX
        L in m.
    tip_mass_fraction : float or SX/MX, optional
        f in [0, 1].

    Returns
    -------
    L_s_m : float or SX/MX
        O1S in m.
    J_SX_kg_m2 : float or SX/MX
        J_SX in kg·m².
    """
    check_positive_scalar("mass_kg", mass_kg)
    check_positive_scalar("mast_length_m", mast_length_m)
    if not bk.is_symbolic(tip_mass_fraction):
        f = finite_scalar("tip_mass_fraction", tip_mass_fraction)
        if not 0.0 <= f <= 1.0:
            raise ValueError(f"tip_mass_fraction must lie in [0, 1], got {tip_mass_fraction!r}")
    f = tip_mass_fraction
    L = mast_length_m
    ls = L * (1.0 + f) / 2.0
    j = f * mass_kg * (L - ls) ** 2 + (1.0 - f) * mass_kg * (L**2 / 12.0 + (L / 2.0 - ls) ** 2)
    return ls, j


_DEFAULT_LS_M, _DEFAULT_J_KG_M2 = rod_and_tip_mass_properties(FIG4_MASS_KG, FIG4_MAST_LENGTH_M)


@dataclass(frozen=True)
class SeedWorkingBody:
    """The data seed 000 eqs. 2–11 and seed 001 eqs. 3–9 need; defaults are the Fig. 4 case.

    Parameters
    ----------
    mass_kg : float
        m = M, 120 kg (given, seed 000 §3.1).
    J_SX_kg_m2 : float
        Moment of inertia about the axis through S normal to Q. NOT GIVEN; default
        m L²/12 = 1000 kg·m², the 120 kg spread uniformly along the 10 m mast
        (:func:`rod_and_tip_mass_properties` with no tip mass).
    L_s_m : float
        O1S, height of the mass centre S above the platform centre O1. NOT GIVEN; default
        L/2 = 5 m (same uniform-mast estimate).
    lever_OrOc_m : float
        O_rO_c, lever arm of the lift c_A in D's moment row (eq. 4). NOT GIVEN; default 0
        (lift through the torus axis by symmetry).  Positive = moment in the +φ sense at φ = 0; in
        the consistent form the lift acts a distance O_rO_c upwind of the mast axis.
    lever_OrOs_m : float
        O_rO_s, lever arm of the drag c_W in D's moment row. NOT GIVEN; default 5 m (the
        drag at the sail centre on the mast top, 10 m − O1S above S).  In the consistent form the
        centre of pressure lies O_rO_s above S along the mast.
    c_A, c_W : float
        Lift and drag coefficients on S_P. NOT GIVEN for the sail; c_W = 1.24 is the CFD
        torus drag of seed 000 §2.1 (another configuration), c_A = 1.5 only honours "lift is
        higher than drag" (§2.2).
    sail_area_m2 : float
        S_P, default 2N/(ηρv³) = 120.9 m² (eq. 1, 1 kW, η = 0.5, 3 m/s); the papers do
        not say whether it is frontal or planform area.
    air_density_kg_m3 : float
        ρ, 1.225 (not stated; ISA sea level).
    gravity_m_s2 : float
        g, 9.80665.
    mast_length_m : float
        10 m (given); only the default estimates use it.
    """

    mass_kg: float = FIG4_MASS_KG
    J_SX_kg_m2: float = _DEFAULT_J_KG_M2
    L_s_m: float = _DEFAULT_LS_M
    lever_OrOc_m: float = 0.0
    lever_OrOs_m: float = FIG4_MAST_LENGTH_M - _DEFAULT_LS_M
    c_A: float = 1.5
    c_W: float = 1.24
    sail_area_m2: float = FIG4_SAIL_AREA_M2
    air_density_kg_m3: float = 1.225
    gravity_m_s2: float = GRAVITY_M_S2
    mast_length_m: float = FIG4_MAST_LENGTH_M

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
                raise ValueError(f"{f.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        for name in ("mass_kg", "J_SX_kg_m2", "sail_area_m2", "air_density_kg_m3",
                     "gravity_m_s2", "mast_length_m"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("L_s_m", "c_W"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")

    @property
    def weight_N(self) -> float:
        """G = m g (N), counted positive; gravity points to −z."""
        return self.mass_kg * self.gravity_m_s2


def dynamic_force_N(body: SeedWorkingBody, v_W_m_s):
    """q S_P = ½ ρ S_P v_W² (N), the factor of D in seed 000 eq. 2.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.

    Returns
    -------
    float or SX/MX
        q S_P in N.
    """
    check_working_body(body)
    if not bk.is_symbolic(v_W_m_s):
        finite_scalar("v_W_m_s", v_W_m_s)
    return 0.5 * body.air_density_kg_m3 * body.sail_area_m2 * v_W_m_s**2


# --- eq. 4 and its consistent counterpart ------------------------------------------------------


def printed_rows(phi, c_A, c_W, lever_c, lever_s):
    """The three rows of seed 000 eq. 4 as printed, unchecked (the body of :func:`seed000_D`).

    Parameters
    ----------
    phi : float, numpy.ndarray or SX/MX
        Tilt φ in rad (an array maps elementwise).
    c_A, c_W : float or SX/MX
        Lift and drag coefficients (dimensionless).
    lever_c, lever_s : float or SX/MX
        Lever arms O_rO_c and O_rO_s in m.

    Returns
    -------
    D1, D2, D3 : float, numpy.ndarray or SX/MX
        Rows 1–2 dimensionless, row 3 in m.
    """
    s, c = bk.sin(phi), bk.cos(phi)
    return c_A * s + c_W * c, c_A * c + c_W * s, c_A * lever_c + c_W * lever_s


def consistent_moment_row(phi, c_A, c_W, lever_c, lever_s):
    """Row 3 of :func:`consistent_D`, unchecked: the aerodynamic moment about S per unit q S_P.

    c_W (O_rO_s cos φ + O_rO_c sin φ) + c_A (O_rO_c cos φ − O_rO_s sin φ), in the φ sense.

    Parameters
    ----------
    phi : float, numpy.ndarray or SX/MX
        Tilt φ in rad (an array maps elementwise).
    c_A, c_W : float or SX/MX
        Lift and drag coefficients (dimensionless).
    lever_c, lever_s : float or SX/MX
        Lever arms O_rO_c and O_rO_s in m.

    Returns
    -------
    float, numpy.ndarray or SX/MX
        The moment row in m.
    """
    # centre of pressure at body-fixed (y', z') = (−O_rO_c, O_rO_s) from S; M_φ = r_z f_y − r_y f_z
    s, c = bk.sin(phi), bk.cos(phi)
    return c_W * (lever_s * c + lever_c * s) + c_A * (lever_c * c - lever_s * s)


def _consistent_rows(phi, c_A, c_W, lever_c, lever_s, axes):
    m3 = consistent_moment_row(phi, c_A, c_W, lever_c, lever_s)
    if axes == "world":
        return c_W, c_A, m3
    s, c = bk.sin(phi), bk.cos(phi)
    return c_W * c - c_A * s, c_W * s + c_A * c, m3


def seed000_D(phi_rad, c_A, c_W, lever_OrOc_m, lever_OrOs_m):
    """Seed 000 eq. 4 as printed (rows 1–2 dimensionless, row 3 in m).

    D = [c_A sin φ + c_W cos φ; c_A cos φ + c_W sin φ; c_A·O_rO_c + c_W·O_rO_s]; scalar φ.

    Parameters
    ----------
    phi_rad : float or SX/MX
        Tilt φ in rad.
    c_A, c_W : float or SX/MX
        Lift and drag coefficients (dimensionless).
    lever_OrOc_m, lever_OrOs_m : float or SX/MX
        Lever arms O_rO_c and O_rO_s in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        D (3).
    """
    phi = scalar_angle("phi_rad", phi_rad)
    return bk.vertcat(*printed_rows(phi, c_A, c_W, lever_OrOc_m, lever_OrOs_m))


def consistent_D(phi_rad, c_A, c_W, lever_OrOc_m, lever_OrOs_m, axes="body"):
    """Consistent counterpart of seed 000 eq. 4 (rows 1–2 dimensionless, row 3 in m), scalar φ.

    Frame: y downwind, z up, φ the mast tilt toward +y; drag c_W along y, lift c_A along z (normal
    to the horizontal wind) — world components (c_W, c_A) for every φ (``axes="world"``).  Body axes
    y' = (cos φ, −sin φ), z' = (sin φ, cos φ) (the mast) give ``axes="body"``:
    [c_W cos φ − c_A sin φ; c_W sin φ + c_A cos φ], the printed D with a minus on c_A sin φ in
    row 1.  Row 3 (either axes): moment in the φ sense about S, per unit q S_P, of the force at the
    body-fixed centre of pressure (y', z') = (−O_rO_c, O_rO_s):
    c_W (O_rO_s cos φ + O_rO_c sin φ) + c_A (O_rO_c cos φ − O_rO_s sin φ); at φ = 0 it equals
    the printed row 3.

    Parameters
    ----------
    phi_rad : float or SX/MX
        Tilt φ in rad.
    c_A, c_W : float or SX/MX
        Lift and drag coefficients (dimensionless).
    lever_OrOc_m, lever_OrOs_m : float or SX/MX
        Lever arms O_rO_c and O_rO_s in m.
    axes : str, optional
        "body" (default) or "world".

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        D (3).
    """
    check_choice("axes", axes, AXES)
    phi = scalar_angle("phi_rad", phi_rad)
    return bk.vertcat(*_consistent_rows(phi, c_A, c_W, lever_OrOc_m, lever_OrOs_m, axes))


# --- eq. 5 and eq. 2 ----------------------------------------------------------------------------


def seed000_F(phi_rad, R_Y_N, R_Z_N, M_R_Nm, G_N, L_s_m):
    """Seed 000 eq. 5 as printed: F = [R_Y; R_Z − G; O1S (R_Y cos φ + R_Z sin φ) + M_R].

    Note: inserted in eq. 2, R_Z − G adds the weight upward (see module note).

    Parameters
    ----------
    phi_rad : float or SX/MX
        Tilt φ in rad.
    R_Y_N, R_Z_N, M_R_Nm : float or SX/MX
        Reactions R_Y, R_Z (N) and M_R (N·m).
    G_N : float or SX/MX
        Weight G in N.
    L_s_m : float or SX/MX
        O1S in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        F (3) in (N, N, N·m).
    """
    phi = scalar_angle("phi_rad", phi_rad)
    return bk.vertcat(R_Y_N, R_Z_N - G_N,
                      L_s_m * (R_Y_N * bk.cos(phi) + R_Z_N * bk.sin(phi)) + M_R_Nm)


def consistent_F(phi_rad, R_Y_N, R_Z_N, M_R_Nm, G_N, L_s_m):
    """Consistent counterpart of eq. 5 with world-axis R and φ-sense M_R (N, N, N·m).

    [R_Y; R_Z + G; −O1S (R_Y cos φ − R_Z sin φ) + M_R].  Row 3 derivation: the platform pushes −R
    at O1, r = S→O1 = −O1S (sin φ, cos φ), M_φ = r_z f_y − r_y f_z = O1S (R_Y cos φ − R_Z sin φ).

    Parameters
    ----------
    phi_rad : float or SX/MX
        Tilt φ in rad.
    R_Y_N, R_Z_N, M_R_Nm : float or SX/MX
        Reactions R_Y, R_Z (N) and M_R (N·m).
    G_N : float or SX/MX
        Weight G in N.
    L_s_m : float or SX/MX
        O1S in m.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        F (3) in (N, N, N·m).
    """
    phi = scalar_angle("phi_rad", phi_rad)
    return bk.vertcat(R_Y_N, R_Z_N + G_N,
                      -L_s_m * (R_Y_N * bk.cos(phi) - R_Z_N * bk.sin(phi)) + M_R_Nm)


def _check_stroke(stroke) -> None:
    if isinstance(stroke, bool) or stroke not in (1, -1):
        raise ValueError(f"stroke must be +1 (forward) or -1 (return), got {stroke!r}")


def seed000_state_derivative(X, R, body: SeedWorkingBody, v_W_m_s, stroke=+1):
    """Seed 000 eq. 2 as printed: Ẋ1 = X2, Ẋ2 = stroke · M⁻¹ [D(X1) q S_P − F(X1)].

    With M⁻¹ of eq. 3, D of eq. 4, F of eq. 5.

    Parameters
    ----------
    X : array_like or SX/MX
        (y_S, z_S, φ, ẏ_S, ż_S, ω) in (m, m, rad, m/s, m/s, rad/s).
    R : array_like or SX/MX
        (R_Y, R_Z, M_R) in (N, N, N·m).
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.
    stroke : int, optional
        +1 forward; −1 the return stroke, "the right side is multiplied by (−1)" (§3.1).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Ẋ (6) in (m/s, m/s, rad/s, m/s², m/s², rad/s²).
    """
    check_working_body(body)
    _check_stroke(stroke)
    x = vector_entries("X", X, 6)
    r = vector_entries("R", R, 3)
    q_s = dynamic_force_N(body, v_W_m_s)
    phi = x[2]
    d = printed_rows(phi, body.c_A, body.c_W, body.lever_OrOc_m, body.lever_OrOs_m)
    f = (r[0], r[1] - body.weight_N,
         body.L_s_m * (r[0] * bk.cos(phi) + r[1] * bk.sin(phi)) + r[2])
    inv = (1.0 / body.mass_kg, 1.0 / body.mass_kg, 1.0 / body.J_SX_kg_m2)
    acc = [stroke * inv[k] * (d[k] * q_s - f[k]) for k in range(3)]
    return bk.vertcat(x[3], x[4], x[5], *acc)


def consistent_state_derivative(X, R, body: SeedWorkingBody, v_W_m_s):
    """Consistent eq. 2: Ẋ2 = M⁻¹ [D_world q S_P − F_consistent].

    R in world axes, M_R in the φ sense (see :func:`consistent_D`, :func:`consistent_F`).  No
    stroke flag: the physics does not change sign on the return stroke, the loads do.

    Parameters
    ----------
    X : array_like or SX/MX
        (y_S, z_S, φ, ẏ_S, ż_S, ω) in (m, m, rad, m/s, m/s, rad/s).
    R : array_like or SX/MX
        (R_Y, R_Z, M_R) in (N, N, N·m).
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        Mean wind v_W in m/s.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Ẋ (6), units as :func:`seed000_state_derivative`.
    """
    check_working_body(body)
    x = vector_entries("X", X, 6)
    r = vector_entries("R", R, 3)
    q_s = dynamic_force_N(body, v_W_m_s)
    phi = x[2]
    d = _consistent_rows(phi, body.c_A, body.c_W, body.lever_OrOc_m, body.lever_OrOs_m, "world")
    f = (r[0], r[1] + body.weight_N,
         -body.L_s_m * (r[0] * bk.cos(phi) - r[1] * bk.sin(phi)) + r[2])
    inv = (1.0 / body.mass_kg, 1.0 / body.mass_kg, 1.0 / body.J_SX_kg_m2)
    return bk.vertcat(x[3], x[4], x[5], *[inv[k] * (d[k] * q_s - f[k]) for k in range(3)])
