"""The station as one design: :class:`Design`, a frozen record of the design values (sail, mast,
platform, legs, cylinders; SI) with the model constants, from which every consumer builds what it
needs — the platform geometry, the mass properties, the tilt terms of the reduced models
(:class:`TiltTerms`) and the full 12-state :class:`~sailopt.physics.dynamics.StationModel`.

Every field may be a CasADi symbol (AeroSandbox style): the design NLP builds its expressions
from a :class:`Design` of its decision variables, the certificate, the orbit check and the
full-model check from a :class:`Design` of the recorded numbers — one implementation of the
station, on floats and symbols alike. Values enter as a dict only at the edges
(:meth:`Design.from_values`, :meth:`Design.to_values`: config and result writing).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics import platform as pf
from sailopt.physics import sail as sailmod
from sailopt.physics.aero import FittedRingWingAero, RingWingAero
from sailopt.physics.body import GRAVITY_M_S2, MassProperties
from sailopt.physics.dynamics import StationModel
from sailopt.physics.legs import LegModel
from sailopt.physics.tilt import (
    ModelConstants,
    TiltMode,
    breakdown_angle_rad,
    lowest_tilt_mode,
    rest_stiffness_matrix,
    tilt_leg_rates,
)

__all__ = ["DESIGN_UNITS", "Design", "ModelConstants", "StationMass", "TiltTerms"]

DESIGN_UNITS: dict[str, str] = {
    "outer_diameter_m": "m", "inner_diameter_m": "m", "section_height_m": "m",
    "mast_length_m": "m", "upper_side_m": "m", "lower_side_m": "m", "platform_height_m": "m",
    "stiffness_N_m": "N/m", "damping_N_s_m": "N·s/m", "leg_force_design_N": "N",
    "leg_force_static_N": "N", "leg_rate_max_m_rad": "m/rad", "leg_length_closed_m": "m",
    "leg_length_open_m": "m"}
"""The design values of a :class:`Design`, in field order, with their units."""

FRICTION_SMOOTHING_M_RAD = 1e-4
"""Width (m/rad) of the smoothed |g_i| in the legs' friction: the design NLP needs it smooth."""


@dataclass(frozen=True)
class StationMass:
    """Moving mass, mass-centre height and inertia of the station's moving part.

    Parameters
    ----------
    mass_kg : float or SX/MX
        Moving mass in kg.
    mass_centre_m : float or SX/MX
        Mass-centre height above the upper centroid in m.
    inertia_kg_m2 : float or SX/MX
        Inertia about the horizontal axis through the mass centre in kg·m².
    """

    mass_kg: object
    mass_centre_m: object
    inertia_kg_m2: object


