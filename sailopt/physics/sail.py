"""Torus sail: geometry, seed sizing and the flow-breakdown angle.

The sail is a torus of revolution about a vertical axis (at zero mast tilt) whose meridian section
is an aerofoil-like shape: radial chord c = (D − d)/2 from the outer edge (the aerofoil's leading
edge) to the inner edge, height (maximum thickness) h at the *crest*, a fraction
``crest_position`` of c from the outer edge.  Plain functions take (D, d, h, ...) and evaluate on
floats, numpy arrays and CasADi symbols, so an NLP can use D, d, h as decision variables;
:class:`TorusSail` is the validated float view.  Sources: seed 000 = Sholanov et al. 2020 (IJRER),
seed 001 = Sholanov et al. 2018 (EAI Energy Web).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from sailopt import backend as bk
from sailopt.physics.inputs import check_fraction, check_positive, finite_values

# NACA 4-digit thickness envelope y_t/t = 5(0.2969√x − 0.1260x − 0.3516x² + 0.2843x³ − 0.1015x⁴)
# (Abbott & von Doenhoff 1959, eq. 6.2); its maximum lies at x ≈ 0.30, the default crest.
_NACA4 = (0.2969, -0.1260, -0.3516, 0.2843, -0.1015)


def _naca4_area_fraction(x_end: float) -> float:
    """Area of the closed NACA 4-digit section from the leading edge to x_end, over t·c."""
    a0, a1, a2, a3, a4 = _NACA4
    prim = (a0 * 2 / 3 * x_end**1.5 + a1 * x_end**2 / 2 + a2 * x_end**3 / 3 + a3 * x_end**4 / 4
            + a4 * x_end**5 / 5)
    return 10.0 * prim  # 2 surfaces × 5 t


NACA4_SECTION_AREA_FACTOR = _naca4_area_fraction(1.0)
"""Section area / (chord·thickness) of a NACA 4-digit section = 0.6851 (closed-form integral of the
thickness envelope); the default ``section_area_factor`` of an aerofoil-like sail section."""

NACA4_NOSE_FILL_FACTOR = _naca4_area_fraction(0.3) / 0.3
"""Area of the NACA 4-digit section between leading edge and crest (x = 0.3) over (0.3 c · t)
= 0.8072; the default ``nose_fill_factor`` (it sets the frontal silhouette beyond the crest)."""

AREA_KINDS = ("frontal", "planform")


# --- validation (skipped for CasADi symbols, which carry no value) ----------------------------


def _check_diameters(outer_diameter_m, inner_diameter_m):
    if bk.is_symbolic(outer_diameter_m, inner_diameter_m):
        return
    outer = finite_values("outer_diameter_m", outer_diameter_m)
    inner = finite_values("inner_diameter_m", inner_diameter_m)
    if np.any(inner < 0.0):
        raise ValueError(f"inner_diameter_m must be >= 0, got {inner_diameter_m!r}")
    if np.any(outer <= inner):
        raise ValueError(
            f"outer_diameter_m must exceed inner_diameter_m, got outer_diameter_m="
            f"{outer_diameter_m!r}, inner_diameter_m={inner_diameter_m!r}"
        )


# --- geometry as plain functions --------------------------------------------------------------


def radial_chord_m(outer_diameter_m, inner_diameter_m):
    """Radial chord of the meridian section c = (D − d)/2 (m).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.

    Returns
    -------
    float, array or SX/MX
        c in m.
    """
    _check_diameters(outer_diameter_m, inner_diameter_m)
    return 0.5 * (outer_diameter_m - inner_diameter_m)


def mean_radius_m(outer_diameter_m, inner_diameter_m):
    """Mid-chord radius R_c = (D + d)/4 (m): the radius of the section's mid-chord circle.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.

    Returns
    -------
    float, array or SX/MX
        R_c in m.
    """
    _check_diameters(outer_diameter_m, inner_diameter_m)
    return 0.25 * (outer_diameter_m + inner_diameter_m)


def planform_area_m2(outer_diameter_m, inner_diameter_m):
    """Annulus seen along the torus axis, π/4 (D² − d²) (m²); a disc (d = 0) gives πD²/4.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.

    Returns
    -------
    float, array or SX/MX
        The planform area in m².
    """
    _check_diameters(outer_diameter_m, inner_diameter_m)
    return 0.25 * math.pi * (outer_diameter_m**2 - inner_diameter_m**2)


def aspect_ratio(outer_diameter_m, inner_diameter_m):
    """Ring-wing aspect ratio AR = span² / planform area = D² / (π/4 (D² − d²)) (-); disc: 4/π.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.

    Returns
    -------
    float, array or SX/MX
        AR (dimensionless).
    """
    return outer_diameter_m**2 / planform_area_m2(outer_diameter_m, inner_diameter_m)


def thickness_ratio(outer_diameter_m, inner_diameter_m, section_height_m):
    """Section thickness ratio h/c (-); the seeds' 500 mm tunnel torus has 0.07/0.187 ≈ 0.37.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.

    Returns
    -------
    float, array or SX/MX
        h/c (dimensionless).
    """
    check_positive("section_height_m", section_height_m)
    return section_height_m / radial_chord_m(outer_diameter_m, inner_diameter_m)


def section_area_m2(outer_diameter_m, inner_diameter_m, section_height_m,
                    section_area_factor=NACA4_SECTION_AREA_FACTOR):
    """Meridian section area A_s = k_A · c · h (m²); k_A = π/4 for an ellipse/circle, 0.685 NACA.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.
    section_area_factor : float, optional
        k_A = A_s/(c·h) (default 0.685, NACA 4-digit).

    Returns
    -------
    float, array or SX/MX
        A_s in m².
    """
    check_positive("section_height_m", section_height_m)
    check_fraction("section_area_factor", section_area_factor, open_high=False)
    return section_area_factor * radial_chord_m(outer_diameter_m, inner_diameter_m) \
        * section_height_m


def section_perimeter_m(outer_diameter_m, inner_diameter_m, section_height_m):
    """Meridian section perimeter estimated as that of the ellipse with axes c and h (m).

    Ramanujan's ellipse formula P = π[3(a + b) − √((3a + b)(a + 3b))], a = c/2, b = h/2: exact for a
    circle, → 2c for a thin section, and within 1.5 % of a NACA 4-digit section up to 37 % thick
    (checked numerically in the tests).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.

    Returns
    -------
    float, array or SX/MX
        P in m.
    """
    check_positive("section_height_m", section_height_m)
    a = 0.5 * radial_chord_m(outer_diameter_m, inner_diameter_m)
    b = 0.5 * section_height_m
    return math.pi * (3.0 * (a + b) - bk.sqrt((3.0 * a + b) * (a + 3.0 * b)))


def torus_volume_m3(outer_diameter_m, inner_diameter_m, section_height_m,
                    section_area_factor=NACA4_SECTION_AREA_FACTOR):
    """Enclosed volume by Pappus, V = 2π R_c A_s (m³), with R_c the mid-chord radius.

    Pappus needs the radius of the section's area centroid; R_c is exact for a section symmetric
    about mid-chord (ellipse, circle: V = 2π² R r²).  A NACA-like section has its centroid at
    0.42 c from the outer edge, so at the tunnel proportions this underestimates V by ≈ 10 %.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.
    section_area_factor : float, optional
        k_A = A_s/(c·h) (default 0.685, NACA 4-digit).

    Returns
    -------
    float, array or SX/MX
        V in m³.
    """
    return (2.0 * math.pi * mean_radius_m(outer_diameter_m, inner_diameter_m)
            * section_area_m2(outer_diameter_m, inner_diameter_m, section_height_m,
                              section_area_factor))


def wetted_area_m2(outer_diameter_m, inner_diameter_m, section_height_m):
    """Shell (skin) area by Pappus, 2π R_c × section perimeter (m²); the fabric/foam surface.

    Same centroid caveat as :func:`torus_volume_m3`; exact (4π² R r) for a circular section.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.

    Returns
    -------
    float, array or SX/MX
        The wetted area in m².
    """
    return (2.0 * math.pi * mean_radius_m(outer_diameter_m, inner_diameter_m)
            * section_perimeter_m(outer_diameter_m, inner_diameter_m, section_height_m))


def frontal_area_m2(outer_diameter_m, inner_diameter_m, section_height_m, crest_position=0.3,
                    nose_fill_factor=NACA4_NOSE_FILL_FACTOR):
    """Silhouette area seen along a horizontal wind at zero tilt (m²).

    Derivation: at lateral offset y the line of sight crosses every radius ρ ≥ |y|, so the
    silhouette's height there is the largest section thickness over ρ ≥ |y|.  For |y| up to the
    crest radius ρ_k = D/2 − x_k (x_k = crest_position·c) that is h; beyond it the thickness falls
    monotonically to the outer edge, and ∫ t dρ over the nose is the nose area φ_n·x_k·h.  Hence
    A_F = h (D − 2 x_k) + 2 φ_n x_k h, independent of the hole (the crest ring hides it).  Assumes
    both section surfaces fall monotonically from the crest to the outer edge; a circular section
    (x_k = c/2, φ_n = π/4) gives 4Rr + πr², the exact circle-torus silhouette.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    section_height_m : float, array or SX/MX
        Section height (maximum thickness) h in m.
    crest_position : float, optional
        Crest's distance from the outer edge as a fraction of c (default 0.3).
    nose_fill_factor : float, optional
        φ_n, nose area over (x_k·h) (default 0.807, NACA 4-digit).

    Returns
    -------
    float, array or SX/MX
        A_F in m².
    """
    check_positive("section_height_m", section_height_m)
    check_fraction("crest_position", crest_position)
    check_fraction("nose_fill_factor", nose_fill_factor, open_high=False)
    nose_m = crest_position * radial_chord_m(outer_diameter_m, inner_diameter_m)
    return section_height_m * (outer_diameter_m - 2.0 * nose_m * (1.0 - nose_fill_factor))


def crest_offset_m(outer_diameter_m, inner_diameter_m, crest_position=0.3):
    """Radial distance from the inner edge to the crest, s = (1 − crest_position)·c (m).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float, array or SX/MX
        Outer diameter D and inner (hole) diameter d in m, D > d ≥ 0.
    crest_position : float, optional
        Crest's distance from the outer edge as a fraction of c (default 0.3).

    Returns
    -------
    float, array or SX/MX
        s in m.
    """
    check_fraction("crest_position", crest_position)
    return (1.0 - crest_position) * radial_chord_m(outer_diameter_m, inner_diameter_m)


def breakdown_angle_rad(section_height_m, inner_radius_m, crest_offset_m):
    """Flow-breakdown tilt β_M = arctan[h_P / (2(r + s))] (seed 001 §3) (rad).

    Derivation: tilting the torus by β, the straight streamline through the hole that grazes the
    windward crest on its upper side and the leeward crest on its lower side spans 2(r + s)
    horizontally (crest to crest through the axis) and h_P vertically; at larger tilt the wind
    passes through the hole.  r = d/2, s = inner edge → crest.  The 500 mm tunnel torus gives
    10.2°, matching the seeds' β ≈ ±10° (seed 000 §3.1).

    Parameters
    ----------
    section_height_m, inner_radius_m, crest_offset_m : float, array or SX/MX
        h_P, r = d/2 and s, in m.

    Returns
    -------
    float, array or SX/MX
        β_M in rad.
    """
    check_positive("section_height_m", section_height_m)
    check_positive("crest_offset_m", crest_offset_m)
    if not bk.is_symbolic(inner_radius_m) and np.any(finite_values("inner_radius_m",
                                                             inner_radius_m) < 0.0):
        raise ValueError(f"inner_radius_m must be >= 0, got {inner_radius_m!r}")
    return bk.arctan(section_height_m / (2.0 * (inner_radius_m + crest_offset_m)))


# --- sizing (seed 000 eq. 1, seed 001 eq. 2) ---------------------------------------------------


def sail_area_seed_m2(power_W, efficiency, air_density_kg_m3, wind_speed_m_s):
    """Seeds' sail area S = 2N/(η ρ v³) (m²), seed 000 eq. 1 / seed 001 eq. 2.

    Seed 001 calls S "the area of the frontal surface".  It sets the wind power through S to N/η,
    so η is a power coefficient on S; η > 16/27 would exceed Betz (see physics.limits).

    Parameters
    ----------
    power_W : float, array or SX/MX
        Power N in W.
    efficiency : float, array or SX/MX
        η (dimensionless, in (0, 1]).
    air_density_kg_m3, wind_speed_m_s : float, array or SX/MX
        ρ in kg/m³ and v in m/s.

    Returns
    -------
    float, array or SX/MX
        S in m².
    """
    check_positive("power_W", power_W)
    check_fraction("efficiency", efficiency, open_high=False)
    check_positive("air_density_kg_m3", air_density_kg_m3)
    check_positive("wind_speed_m_s", wind_speed_m_s)
    return 2.0 * power_W / (efficiency * air_density_kg_m3 * wind_speed_m_s**3)


# --- the validated float view -----------------------------------------------------------------


@dataclass(frozen=True)
class TorusSail:
    """One torus sail (all lengths in m).

    ``h = c`` with crest 0.5 and both factors π/4 is the circular-section torus.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m, section_height_m : float
        D, d and h in m (D > d ≥ 0, h ≤ c).
    crest_position : float, optional
        Chordwise position of the maximum thickness from the OUTER edge, as a fraction of c
        (NACA 4-digit: 0.30).
    section_area_factor : float, optional
        A_s/(c·h), default 0.685 from the NACA 4-digit envelope (ellipse π/4).
    nose_fill_factor : float, optional
        Area between outer edge and crest over (x_k·h), default 0.807 (NACA 4-digit); it only
        enters the frontal area.
    """

    outer_diameter_m: float
    inner_diameter_m: float
    section_height_m: float
    crest_position: float = 0.3
    section_area_factor: float = NACA4_SECTION_AREA_FACTOR
    nose_fill_factor: float = NACA4_NOSE_FILL_FACTOR

    def __post_init__(self):
        for name in ("outer_diameter_m", "inner_diameter_m", "section_height_m", "crest_position",
                     "section_area_factor", "nose_fill_factor"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
                raise ValueError(f"{name} must be a real number, got {value!r}")
            object.__setattr__(self, name, float(value))
        _check_diameters(self.outer_diameter_m, self.inner_diameter_m)
        check_positive("section_height_m", self.section_height_m)
        check_fraction("crest_position", self.crest_position)
        check_fraction("section_area_factor", self.section_area_factor, open_high=False)
        check_fraction("nose_fill_factor", self.nose_fill_factor, open_high=False)
        if self.section_height_m > self.radial_chord_m:
            raise ValueError(
                f"section_height_m must not exceed the radial chord (D − d)/2 = "
                f"{self.radial_chord_m!r} m, got {self.section_height_m!r}"
            )
        aft_fill = ((self.section_area_factor - self.nose_fill_factor * self.crest_position)
                    / (1.0 - self.crest_position))
        if not 0.0 < aft_fill <= 1.0:
            raise ValueError(
                f"section_area_factor={self.section_area_factor!r} is inconsistent with "
                f"nose_fill_factor={self.nose_fill_factor!r} and crest_position="
                f"{self.crest_position!r}: the part behind the crest would fill {aft_fill:.3f} of "
                "its bounding box; allowed (0, 1]"
            )

    @property
    def radial_chord_m(self) -> float:
        """Radial chord c = (D − d)/2 in m."""
        return radial_chord_m(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def inner_radius_m(self) -> float:
        """Hole radius r = d/2 in m."""
        return 0.5 * self.inner_diameter_m

    @property
    def mean_radius_m(self) -> float:
        """Mid-chord radius R_c = (D + d)/4 in m."""
        return mean_radius_m(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def planform_area_m2(self) -> float:
        """Planform (annulus) area in m² (:func:`planform_area_m2`)."""
        return planform_area_m2(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def frontal_area_m2(self) -> float:
        """Frontal silhouette area in m² (:func:`frontal_area_m2`)."""
        return frontal_area_m2(self.outer_diameter_m, self.inner_diameter_m, self.section_height_m,
                               self.crest_position, self.nose_fill_factor)

    @property
    def aspect_ratio(self) -> float:
        """Ring-wing aspect ratio (dimensionless, :func:`aspect_ratio`)."""
        return aspect_ratio(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def thickness_ratio(self) -> float:
        """Section thickness ratio h/c (dimensionless)."""
        return thickness_ratio(self.outer_diameter_m, self.inner_diameter_m, self.section_height_m)

    @property
    def section_area_m2(self) -> float:
        """Meridian section area A_s in m² (:func:`section_area_m2`)."""
        return section_area_m2(self.outer_diameter_m, self.inner_diameter_m,
                               self.section_height_m, self.section_area_factor)

    @property
    def volume_m3(self) -> float:
        """Enclosed volume in m³ (:func:`torus_volume_m3`)."""
        return torus_volume_m3(self.outer_diameter_m, self.inner_diameter_m,
                               self.section_height_m, self.section_area_factor)

    @property
    def wetted_area_m2(self) -> float:
        """Shell area in m² (:func:`wetted_area_m2`)."""
        return wetted_area_m2(self.outer_diameter_m, self.inner_diameter_m, self.section_height_m)

    @property
    def crest_offset_m(self) -> float:
        """Inner edge to crest distance s in m (:func:`crest_offset_m`)."""
        return crest_offset_m(self.outer_diameter_m, self.inner_diameter_m, self.crest_position)

    @property
    def breakdown_angle_rad(self) -> float:
        """Flow-breakdown tilt β_M in rad (:func:`breakdown_angle_rad`)."""
        return float(breakdown_angle_rad(self.section_height_m, self.inner_radius_m,
                                         self.crest_offset_m))

    def area_m2(self, area_kind: str) -> float:
        """The sizing reference area: ``"frontal"`` (seed 001's S) or ``"planform"`` (m²).

        Parameters
        ----------
        area_kind : str
            ``"frontal"`` or ``"planform"``.

        Returns
        -------
        float
            The area in m².
        """
        if area_kind == "frontal":
            return self.frontal_area_m2
        if area_kind == "planform":
            return self.planform_area_m2
        raise ValueError(f"area_kind must be one of {AREA_KINDS}, got {area_kind!r}")

    def scaled_to(self, outer_diameter_m: float) -> TorusSail:
        """The same proportions (D:d:h, crest, fill factors) at another outer diameter (m).

        Parameters
        ----------
        outer_diameter_m : float
            The new D in m.

        Returns
        -------
        TorusSail
            The scaled sail.
        """
        check_positive("outer_diameter_m", outer_diameter_m)
        k = float(outer_diameter_m) / self.outer_diameter_m
        return replace(self, outer_diameter_m=float(outer_diameter_m),
                       inner_diameter_m=self.inner_diameter_m * k,
                       section_height_m=self.section_height_m * k)


TUNNEL_MODELS_SOURCE = (
    "seed 000 §2.2: expanded-polystyrene tori tested in a wind tunnel at 3–20 m/s and 0–20° "
    "incidence; section 'NASA-2210' (NASA TP-2969 family); crest position and fill factors are "
    "sailopt's NACA 4-digit assumption (the seeds give no section coordinates)"
)

TUNNEL_MODELS = MappingProxyType({
    "tunnel_500mm": TorusSail(0.500, 0.126, 0.070),
    "tunnel_450mm": TorusSail(0.450, 0.112, 0.064),
    "tunnel_400mm": TorusSail(0.400, 0.100, 0.056),
})
"""The seeds' three wind-tunnel tori (D, d, h in m), source :data:`TUNNEL_MODELS_SOURCE`."""


# --- splitting the seed area into identical sails --------------------------------------------


@dataclass(frozen=True)
class SailSplit:
    """``n_sails`` identical ``sail``s whose ``area_kind`` areas add up to ``total_area_m2``.

    Parameters
    ----------
    n_sails : int
        Number of sails.
    sail : TorusSail
        Each sail.
    area_kind : str
        ``"frontal"`` or ``"planform"``.
    area_per_sail_m2, total_area_m2 : float
        Each sail's and the total area in m².
    """

    n_sails: int
    sail: TorusSail
    area_kind: str
    area_per_sail_m2: float
    total_area_m2: float


def outer_diameter_for_area_m(area_m2, proportions: TorusSail, area_kind: str = "frontal"):
    """Outer diameter (m) of a sail with ``proportions`` whose ``area_kind`` area is ``area_m2``.

    Both areas scale with D² at fixed proportions, so D = D_ref √(A / A_ref); CasADi-capable in
    ``area_m2``.

    Parameters
    ----------
    area_m2 : float, array or SX/MX
        The wanted area A in m².
    proportions : TorusSail
        The shape (D_ref, A_ref).
    area_kind : str, optional
        ``"frontal"`` (default) or ``"planform"``.

    Returns
    -------
    float, array or SX/MX
        D in m.
    """
    check_positive("area_m2", area_m2)
    ref_area_m2 = proportions.area_m2(area_kind)
    return proportions.outer_diameter_m * bk.sqrt(area_m2 / ref_area_m2)


def split_into_sails(total_area_m2: float, max_outer_diameter_m: float,
                     proportions: TorusSail = TUNNEL_MODELS["tunnel_500mm"],
                     area_kind: str = "frontal", max_sails: int | None = None) -> SailSplit:
    """Fewest identical sails of outer diameter ≤ a limit whose areas sum to a total.

    Each sail's outer diameter ≤ ``max_outer_diameter_m`` (m), and their ``area_kind`` areas sum to
    ``total_area_m2`` (m²), seed 000 §3.1 ("several sails are chosen so that the sum of their
    surface areas matches the required value").  ``area_kind="frontal"`` matches S against the
    frontal silhouette as seed 001 §3 states ("the area of the frontal surface"); ``"planform"``
    against the annulus.

    Parameters
    ----------
    total_area_m2 : float
        The area to split, in m².
    max_outer_diameter_m : float
        Largest outer diameter of a sail, in m.
    proportions : TorusSail, optional
        The D:d:h ratios, crest and fill factors kept (default: the 500 mm tunnel torus).
    area_kind : str, optional
        ``"frontal"`` (default) or ``"planform"``.
    max_sails : int, optional
        Raise ValueError if more would be needed.

    Returns
    -------
    SailSplit
        The number of sails, the sail and the areas.
    """
    check_positive("total_area_m2", total_area_m2)
    check_positive("max_outer_diameter_m", max_outer_diameter_m)
    if not isinstance(proportions, TorusSail):
        raise ValueError(f"proportions must be a TorusSail, got {proportions!r}")
    if max_sails is not None and (isinstance(max_sails, bool) or not isinstance(max_sails, int)
                                  or max_sails < 1):
        raise ValueError(f"max_sails must be a positive integer or None, got {max_sails!r}")
    largest_m2 = proportions.scaled_to(max_outer_diameter_m).area_m2(area_kind)
    # a relative slack so that an exact multiple (e.g. 2 × largest) does not round up to 3
    n_sails = max(1, math.ceil(float(total_area_m2) / largest_m2 * (1.0 - 1e-12)))
    if max_sails is not None and n_sails > max_sails:
        raise ValueError(
            f"total_area_m2={total_area_m2!r} needs {n_sails} sails of outer diameter <= "
            f"{max_outer_diameter_m!r} m, more than max_sails={max_sails!r}"
        )
    each_m2 = float(total_area_m2) / n_sails
    diameter_m = float(outer_diameter_for_area_m(each_m2, proportions, area_kind))
    sail = proportions.scaled_to(min(diameter_m, float(max_outer_diameter_m)))
    return SailSplit(n_sails=n_sails, sail=sail, area_kind=area_kind, area_per_sail_m2=each_m2,
                     total_area_m2=float(total_area_m2))
