"""The robust design NLP over the named aerodynamic scenarios (issue 19, item 4): one NLP whose
hardware (the design values) is shared and which holds, per extra scenario, a copy of every
bin's quasi-static cycle (its own amplitude, windage and preload: the schedule adapts to the
aerodynamics the station meets) and of the static pose loads its hardware must carry.

With scenarios s = 0 … n − 1 (0 the nominal constants, whose bins are the design's own
schedule) and AEP_s each one's method-of-bins AEP, the objective is

- ``expected``: (1/n) Σ AEP_s (the scenarios equally likely);
- ``worst_case``: the chain m_0 = AEP_0, m_s = smin(m_{s−1}, AEP_s) of smooth minima
  (:func:`sailopt.backend.smooth_min`: min(a, b) − τ ln(1 + e^{−|a − b|/τ}), width
  τ = ``worst_case_smoothing_J``), never above the least AEP_s, below it by at most
  (n − 1) τ ln 2, and C^∞ for IPOPT.

Every copy's rows carry the scenario's name (``scenario ring_ar1p0: bin 3 m/s: …``), so the
post-solve settling, which reads rows by their ending, lowers the shared F_qs and F_des only to
what every scenario allows. The quasi-static power model only: a copy of every periodic orbit
per scenario would multiply a build that already takes a minute."""

from __future__ import annotations

import math
from dataclasses import replace

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics import platform as pf
from sailopt.physics import wind
from sailopt.physics.aero_scenarios import scenario

from .quasi_static import quasi_static_bins
from .rows import FORCE_ROW_N, Rows
from .spec import DesignSpec, Site


class _Prefixed:
    """Rows added under a scenario's name."""

    def __init__(self, rows: Rows, prefix: str):
        self._rows, self._prefix = rows, prefix

    def add(self, name, *args, **kwargs):
        self._rows.add(f"{self._prefix}{name}", *args, **kwargs)


def scenario_constants(spec: DesignSpec, copy: int):
    """The model constants of the robust NLP's copy ``copy`` (0: the nominal constants)."""
    k = spec.constants
    if copy == 0:
        return k
    return replace(k, fitted_aero=scenario(spec.aero_scenarios[copy]).applied(k.fitted_aero))


def scenario_copies(spec: DesignSpec, layout, x, design, terms, omega_rad_s, v_sails: list,
                    site: Site, rows: Rows, aep_nominal, cdf, poses, force_legs, loads) -> tuple:
    """Rows of every extra scenario's bins and static pose loads, and (objective AEP (J), the
    scenarios' AEPs (J) as a list, nominal first). ``poses`` the sampled (α, φ) of the static
    rows, ``force_legs`` their distinct legs, ``loads`` (pivot height m, mast length m, mass-centre
    height m, weight vector N, wind at the sail in the operating case m/s, planform area m²) as
    :func:`~.nlp.build_expressions` has them."""
    pivot, mast, l_cm, weight, v_op_sail, area = loads
    geom = design.platform()
    aeps = [aep_nominal]
    for c in range(1, len(spec.aero_scenarios)):
        name = spec.aero_scenarios[c]
        k = scenario_constants(spec, c)
        sspec = replace(spec, constants=k)
        tagged = _Prefixed(rows, f"scenario {name}: ")
        powers, _ = quasi_static_bins(sspec, layout.copy_view(c), x, design, terms, omega_rad_s,
                                      v_sails, site, tagged)
        aeps.append(wind.aep_method_of_bins_J(np.asarray(spec.bin_speeds_m_s),
                                              ca.vertcat(*powers), cdf, spec.hours_per_year))
        aero = k.ring_wing(terms.aspect_ratio, terms.stall_angle_rad)
        for (al, phi), legs in zip(poses, force_legs, strict=True):
            pos, R = pf.tilt_pose(geom, al, phi, pivot)
            J, _L = pf.jacobian_and_lengths(geom, pos, R)
            cl, cd = aero.coefficients(phi)
            q = 0.5 * site.air_density_kg_m3 * v_op_sail**2 * area
            down = ca.DM([-math.sin(al), math.cos(al), 0.0])
            f_aero = q * (cd * down + cl * ca.DM([0.0, 0.0, 1.0]))
            axis = ca.DM(R[:, 2])
            w = ca.vertcat(f_aero + weight, ca.cross(mast * axis, f_aero)
                           + ca.cross(l_cm * axis, weight))
            f = pf.leg_forces_from_jacobian_N(J, w)
            tag = (f"scenario {name}: pose alpha {math.degrees(al):.0f} deg, tilt "
                   f"{math.degrees(phi):+.1f} deg")
            for i in legs:
                rows.add(f"{tag}: leg {i + 1} force within static envelope",
                         ca.vertcat(f[i] - design.leg_force_static_N,
                                    -f[i] - design.leg_force_static_N), -ca.inf, 0.0, "N",
                         FORCE_ROW_N)
    if spec.aero_objective == "expected":
        objective = sum(aeps[1:], aeps[0]) / len(aeps)
    else:
        objective = aeps[0]
        for a in aeps[1:]:
            objective = bk.smooth_min(objective, a, spec.worst_case_smoothing_J)
    return objective, aeps
