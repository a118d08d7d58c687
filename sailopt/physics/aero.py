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
from typing import Protocol, runtime_checkable

import numpy as np

from sailopt import backend as bk

from .sail import _check_fraction, _check_positive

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


def _check_incidence(incidence_rad, low_rad=-0.5 * math.pi, high_rad=0.5 * math.pi):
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
    _check_positive("aspect_ratio", aspect_ratio)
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
    §3.1), w = 0.02 rad, f = 0.5, ΔC_D,base = 0.1, C_D,90 = 1.2: placeholders until fitted to the
    tunnel data (seed 000 Fig. 2).  Valid for |θ| ≤ 90°."""

    aspect_ratio: float = 4.0 / math.pi
    zero_lift_drag_coefficient: float = 0.05
    oswald_efficiency: float = 0.8
    stall_angle_rad: float = math.radians(10.0)
    stall_width_rad: float = 0.02
    post_stall_lift_fraction: float = 0.5
    post_stall_base_drag_coefficient: float = 0.1
    normal_drag_coefficient: float = FLAT_PLATE_NORMAL_DRAG
    reference_area_kind: str = "planform"

    def __post_init__(self):
        for name in ("aspect_ratio", "oswald_efficiency", "stall_width_rad",
                     "normal_drag_coefficient"):
            _check_positive(name, getattr(self, name))
        for name in ("zero_lift_drag_coefficient", "post_stall_base_drag_coefficient"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        _check_fraction("oswald_efficiency", self.oswald_efficiency, open_high=False)
        _check_fraction("post_stall_lift_fraction", self.post_stall_lift_fraction,
                        open_low=False, open_high=False)
        if not (np.isfinite(self.stall_angle_rad) and 0.0 < self.stall_angle_rad < 0.25 * math.pi):
            raise ValueError(f"stall_angle_rad must lie in (0, π/4), got {self.stall_angle_rad!r}")
        check_reference_area_kind(self.reference_area_kind)

    @property
    def lift_slope_per_rad(self) -> float:
        return helmbold_lift_slope_per_rad(self.aspect_ratio)

    def coefficients(self, incidence_rad):
        """(c_lift, c_drag) on the planform area at ``incidence_rad`` (rad, |θ| ≤ π/2)."""
        _check_incidence(incidence_rad)
        theta = incidence_rad if bk.is_symbolic(incidence_rad) else np.asarray(incidence_rad,
                                                                                 dtype=float)
        slope = self.lift_slope_per_rad
        beta = self.stall_angle_rad
        cd0 = self.zero_lift_drag_coefficient
        s = stall_fraction(theta, beta, self.stall_width_rad)
        lift_attached = slope * theta
        drag_attached = cd0 + lift_attached**2 / (math.pi * self.oswald_efficiency
                                                  * self.aspect_ratio)
        lift_peak = self.post_stall_lift_fraction * slope * beta / math.sin(2.0 * beta)
        lift_separated = lift_peak * bk.sin(2.0 * theta)
        drag_separated = (cd0 + self.post_stall_base_drag_coefficient
                          + self.normal_drag_coefficient * bk.sin(theta) ** 2)
        c_lift = (1.0 - s) * lift_attached + s * lift_separated
        c_drag = (1.0 - s) * drag_attached + s * drag_separated
        return c_lift, c_drag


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
        """(c_A, c_W), independent of ``incidence_rad``, shaped like it (a symbol stays a symbol)."""
        if bk.is_symbolic(incidence_rad):
            zero = 0.0 * incidence_rad
            return zero + self.c_A, zero + self.c_W
        _check_incidence(incidence_rad, -math.pi, math.pi)
        shape = np.shape(incidence_rad)
        if shape == ():
            return float(self.c_A), float(self.c_W)
        return np.full(shape, float(self.c_A)), np.full(shape, float(self.c_W))
