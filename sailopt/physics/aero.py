"""Force coefficients of the torus sail: lift c_A (⟂ to the wind) and drag c_W (along it).

Every model follows :class:`AeroModel`: ``coefficients(incidence_rad)`` → ``(c_lift, c_drag)``
on floats, numpy arrays and CasADi symbols, and ``reference_area_kind`` ("planform", "frontal" or
"seed") naming the area the coefficients refer to.  Incidence θ (rad) is the angle between the
wind and the torus mid-plane; positive θ gives positive lift, lift is odd and drag even in θ.
Forces: F = c · ½ ρ A_ref v² (seed 001 eq. 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Protocol, runtime_checkable

import numpy as np

from sailopt import backend as bk

from .inputs import check_fraction, check_positive
from .sail import TorusSail

SEED_CFD_TORUS_CD = 1.24
"""Drag coefficient of a torus of the same volume as a 400 mm ball, 10 m/s, Autodesk Flow Design
(seed 000 §2.1, "c_t").  The seed names no reference area: frontal area assumed.  It is a bluff,
circular-section value (a 2-D cylinder has ≈ 1.2), not that of the aerofoil-section sail."""

SEED_CFD_BALL_CD = 0.44
"""Drag coefficient of the ball D = 400 mm at 10 m/s (seed 000 §2.1, "c_c"), frontal area πD²/4
assumed; consistent with a sphere's 0.4–0.47 at Re 2·10³–2·10⁵."""

FLAT_PLATE_NORMAL_DRAG = 1.2
"""Drag of a flat plate / disc normal to the wind on its own area, ≈ 1.17–1.2 (Hoerner,
Fluid-Dynamic Drag, 1965, ch. 3); the post-stall drag scale C_D ≈ 1.2 sin²θ."""

REFERENCE_AREA_KINDS = ("planform", "frontal", "seed")


@runtime_checkable
class AeroModel(Protocol):
    """What the dynamics needs from an aerodynamic model."""

    reference_area_kind: str

    def coefficients(self, incidence_rad):
        """(c_lift, c_drag) at ``incidence_rad`` on the ``reference_area_kind`` area."""
        ...


def check_reference_area_kind(kind) -> str:
    """``kind`` if it is one of "planform", "frontal", "seed"; ValueError otherwise."""
    if kind not in REFERENCE_AREA_KINDS:
        raise ValueError(f"reference_area_kind must be one of {REFERENCE_AREA_KINDS}, got {kind!r}")
    return kind