@dataclass(frozen=True)
class TiltTerms:
    """The coefficients of the station reduced to its tilt mode (floats or CasADi expressions).

    The g_i are averaged over the sampled wind directions. The fields from ``mass`` on are set
    where the terms were derived from a :class:`Design` (None where they come from recorded
    numbers).

    Parameters
    ----------
    inertia_kg_m2 : float or SX/MX
        Inertia about the pivot I_P in kg·m².
    stiffness_Nm_rad : float or SX/MX
        Tilt stiffness K_φ in N·m/rad.
    damping_Nms_rad : float or SX/MX
        PTO tilt damping c_φ = c Σ g_i² in N·m·s/rad.
    friction_work_per_rad_J, friction_moment_Nm : float or SX/MX
        Friction work per radian of amplitude 4 F_c Σ|g_i| (J/rad) and the friction moment
        F_c Σ|g_i| (N·m).
    arm_m : float or SX/MX
        Arm r_a of the sail about the pivot in m.
    area_m2 : float or SX/MX
        Total planform area in m².
    aspect_ratio : float or SX/MX
        Aspect ratio (-).
    stall_angle_rad : float or SX/MX
        Stall angle β_M in rad.
    leg_rate_norm_m_rad : float or SX/MX
        The norm |g| of the tilt leg rates in m/rad.
    mass : StationMass, optional
        The moving mass.
    rest_stiffness : optional
        The 6×6 rest stiffness (N/m, N/rad, N·m/m, N·m/rad blocks).
    mode : TiltMode, optional
        The tilt mode.
    home_jacobian, home_leg_lengths_m : optional
        The home Jacobian (6×6) and leg lengths (6, m).
    leg_rates_0_m_rad, leg_rates_90_m_rad : optional
        The tilt leg rates at α = 0 and π/2 (6 each, m/rad).
    sail_height_m : optional
        The sail height in m.
    """

    inertia_kg_m2: object
    stiffness_Nm_rad: object
    damping_Nms_rad: object
    friction_work_per_rad_J: object
    friction_moment_Nm: object
    arm_m: object
    area_m2: object
    aspect_ratio: object
    stall_angle_rad: object
    leg_rate_norm_m_rad: object
    mass: StationMass | None = None
    rest_stiffness: object = None
    mode: TiltMode | None = None
    home_jacobian: object = None
    home_leg_lengths_m: object = None
    leg_rates_0_m_rad: object = None
    leg_rates_90_m_rad: object = None
    sail_height_m: object = None

    @property
    def pivot_height_m(self):
        """Height of the tilt mode's pivot above the upper centroid (m)."""
        return self.mode.pivot_height_m

    @property
    def leg_rate_max_m_rad(self) -> float:
        """The largest |∂L_i/∂φ| over every wind direction (m/rad, numbers only): g(α) is linear
        in (cos α, sin α), so the maximum is exactly |(g_i(0), g_i(π/2))|."""
        return float(np.max(np.hypot(np.asarray(self.leg_rates_0_m_rad, dtype=float),
                                     np.asarray(self.leg_rates_90_m_rad, dtype=float))))

    def parameters(self, wind_at_sail_m_s, neutral_tilt_rad, air_density_kg_m3,
                   generator_efficiency) -> list:
        """The tilt model's parameter vector (:data:`sailopt.physics.tilt.TILT_PARAMETERS`) of one wind bin.

        Parameters
        ----------
        wind_at_sail_m_s : float or SX/MX
            Wind at the sail in m/s.
        neutral_tilt_rad : float or SX/MX
            Neutral tilt of the springs in rad.
        air_density_kg_m3 : float or SX/MX
            ρ in kg/m³.
        generator_efficiency : float or SX/MX
            η_gen (-).

        Returns
        -------
        list
            The twelve parameters in :data:`~sailopt.physics.tilt.TILT_PARAMETERS` order (SI).
        """
        return [self.inertia_kg_m2, self.stiffness_Nm_rad, self.damping_Nms_rad,
                self.friction_moment_Nm, self.arm_m, self.area_m2, self.aspect_ratio,
                self.stall_angle_rad, air_density_kg_m3, wind_at_sail_m_s, neutral_tilt_rad,
                generator_efficiency]


