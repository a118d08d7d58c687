"""The full 6-DOF model of a design's station at rest: the independent check of the design NLP's
tilt mode and rest-stability rows.

The design NLP swings the body about the pivot of its lowest tilt mode and requires the rest
pose stable, both from a closed form (:func:`sailopt.physics.tilt.lowest_tilt_mode`).
Here the design is rebuilt as a :class:`~sailopt.physics.dynamics.StationModel`
(:meth:`sailopt.physics.station.Design.station_model`: its springs carry the weight at home,
free lengths offset by f_i/k, the constant-force support that the design models assume), and
:func:`sailopt.problems.linearize.linearize` gives M and K of the 12-state Newton–Euler model
at the static equilibrium in still air: the eigenvalues of M⁻¹K (a negative one is an unstable
direction: the design would fall over) and, with scipy's eigensolver, the tilt mode itself.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from ..errors import NotConvergedError
from ..physics.dynamics import controls_vector
from ..physics.station import Design
from ..physics.tilt import TiltMode
from ..problems.linearize import linearize
from ..problems.simulation import static_equilibrium


def rest_stability(design: Design) -> dict:
    """Eigenvalues λ (rad²/s²) of M⁻¹K at rest in still air, whether all are positive, and the
    growth rate √(−λ_min) (1/s) of the worst unstable direction (0 when stable)."""
    model = design.station_model()
    x_eq = static_equilibrium(model, 0.0, 0.0, 0.0)
    lin = linearize(model, x_eq, controls_vector(1.0, 0.0))
    lam = np.asarray(lin.eigenvalues_rad2_s2, dtype=float)
    return {"eigenvalues_rad2_s2": lam.tolist(), "stable": bool(lin.stable),
            "growth_rate_per_s": math.sqrt(max(-float(lam.min()), 0.0)),
            "sag_m": float(model.geometry.home_position_m[2] - x_eq[2])}


def rest_tilt_mode(design: Design) -> tuple[TiltMode, float]:
    """The lowest tilt mode in the wind plane of α = 0 from the 12-state model's linearization at
    rest, numerically (scipy's generalized symmetric eigensolver on the (y, −θ_x) pair of M and
    K), independent of the NLP's closed form: (the mode — eigenvalue rad²/s², pivot height z_p
    m above the upper centroid (the mode moves the centroid by −z_p per radian), inertia about
    the pivot kg·m², tilt stiffness N·m/rad, translation stiffness N/m —, the largest coupling of
    the pair to the other four directions relative to its own diagonal: 0 on a platform whose
    wind planes are mirror planes)."""
    model = design.station_model()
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
    inertia = float(mode @ M2 @ mode)
    return TiltMode(float(lam[0]), float(pivot), inertia, float(lam[0]) * inertia,
                    float(K2[0, 0])), coupling


def rest_check(design: Design) -> tuple[dict, list[str]]:
    """(:func:`rest_stability`, the loud flags a result shows when the design would fall over
    or could not be evaluated)."""
    try:
        rest = rest_stability(design)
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