def check_incidence(incidence_rad, low_rad=-0.5 * math.pi, high_rad=0.5 * math.pi):
    """Raise ValueError unless a numeric incidence lies in [low_rad, high_rad] (symbols pass).

    Parameters
    ----------
    incidence_rad : float, array_like or SX/MX
        Incidence(s) in rad.
    low_rad, high_rad : float, optional
        The allowed range in rad, default [−π/2, π/2].
    """
    if bk.is_symbolic(incidence_rad):
        return
    arr = np.asarray(incidence_rad, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any((arr < low_rad) | (arr > high_rad)):
        raise ValueError(
            f"incidence_rad must be finite and within [{low_rad:.6g}, {high_rad:.6g}] rad, "
            f"got {incidence_rad!r}"
        )


def helmbold_lift_slope_per_rad(aspect_ratio):
    """Low-aspect-ratio wing lift slope C_Lα = 2π AR / (2 + √(AR² + 4)) (1/rad), Helmbold (1942).

    → 2π for AR → ∞ and πAR/2 (slender wing) for AR → 0; the disc planform AR = 4/π gives 1.830."""
    check_positive("aspect_ratio", aspect_ratio)
    return 2.0 * math.pi * aspect_ratio / (2.0 + bk.sqrt(aspect_ratio**2 + 4.0))


def stall_fraction(incidence_rad, stall_angle_rad, stall_width_rad):
    """Smooth, even stall indicator σ((θ − β_M)/w) + σ((−θ − β_M)/w) ∈ (0, 1) (-).

    ≈ 0 for |θ| ≪ β_M, ½ at |θ| = β_M, → 1 beyond; C^∞, the sum of two logistic steps so it is
    exactly even in θ and stays below 1 (their arguments sum to −2β_M/w < 0)."""
    return (bk.sigmoid(incidence_rad - stall_angle_rad, stall_width_rad)
            + bk.sigmoid(-incidence_rad - stall_angle_rad, stall_width_rad))


@dataclass(frozen=True)
class RingWingAero:
    """Smooth (C^∞) lift/drag model of the torus as a low-aspect-ratio ring wing, planform area.

    Attached flow (lifting line with Helmbold's slope): C_L,a = C_Lα θ, C_D,a = C_D0 + C_L,a²/(π e
    AR).  Separated flow (flat-plate shape): C_L,s = f · C_Lα β_M · sin 2θ / sin 2β_M (the fraction
    f of the attached peak at β_M, falling to 0 at 90°), C_D,s = C_D0 + ΔC_D,base + C_D,90 sin²θ.
    Blend: C = (1 − s) C_a + s C_s with s = :func:`stall_fraction`.  Defaults: disc planform AR,
    C_D0 = 0.05 (thick section at low Re, physics.md gives 0.01–0.05), e = 0.8, β_M = 10° (seed 000
    §3.1), w = 0.02 rad, f = 0.4, ΔC_D,base = 0.1, C_D,90 = 1.2: placeholders until fitted to the
    tunnel data (seed 000 Fig. 2).  Valid for |θ| ≤ 90°.

    Any field may be a CasADi symbol (the design NLP's aspect ratio and stall angle follow its
    D, d, h); :meth:`coefficients` then returns CasADi expressions and only numeric fields are
    validated."""

    aspect_ratio: float = 4.0 / math.pi
    zero_lift_drag_coefficient: float = 0.05
    oswald_efficiency: float = 0.8
    stall_angle_rad: float = math.radians(10.0)
    stall_width_rad: float = 0.02
    post_stall_lift_fraction: float = 0.4
    post_stall_base_drag_coefficient: float = 0.1
    normal_drag_coefficient: float = FLAT_PLATE_NORMAL_DRAG
    reference_area_kind: str = "planform"

    def __post_init__(self):
        if self.symbolic:  # an NLP's design variables: only numbers are validated
            check_reference_area_kind(self.reference_area_kind)
            return
        for name in ("aspect_ratio", "oswald_efficiency", "stall_width_rad",
                     "normal_drag_coefficient"):
            check_positive(name, getattr(self, name))
        for name in ("zero_lift_drag_coefficient", "post_stall_base_drag_coefficient"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        check_fraction("oswald_efficiency", self.oswald_efficiency, open_high=False)
        check_fraction("post_stall_lift_fraction", self.post_stall_lift_fraction,
                        open_low=False, open_high=False)
        if not (np.isfinite(self.stall_angle_rad) and 0.0 < self.stall_angle_rad < 0.25 * math.pi):
            raise ValueError(f"stall_angle_rad must lie in (0, π/4), got {self.stall_angle_rad!r}")
        check_reference_area_kind(self.reference_area_kind)

    @classmethod
    def for_sail(cls, sail: TorusSail, **overrides) -> RingWingAero:
        """The model with the sail's own aspect ratio D²/planform and breakdown angle β_M as its
        stall angle (seed 001 §3); other parameters default or from ``overrides``."""
        if not isinstance(sail, TorusSail):
            raise ValueError(f"sail must be a TorusSail, got {sail!r}")
        params = {"aspect_ratio": sail.aspect_ratio, "stall_angle_rad": sail.breakdown_angle_rad}
        return cls(**(params | overrides))

    @property
    def symbolic(self) -> bool:
        """True when any field is a CasADi symbol."""
        return bk.is_symbolic(*(getattr(self, f) for f in self.__dataclass_fields__))

    @property
    def lift_slope_per_rad(self):
        """Helmbold's lift slope C_Lα (1/rad) at the model's aspect ratio."""
        return helmbold_lift_slope_per_rad(self.aspect_ratio)

    def coefficients(self, incidence_rad):
        """(c_lift, c_drag) on the planform area at ``incidence_rad`` (rad, |θ| ≤ π/2)."""
        check_incidence(incidence_rad)
        symbolic = self.symbolic
        # a numeric incidence stays a float beside symbolic fields (a numpy array would turn
        # the CasADi products into object arrays)
        theta = incidence_rad if bk.is_symbolic(incidence_rad) or symbolic else np.asarray(
            incidence_rad, dtype=float)
        slope = self.lift_slope_per_rad
        beta = self.stall_angle_rad
        cd0 = self.zero_lift_drag_coefficient
        s = stall_fraction(theta, beta, self.stall_width_rad)
        lift_attached = slope * theta
        drag_attached = cd0 + lift_attached**2 / (math.pi * self.oswald_efficiency
                                                  * self.aspect_ratio)
        sin_2beta = bk.sin(2.0 * beta) if bk.is_symbolic(beta) else math.sin(2.0 * beta)
        lift_peak = self.post_stall_lift_fraction * slope * beta / sin_2beta
        lift_separated = lift_peak * bk.sin(2.0 * theta)
        drag_separated = (cd0 + self.post_stall_base_drag_coefficient
                          + self.normal_drag_coefficient * bk.sin(theta) ** 2)
        c_lift = (1.0 - s) * lift_attached + s * lift_separated
        c_drag = (1.0 - s) * drag_attached + s * drag_separated
        return c_lift, c_drag


# --- the model fitted to published measurements (issue 19) ---------------------------------------

STALL_MODELS = ("data", "seed")
"""Stall models of :meth:`FittedRingWingAero.for_geometry`: "data" (stall onset where the
circular-planform measurements allow it, :data:`DATA_STALL_ANGLE_RAD`) or "seed" (the seeds'
geometric flow-breakdown angle β_M = atan(h / (2(r + s))), seed 001 §3)."""

VORTEX_LIFT_SMOOTHING = 1e-3
"""Width (-, in units of sin θ) of the smooth |sin θ| in the vortex-lift term, so that the model is
C^∞ at θ = 0 (error in |sin θ| at most 1e-3).  A numerical choice, not a physical constant."""

HOERNER_DISC_NORMAL_DRAG = 1.17
"""Drag of a thin circular disc normal to the flow on its own area (Hoerner, Fluid-Dynamic Drag,
1965, ch. 3; shipped as ``sailopt/data/aero/hoerner_1965_disc_normal.csv``)."""

DATA_STALL_ANGLE_RAD = math.radians(45.0)
"""Stall onset β_s (s = ½) of the data stall model, 45°: a named ASSUMPTION beyond the data.  The
highest incidence at which circular-planform lift was found measured is 30° (Potts & Crowther 2002,
via Hummel 2003), where the disc wing's lift is still rising on its attached branch (c_L = 1.675).
45° with the stall width :data:`SAIL_STALL_WIDTH_RAD` leaves those data untouched (s(30°) = 0.005)
and the disc fit is made with it (at 40° the fit's worst lift error grows from 0.047 to 0.064).
No data set found locates the stall of a circular planform, only bounds it from below (ring wings
of AR 1-1.5 stall at 26-29°, Fletcher 1957); for tilts up to 20° the choice changes nothing
(s(20°) < 1e-3)."""

SAIL_STALL_WIDTH_RAD = 0.05
"""Width w of the stall transition (rad, ≈ 3°) of the sail's fitted model: a named ASSUMPTION.  The
circular-planform data show no stall, so they cannot fix it; the ring-wing fits scatter from 0.005
to 0.31 rad.  0.05 rad keeps s below 2e-5 up to 10° with the data stall angle."""

FITTED_CONSTANTS = MappingProxyType({
    # fitted by sailopt.physics.aero_data.fit(<name>) from the shipped CSVs with the free/fixed
    # parameters of aero_data.FIT_SPECS[<name>]; tests/unit/test_aero_fit.py re-fits and compares.
    # Angles in rad.  A value equal to its bound (0 drag, e = 1, C_N,90 = 3, w = 0.005 rad) is a
    # bound-active fit: the data do not determine it there.
    "potts_crowther_2002_frisbee": MappingProxyType({
        "lift_slope_factor": 1.21353, "vortex_lift_coefficient": 3.134,
        "zero_lift_drag_coefficient": 0.103695, "oswald_efficiency": 0.835571,
        "zero_lift_incidence_rad": -0.0728553}),
    "hoerner_1965_disc_normal": MappingProxyType({"normal_force_coefficient": 1.17}),
    "fletcher_1957_ring_ar0p33": MappingProxyType({
        "lift_slope_factor": 1.50935, "vortex_lift_coefficient": 0.0,
        "zero_lift_drag_coefficient": 0.00237861, "oswald_efficiency": 1.0,
        "normal_force_coefficient": 3.0, "stall_angle_rad": 0.921483,
        "stall_width_rad": 0.311166}),
    "fletcher_1957_ring_ar0p67": MappingProxyType({
        "lift_slope_factor": 1.70327, "vortex_lift_coefficient": 0.791368,
        "zero_lift_drag_coefficient": 0.0, "oswald_efficiency": 1.0,
        "normal_force_coefficient": 1.87307, "stall_angle_rad": 0.532,
        "stall_width_rad": 0.005}),
    "fletcher_1957_ring_ar1p0": MappingProxyType({
        "lift_slope_factor": 1.75731, "vortex_lift_coefficient": 0.855527,
        "zero_lift_drag_coefficient": 0.00823371, "oswald_efficiency": 1.0,
        "normal_force_coefficient": 2.1154, "stall_angle_rad": 0.503408,
        "stall_width_rad": 0.005}),
    "fletcher_1957_ring_ar1p5": MappingProxyType({
        "lift_slope_factor": 1.73617, "vortex_lift_coefficient": 1.28612,
        "zero_lift_drag_coefficient": 0.0, "oswald_efficiency": 1.0,
        "normal_force_coefficient": 2.11744, "stall_angle_rad": 0.449991,
        "stall_width_rad": 0.0395388}),
    "fletcher_1957_ring_ar3p0": MappingProxyType({
        "lift_slope_factor": 1.58234, "vortex_lift_coefficient": 2.72929,
        "zero_lift_drag_coefficient": 0.0213938, "oswald_efficiency": 1.0,
        "normal_force_coefficient": 2.55129, "stall_angle_rad": 0.353539,
        "stall_width_rad": 0.0521173}),
})
"""Constants of :class:`FittedRingWingAero` fitted (scipy.optimize.least_squares) to each shipped
data set; the fit specification of each (free and fixed parameters) is
:data:`sailopt.physics.aero_data.FIT_SPECS`."""


@dataclass(frozen=True)
class FittedRingWingAero:
    """Smooth (C^∞) lift/drag model of a low-aspect-ratio circular wing, fitted to measurements.

    With θ_e = θ − α_0 (α_0 the zero-lift incidence; 0 for the torus's symmetric section):

    - attached flow, Polhamus' leading-edge-suction analogy (NASA TN D-3767, 1966) with the
      potential-flow constant K_p = k_L · C_Lα(AR) (Helmbold's slope, :func:`helmbold_lift_slope_per_rad`,
      scaled by the fitted factor k_L) and the vortex-lift constant K_v of the low-AR edge vortices:
      C_L,a = K_p sin θ_e cos² θ_e + K_v sin θ_e |sin θ_e| cos θ_e,
      C_D,a = C_D0 + C_L,a² / (π e AR);
    - separated flow, a flat plate's normal force C_N = C_N,90 sin θ_e normal to the wing plus the
      zero-lift (skin) drag along it: C_L,s = C_N,90 sin θ_e cos θ_e,
      C_D,s = C_D0 cos² θ_e + C_N,90 sin² θ_e (so C_D = C_N,90 at 90°, Hoerner's disc);
    - blend C = (1 − s) C_a + s C_s with s = :func:`stall_fraction` (θ_e, β_s, w).

    Lift is odd and drag even in θ_e.  Every constant is either fitted (:data:`FITTED_CONSTANTS`, by
    :func:`sailopt.physics.aero_data.fit`) or a named assumption; the defaults are the sail's: the
    disc-wing fit for the attached branch, :data:`HOERNER_DISC_NORMAL_DRAG` after stall and the
    data stall model.  Coefficients on the planform area; valid for |θ| ≤ 90°.  Any field may be a
    CasADi symbol; :meth:`coefficients` then returns CasADi expressions."""

    aspect_ratio: object = 4.0 / math.pi
    stall_angle_rad: object = DATA_STALL_ANGLE_RAD
    stall_width_rad: object = SAIL_STALL_WIDTH_RAD
    lift_slope_factor: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"]["lift_slope_factor"]
    vortex_lift_coefficient: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"][
        "vortex_lift_coefficient"]
    zero_lift_drag_coefficient: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"][
        "zero_lift_drag_coefficient"]
    oswald_efficiency: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"]["oswald_efficiency"]
    normal_force_coefficient: object = HOERNER_DISC_NORMAL_DRAG
    zero_lift_incidence_rad: object = 0.0
    reference_area_kind: str = "planform"

    def __post_init__(self):
        check_reference_area_kind(self.reference_area_kind)
        if self.symbolic:  # an NLP's design variables: only numbers are validated
            return
        for name in ("aspect_ratio", "oswald_efficiency", "stall_width_rad", "lift_slope_factor",
                     "normal_force_coefficient"):
            check_positive(name, getattr(self, name))
        for name in ("zero_lift_drag_coefficient", "vortex_lift_coefficient"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        check_fraction("oswald_efficiency", self.oswald_efficiency, open_high=False)
        if not (np.isfinite(self.stall_angle_rad) and 0.0 < self.stall_angle_rad < 0.5 * math.pi):
            raise ValueError(f"stall_angle_rad must lie in (0, π/2), got {self.stall_angle_rad!r}")
        if not (np.isfinite(self.zero_lift_incidence_rad)
                and abs(self.zero_lift_incidence_rad) < 0.25 * math.pi):
            raise ValueError("zero_lift_incidence_rad must lie in (-π/4, π/4), got "
                             f"{self.zero_lift_incidence_rad!r}")

    @classmethod
    def for_geometry(cls, outer_diameter_m, inner_diameter_m, section_height_m,
                     stall_model: str = "data", crest_position=0.3,
                     **overrides) -> FittedRingWingAero:
        """The fitted model of a torus sail of outer/inner diameter D, d and section height h (m).

        Parameters
        ----------
        outer_diameter_m, inner_diameter_m, section_height_m : float or CasADi symbol
            D, d, h (m); the aspect ratio is D² / (π/4 (D² − d²)) (-).
        stall_model : {"data", "seed"}
            "data": stall onset at :data:`DATA_STALL_ANGLE_RAD`; "seed": at the seeds' geometric
            β_M = atan(h / (2(d/2 + s))) (rad), s the inner edge → crest distance.
        crest_position : float
            Crest position from the outer edge as a fraction of the chord (-), for β_M only.
        **overrides
            Any other field.

        Returns
        -------
        FittedRingWingAero
            Coefficients on the planform area π/4 (D² − d²) (m²)."""
        from . import sail as sailmod

        if stall_model not in STALL_MODELS:
            raise ValueError(f"stall_model must be one of {STALL_MODELS}, got {stall_model!r}")
        params = {"aspect_ratio": sailmod.aspect_ratio(outer_diameter_m, inner_diameter_m)}
        if stall_model == "seed":
            params["stall_angle_rad"] = sailmod.breakdown_angle_rad(
                section_height_m, 0.5 * inner_diameter_m,
                sailmod.crest_offset_m(outer_diameter_m, inner_diameter_m, crest_position))
        else:
            sailmod.thickness_ratio(outer_diameter_m, inner_diameter_m, section_height_m)
        return cls(**(params | overrides))

    @property
    def symbolic(self) -> bool:
        """True when any field is a CasADi symbol."""
        return bk.is_symbolic(*(getattr(self, f) for f in self.__dataclass_fields__))

    @property
    def lift_slope_per_rad(self):
        """Attached-flow lift slope at zero lift, K_p = k_L · C_Lα,Helmbold(AR) (1/rad)."""
        return self.lift_slope_factor * helmbold_lift_slope_per_rad(self.aspect_ratio)

    def coefficients(self, incidence_rad):
        """(c_lift, c_drag) on the planform area at ``incidence_rad`` (rad, |θ| ≤ π/2)."""
        check_incidence(incidence_rad)
        symbolic = self.symbolic
        theta = incidence_rad if bk.is_symbolic(incidence_rad) or symbolic else np.asarray(
            incidence_rad, dtype=float)
        theta_e = theta - self.zero_lift_incidence_rad
        sin_t = bk.sin(theta_e)
        cos_t = bk.cos(theta_e)
        abs_sin = bk.smooth_abs(sin_t, VORTEX_LIFT_SMOOTHING)
        lift_attached = (self.lift_slope_per_rad * sin_t * cos_t**2
                         + self.vortex_lift_coefficient * sin_t * abs_sin * cos_t)
        drag_attached = (self.zero_lift_drag_coefficient
                         + lift_attached**2 / (math.pi * self.oswald_efficiency * self.aspect_ratio))
        lift_separated = self.normal_force_coefficient * sin_t * cos_t
        drag_separated = (self.zero_lift_drag_coefficient * cos_t**2
                          + self.normal_force_coefficient * sin_t**2)
        s = stall_fraction(theta_e, self.stall_angle_rad, self.stall_width_rad)
        c_lift = (1.0 - s) * lift_attached + s * lift_separated
        c_drag = (1.0 - s) * drag_attached + s * drag_separated
        return c_lift, c_drag


FITTED_AERO_CONSTANTS = ("lift_slope_factor", "vortex_lift_coefficient",
                         "zero_lift_drag_coefficient", "oswald_efficiency",
                         "normal_force_coefficient", "data_stall_angle_rad", "stall_width_rad")
"""The constants of :class:`FittedAeroConstants` (the fitted model's constants a design depends on,
each a possible CasADi parameter of the design NLP: its parametric sensitivities)."""

FITTED_AERO_UNITS = MappingProxyType({"lift_slope_factor": "-", "vortex_lift_coefficient": "-",
                                      "zero_lift_drag_coefficient": "-", "oswald_efficiency": "-",
                                      "normal_force_coefficient": "-",
                                      "data_stall_angle_rad": "rad", "stall_width_rad": "rad"})


@dataclass(frozen=True)
class FittedAeroConstants:
    """The constants of the sail's fitted model (:class:`FittedRingWingAero`) that do not follow
    from the design's geometry: lift-slope factor k_L (-), vortex-lift constant K_v (-), zero-lift
    drag C_D0 (-), span efficiency e (-), post-stall normal force C_N,90 (-), the data stall
    model's onset β_s (rad) and the stall width w (rad). Defaults: the disc-wing fit
    (:data:`FITTED_CONSTANTS` ``potts_crowther_2002_frisbee``), Hoerner's disc and the named
    assumptions :data:`DATA_STALL_ANGLE_RAD`, :data:`SAIL_STALL_WIDTH_RAD`. Any field may be a
    CasADi symbol (the design NLP's parametric sensitivities); numbers are validated."""

    lift_slope_factor: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"]["lift_slope_factor"]
    vortex_lift_coefficient: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"][
        "vortex_lift_coefficient"]
    zero_lift_drag_coefficient: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"][
        "zero_lift_drag_coefficient"]
    oswald_efficiency: object = FITTED_CONSTANTS["potts_crowther_2002_frisbee"]["oswald_efficiency"]
    normal_force_coefficient: object = HOERNER_DISC_NORMAL_DRAG
    data_stall_angle_rad: object = DATA_STALL_ANGLE_RAD
    stall_width_rad: object = SAIL_STALL_WIDTH_RAD

    def __post_init__(self):
        if self.symbolic:
            return
        # the model's own checks, at a valid geometry (the disc planform)
        self.model(4.0 / math.pi, self.data_stall_angle_rad)

    @property
    def symbolic(self) -> bool:
        """True when any constant is a CasADi symbol."""
        return bk.is_symbolic(*(getattr(self, f) for f in FITTED_AERO_CONSTANTS))

    def values(self) -> dict:
        """Name → value of every constant (:data:`FITTED_AERO_CONSTANTS` order)."""
        return {name: getattr(self, name) for name in FITTED_AERO_CONSTANTS}

    def model(self, aspect_ratio, stall_angle_rad) -> FittedRingWingAero:
        """The fitted model at an aspect ratio (-) and stall angle (rad), numbers or symbols."""
        return FittedRingWingAero(
            aspect_ratio=aspect_ratio, stall_angle_rad=stall_angle_rad,
            stall_width_rad=self.stall_width_rad, lift_slope_factor=self.lift_slope_factor,
            vortex_lift_coefficient=self.vortex_lift_coefficient,
            zero_lift_drag_coefficient=self.zero_lift_drag_coefficient,
            oswald_efficiency=self.oswald_efficiency,
            normal_force_coefficient=self.normal_force_coefficient)


