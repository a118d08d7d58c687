"""The full 6-DOF model of a design's station at rest: the independent check of the design NLP's
tilt mode and rest-stability rows.

The design NLP swings the body about the pivot of its lowest tilt mode and requires the rest
pose stable, both from a closed form (:func:`sailopt.problems.design_model.lowest_tilt_mode`).
Here the design is rebuilt as a :class:`~sailopt.physics.dynamics.StationModel` whose springs
carry the weight at home (free lengths offset by f_i/k: the constant-force support that the
design models assume), and :func:`sailopt.problems.linearize.linearize` gives M and K of the
12-state Newton–Euler model at the static equilibrium in still air: the eigenvalues of M⁻¹K
(a negative one is an unstable direction: the design would fall over) and, with scipy's
eigensolver, the tilt mode itself.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from ..errors import NotConvergedError
from ..physics import platform as pf
from ..physics import sail as sailmod
from ..physics.aero import RingWingAero
from ..physics.body import GRAVITY_M_S2, MassProperties
from ..physics.dynamics import StationModel, controls_vector
from ..physics.legs import LegModel
from ..problems import design_model as dm
from ..problems.linearize import linearize
from ..problems.simulation import static_equilibrium


def station_model(d: dict, n_sails: int, k: dm.ModelConstants) -> StationModel:
    """The design ``d`` (result.json design values, SI) as a 12-state StationModel."""
    D, dd, h, Lm = (d[n] for n in ("outer_diameter_m", "inner_diameter_m", "section_height_m",
                                   "mast_length_m"))
    m, l_cm, inertia = dm.mass_properties(n_sails, D, dd, h, Lm, k)
    geom = pf.PlatformGeometry.octahedral(d["upper_side_m"], d["lower_side_m"],
                                          d["platform_height_m"], k.home_yaw_rad)
    J0 = pf.jacobian(geom, *geom.home_pose)
    weight_forces = dm.leg_forces_N(J0, np.array([0, 0, -m * GRAVITY_M_S2, 0, 0, 0.0]))
    stiffness = d["stiffness_N_m"]
    legs = [LegModel(stiffness, float(L + f / stiffness), d["damping_N_s_m"],
                     k.generator_efficiency, k.friction_N)
            for L, f in zip(geom.home_leg_lengths_m, weight_forces, strict=True)]
    # the torus is a thin ring: its polar moment is twice the diametral one
    mass = MassProperties(m, l_cm, np.diag([inertia, inertia, 2.0 * inertia]), ())
    return StationModel(
        geometry=geom, legs=legs, mass=mass,
        aero=RingWingAero(aspect_ratio=sailmod.aspect_ratio(D, dd),
                          stall_angle_rad=float(dm.breakdown_angle_rad(D, dd, h,
                                                                       k.crest_position))),
        sail_area_m2=n_sails * sailmod.planform_area_m2(D, dd), aero_centre_height_m=Lm,
        windage_min=k.vented_windage, shear_exponent=k.shear_exponent,
        shear_reference_height_m=k.shear_reference_height_m)


def rest_stability(d: dict, n_sails: int, k: dm.ModelConstants) -> dict:
    """Eigenvalues λ (rad²/s²) of M⁻¹K at rest in still air, whether all are positive, and the
    growth rate √(−λ_min) (1/s) of the worst unstable direction (0 when stable)."""
    model = station_model(d, n_sails, k)
    x_eq = static_equilibrium(model, 0.0, 0.0, 0.0)
    lin = linearize(model, x_eq, controls_vector(1.0, 0.0))
    lam = np.asarray(lin.eigenvalues_rad2_s2, dtype=float)
    return {"eigenvalues_rad2_s2": lam.tolist(), "stable": bool(lin.stable),
            "growth_rate_per_s": math.sqrt(max(-float(lam.min()), 0.0)),
            "sag_m": float(model.geometry.home_position_m[2] - x_eq[2])}


def rest_tilt_mode(d: dict, n_sails: int, k: dm.ModelConstants) -> dict:
    """The lowest tilt mode in the wind plane of α = 0 from the 12-state model's linearization at
    rest, numerically (scipy's generalized symmetric eigensolver on the (y, −θ_x) pair of M and
    K): eigenvalue (rad²/s²), pivot height z_p (m above the upper centroid; the mode moves the
    centroid by −z_p per radian), inertia about the pivot (kg·m²), and the largest coupling of
    the pair to the other four directions relative to its own diagonal (0 on a platform whose
    wind planes are mirror planes), independent of the NLP's closed form."""
    model = station_model(d, n_sails, k)
    x_eq = static_equilibrium(model, 0.0, 0.0, 0.0)
    lin = linearize(model, x_eq, controls_vector(1.0, 0.0))
    P = np.zeros((6, 2))
    P[1, 0], P[3, 1] = 1.0, -1.0
    K = 0.5 * (lin.stiffness + lin.stiffness.T)
    K2, M2 = P.T @ K @ P, P.T @ lin.mass @ P
    lam, vec = scipy.linalg.eigh(K2, M2)
    y, phi = vec[:, 0]
    pivot = -y / phi
    mode = np.array([-pivot, 1.0])
    rest = [0, 2, 4, 5]
    coupling = float(np.max(np.abs(K[np.ix_([1, 3], rest)]))
                     / np.min(np.abs(np.diag(K)[[1, 3]])))
    return {"eigenvalue_rad2_s2": float(lam[0]), "pivot_height_m": float(pivot),
            "inertia_kg_m2": float(mode @ M2 @ mode), "coupling": coupling}


def rest_check(d: dict, n_sails: int, k: dm.ModelConstants) -> tuple[dict, list[str]]:
    """(:func:`rest_stability`, the loud flags a result shows when the design would fall over
    or could not be evaluated)."""
    try:
        rest = rest_stability(d, n_sails, k)
    except (NotConvergedError, ValueError) as exc:
        rest = {"stable": False, "growth_rate_per_s": math.nan,
                "error": f"{type(exc).__name__}: {exc}"}
    if rest["stable"]:
        return rest, []
    if "error" in rest:
        return rest, [f"the 6-DOF model at rest could not be evaluated ({rest['error']})"]
    return rest, [f"the 6-DOF model at rest is UNSTABLE (growth rate "
                  f"{rest['growth_rate_per_s']:.3g} 1/s): the weight on the soft legs tips the "
                  "body over; this design is not buildable as it stands"]