@dataclass(frozen=True)
class Design:
    """One station design (SI; numbers or CasADi symbols).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m, section_height_m : float
        The torus sail's outer and inner diameter D, d and section height h (m).
    mast_length_m : float
        Mast length above the upper centroid (m); the sails sit at its top.
    upper_side_m, lower_side_m, platform_height_m : float
        The octahedral platform's upper side a, lower side b and home height H (m).
    stiffness_N_m : float
        Spring stiffness k of every leg (N/m).
    damping_N_s_m : float
        PTO damping c of every leg (N·s/m).
    leg_force_design_N : float
        The legs' design force F_des, the rating used (N).
    leg_force_static_N : float
        The static leg-force envelope F_qs (N).
    leg_rate_max_m_rad : float
        G ≥ |∂L_i/∂φ|, the largest tilt leg rate allowed (m/rad).
    leg_length_closed_m, leg_length_open_m : float, optional
        The cylinder's closed and open lengths (m); None in results that predate them.
    n_sails : int
        Number of identical sails lumped at the mast top.
    constants : ModelConstants
        The model's numbers that are not design variables.
    """

    outer_diameter_m: object
    inner_diameter_m: object
    section_height_m: object
    mast_length_m: object
    upper_side_m: object
    lower_side_m: object
    platform_height_m: object
    stiffness_N_m: object
    damping_N_s_m: object
    leg_force_design_N: object
    leg_force_static_N: object
    leg_rate_max_m_rad: object
    leg_length_closed_m: object = None
    leg_length_open_m: object = None
    n_sails: int = 1
    constants: ModelConstants = ModelConstants()

    def __post_init__(self):
        # the values are not checked: an unconverged solve's design is still reported
        n = self.n_sails
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ValueError(f"n_sails must be an integer >= 1, got {n!r}")

    # --- the edges: values in, values out -----------------------------------------------------

    @classmethod
    def from_values(cls, values: Mapping, n_sails: int | None = None,
                    constants: ModelConstants | None = None) -> Design:
        """A design from a mapping of design values (config or result.json; a value may be a
        number or a ``{"value": …, "unit": …}`` quantity).

        Parameters
        ----------
        values : Mapping
            Name (:data:`DESIGN_UNITS`) → value in SI; ``n_sails`` may be among them.
        n_sails : int, optional
            Overrides ``values["n_sails"]`` (default 1 where neither gives it).
        constants : ModelConstants, optional
            The model constants (default :class:`ModelConstants`()).

        Returns
        -------
        Design
        """
        def plain(v):
            return v["value"] if isinstance(v, Mapping) else v

        kwargs = {}
        for name in DESIGN_UNITS:
            if name in values:
                kwargs[name] = float(plain(values[name]))
            elif name not in ("leg_length_closed_m", "leg_length_open_m"):
                raise ValueError(f"design values must give {name!r}")
        if n_sails is None:
            n_sails = int(plain(values.get("n_sails", 1)))
        return cls(**kwargs, n_sails=int(n_sails), constants=constants or ModelConstants())

    @classmethod
    def from_vector(cls, x: Sequence, n_sails: int, constants: ModelConstants) -> Design:
        """A design from its values in :data:`DESIGN_UNITS` order.

        Parameters
        ----------
        x : sequence
            Floats or the entries of a CasADi vector (the NLP's decision variables), SI, in
            :data:`DESIGN_UNITS` order.
        n_sails : int
            Number of sails.
        constants : ModelConstants
            The model constants.

        Returns
        -------
        Design
            The design.
        """
        return cls(*(x[i] for i in range(len(DESIGN_UNITS))), n_sails=n_sails,
                   constants=constants)

    def to_values(self) -> dict[str, float]:
        """Name → value (float, SI) of every design value that is set (numbers only).

        Returns
        -------
        dict of str to float
            The design values in the units of :data:`DESIGN_UNITS`.
        """
        return {name: float(getattr(self, name)) for name in DESIGN_UNITS
                if getattr(self, name) is not None}

    def replace(self, **changes) -> Design:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Field name → new value (SI).

        Returns
        -------
        Design
            The new design.
        """
        return replace(self, **changes)

    @property
    def symbolic(self) -> bool:
        """True when any design value is a CasADi symbol."""
        return bk.is_symbolic(*(getattr(self, f.name) for f in fields(self)))

    # --- what the station is made of ---------------------------------------------------------

    def platform(self) -> pf.PlatformGeometry:
        """The octahedral platform (sides a, b, home height H, home yaw of the constants).

        Returns
        -------
        PlatformGeometry
            The platform (symbolic when the design is).
        """
        return pf.PlatformGeometry.octahedral(self.upper_side_m, self.lower_side_m,
                                              self.platform_height_m,
                                              self.constants.home_yaw_rad)

    def planform_area_m2(self):
        """Planform area of all sails together, n π/4 (D² − d²) (m²).

        Returns
        -------
        float or SX/MX
            The area in m².
        """
        return self.n_sails * sailmod.planform_area_m2(self.outer_diameter_m,
                                                       self.inner_diameter_m)

    def aspect_ratio(self):
        """Ring-wing aspect ratio of one sail D² / planform (-).

        Returns
        -------
        float or SX/MX
            AR (dimensionless).
        """
        return sailmod.aspect_ratio(self.outer_diameter_m, self.inner_diameter_m)

    def breakdown_angle_rad(self):
        """β_M of the torus profile (seed 001 §3), the ring wing's stall angle (rad).

        Returns
        -------
        float or SX/MX
            β_M in rad.
        """
        return breakdown_angle_rad(self.outer_diameter_m, self.inner_diameter_m,
                                   self.section_height_m, self.constants.crest_position)

    def stall_angle_rad(self):
        """The stall angle of the design's aerodynamic model (rad): β_M under the seeds' stall
        model, the data stall model's onset otherwise (:meth:`ModelConstants.stall_angle_rad`).

        Returns
        -------
        float or SX/MX
            The stall angle in rad.
        """
        return self.constants.stall_angle_rad(self.breakdown_angle_rad())

    def aero(self) -> RingWingAero | FittedRingWingAero:
        """The sails' aerodynamic model (planform area) with the design's AR and stall angle
        (:meth:`ModelConstants.ring_wing`: the ring-wing or the fitted model).

        Returns
        -------
        RingWingAero or FittedRingWingAero
            The aerodynamic model.
        """
        return self.constants.ring_wing(self.aspect_ratio(), self.stall_angle_rad())

    def mass_properties(self) -> StationMass:
        """Moving mass, mass-centre height and inertia of the station.

        Moving mass (kg), mass-centre height L_cm above the upper centroid (m), inertia I_S
        (kg·m²) about the horizontal axis through the mass centre. Sails (thin shells, own
        I = m R_c²/2 about a diameter) stacked at the mast top, mast a uniform rod, upper
        platform a point at 0.

        Returns
        -------
        StationMass
            Mass (kg), mass-centre height (m), inertia (kg·m²).
        """
        k, n, Lm = self.constants, self.n_sails, self.mast_length_m
        D, d = self.outer_diameter_m, self.inner_diameter_m
        m_sail = k.sail_areal_mass_kg_m2 * sailmod.wetted_area_m2(D, d, self.section_height_m)
        r_c = sailmod.mean_radius_m(D, d)
        m_mast = k.mast_linear_mass_kg_m * Lm
        m = n * m_sail + m_mast + k.platform_mass_kg
        l_cm = (n * m_sail * Lm + 0.5 * m_mast * Lm) / m
        inertia = (n * m_sail * ((Lm - l_cm) ** 2 + 0.5 * r_c**2)
                   + m_mast * (Lm**2 / 12.0 + (0.5 * Lm - l_cm) ** 2)
                   + k.platform_mass_kg * l_cm**2)
        return StationMass(m, l_cm, inertia)

    def tilt_terms(self, alphas_rad: Sequence[float], mode: TiltMode | None = None,
                   friction_smoothing_m_rad: float = FRICTION_SMOOTHING_M_RAD) -> TiltTerms:
        """The station reduced to its lowest tilt mode at rest.

        Parameters
        ----------
        alphas_rad : sequence of float
            Wind directions (rad) over which the leg rates g_i = ∂L_i/∂φ are averaged.
        mode : TiltMode, optional
            The tilt mode to use; default the closed form of
            :func:`~sailopt.physics.tilt.lowest_tilt_mode` on the 6×6 rest stiffness (the
            certificate passes the 12-state model's own).
        friction_smoothing_m_rad : float
            Width (m/rad) of the smoothed |g_i| of the friction; 0 gives |g_i| exactly.

        Returns
        -------
        TiltTerms
        """
        k = self.constants
        area = self.planform_area_m2()
        ar = self.aspect_ratio()
        beta_m = self.stall_angle_rad()
        mass = self.mass_properties()
        geom = self.platform()
        K_rest = None
        if mode is None:
            # the reduced models swing about the pivot of the station's lowest tilt mode at rest
            # (the 6-DOF stiffness with the loaded legs' geometric terms and gravity), not about S
            K_rest = rest_stiffness_matrix(geom, self.stiffness_N_m, mass.mass_kg,
                                           mass.mass_centre_m)
            mode = lowest_tilt_mode(K_rest, mass.mass_kg, mass.mass_centre_m,
                                    mass.inertia_kg_m2)
        pivot = mode.pivot_height_m
        J0, L0 = pf.jacobian_and_lengths(geom, geom.home_position_m, np.eye(3))
        n_alpha = len(alphas_rad)
        sum_g2, sum_abs_g = 0.0, 0.0
        for al in alphas_rad:
            g = tilt_leg_rates(J0, pivot, al)
            if bk.is_symbolic(g):
                sum_g2 = sum_g2 + ca.sumsqr(g) / n_alpha
                sum_abs_g = sum_abs_g + ca.sum1(bk.smooth_abs(g, friction_smoothing_m_rad)) \
                    / n_alpha
            else:
                sum_g2 = sum_g2 + float(np.sum(g * g)) / n_alpha
                sum_abs_g = sum_abs_g + float(np.sum(bk.smooth_abs(
                    g, friction_smoothing_m_rad))) / n_alpha
        g_0, g_90 = tilt_leg_rates(J0, pivot, 0.0), tilt_leg_rates(J0, pivot, 0.5 * math.pi)
        friction_per_rad = 4.0 * k.friction_N * sum_abs_g
        return TiltTerms(
            inertia_kg_m2=mode.inertia_kg_m2, stiffness_Nm_rad=mode.stiffness_Nm_rad,
            damping_Nms_rad=self.damping_N_s_m * sum_g2,
            friction_work_per_rad_J=friction_per_rad, friction_moment_Nm=0.25 * friction_per_rad,
            arm_m=self.mast_length_m - pivot, area_m2=area, aspect_ratio=ar,
            stall_angle_rad=beta_m, leg_rate_norm_m_rad=bk.sqrt(sum_g2), mass=mass,
            rest_stiffness=K_rest, mode=mode, home_jacobian=J0, home_leg_lengths_m=L0,
            leg_rates_0_m_rad=g_0, leg_rates_90_m_rad=g_90,
            sail_height_m=self.platform_height_m + self.mast_length_m)

    def station_model(self, air_density_kg_m3: float = 1.225) -> StationModel:
        """The design as the 12-state Newton–Euler :class:`StationModel` (numbers only).

        With everything the design specifies: the sails (the design's ring-wing aerodynamics,
        :meth:`aero`, on the planform area, at the mast top), the mast's mass per metre and the
        platform mass (:meth:`mass_properties`), the octahedral platform, every leg's stiffness,
        PTO damping, friction and generator efficiency, the vented windage u_min, the shear law,
        the site's air density.

        The weight is carried by a constant-force support per leg, as the design models assume
        (:mod:`sailopt.physics.tilt`): leg i pushes f_i (N, the share Jᵀf = weight at home) at
        every length. A constant force f_i beside a spring k(L − L_home) is exactly a spring of
        free length L_home + f_i/k, so the support is the free-length offset of each leg (the
        springs then take only the motion about home); its force counts in the leg force.

        Parameters
        ----------
        air_density_kg_m3 : float, optional
            The site's air density ρ in kg/m³ (default 1.225).

        Returns
        -------
        StationModel
            The 12-state model.
        """
        if self.symbolic:
            raise ValueError("station_model needs a numeric design")
        k = self.constants
        mass = self.mass_properties()
        m, l_cm, inertia = mass.mass_kg, mass.mass_centre_m, mass.inertia_kg_m2
        geom = self.platform()
        stiffness = self.stiffness_N_m
        legs = [LegModel(stiffness, float(L + f / stiffness), self.damping_N_s_m,
                         k.generator_efficiency, k.friction_N)
                for L, f in zip(geom.home_leg_lengths_m, self.support_forces_N(), strict=True)]
        # the torus is a thin ring: its polar moment is twice the diametral one
        body = MassProperties(m, l_cm, np.diag([inertia, inertia, 2.0 * inertia]), ())
        aero = self.aero()
        aero = replace(aero, aspect_ratio=float(aero.aspect_ratio),
                       stall_angle_rad=float(aero.stall_angle_rad))
        return StationModel(
            geometry=geom, legs=legs, mass=body, aero=aero,
            sail_area_m2=self.planform_area_m2(), aero_centre_height_m=self.mast_length_m,
            windage_min=k.vented_windage, shear_exponent=k.shear_exponent,
            shear_reference_height_m=k.shear_reference_height_m,
            air_density_kg_m3=float(air_density_kg_m3))

    def support_forces_N(self) -> np.ndarray:
        """The constant-force support of each leg (6, N, compression positive).

        The leg forces that carry the weight of the moving mass at home (numbers only).

        Returns
        -------
        numpy.ndarray
            The six forces in N.
        """
        geom = self.platform()
        J0 = pf.jacobian(geom, *geom.home_pose)
        weight = self.mass_properties().mass_kg * GRAVITY_M_S2
        return np.asarray(pf.leg_forces_from_jacobian_N(
            J0, np.array([0, 0, -weight, 0, 0, 0.0])), dtype=float)