def fitted_ring_wing(aspect_ratio, stall_angle_rad) -> FittedRingWingAero:
    """The fitted model at an aspect ratio (-) and stall angle (rad), either possibly symbols: the
    drop-in for ``ModelConstants.ring_wing(aspect_ratio, stall_angle_rad)``.

    Parameters
    ----------
    aspect_ratio : float or CasADi symbol
        D² / planform area (-).
    stall_angle_rad : float or CasADi symbol
        Stall onset (rad): :data:`DATA_STALL_ANGLE_RAD` (data) or β_M (seeds).

    Returns
    -------
    FittedRingWingAero
        The sail's fitted constants (:data:`FITTED_CONSTANTS`) at that geometry."""
    return FittedRingWingAero(aspect_ratio=aspect_ratio, stall_angle_rad=stall_angle_rad)


@dataclass(frozen=True)
class SeedConstantAero:
    """The seeds' constant coefficients c_A (lift) and c_W (drag) (seed 000 eq. 4, seed 001 eq. 1),
    on the seeds' area S_P, whose kind the papers do not state (``reference="seed"``).  The papers
    give no values (Fig. 2 of seed 000 shows forces only), so both are the study's assumptions."""

    c_A: float
    c_W: float
    reference: str = "seed"

    def __post_init__(self):
        if not np.isfinite(self.c_A):
            raise ValueError(f"c_A must be finite, got {self.c_A!r}")
        if not (np.isfinite(self.c_W) and self.c_W >= 0.0):
            raise ValueError(f"c_W must be finite and >= 0, got {self.c_W!r}")
        check_reference_area_kind(self.reference)

    @property
    def reference_area_kind(self) -> str:
        return self.reference

    def coefficients(self, incidence_rad):
        """(c_A, c_W), independent of the incidence and shaped like it (symbols stay symbols)."""
        if bk.is_symbolic(incidence_rad):
            zero = 0.0 * incidence_rad
            return zero + self.c_A, zero + self.c_W
        check_incidence(incidence_rad, -math.pi, math.pi)
        shape = np.shape(incidence_rad)
        if shape == ():
            return float(self.c_A), float(self.c_W)
        return np.full(shape, float(self.c_A)), np.full(shape, float(self.c_W))
