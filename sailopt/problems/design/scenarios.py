"""The design under the named aerodynamic scenarios (issue 19, item 4;
:mod:`sailopt.physics.aero_scenarios`): each scenario's AEP with the design's hardware fixed and
the schedule re-optimised, and the parametric sensitivity of the objective to every constant of
the fitted aerodynamic model.

**AEP per scenario.** The scenario's constants replace the fitted model's attached-flow constants
as the values of the NLP's aerodynamic parameters (:func:`scenario_nlp`: one NLP of the
design's structure, built once and re-solved for every scenario; a build per scenario had taken
about 4 s of each scenario's 5–10 s); the design values (sail, mast, platform, springs, PTO, leg ratings,
cylinders) are fixed at the design's (their bounds set to their values) and IPOPT re-optimises
every bin's amplitude, windage and preload of the quasi-static model for the largest AEP,
starting from the design's own schedule (:func:`scenario_solution`). A deterministic function
of the design, so the certificate recomputes it by the same solve. A periodic design is
evaluated in its quasi-static twin (its hardware, the quasi-static cycle): the periodic
model's re-solve per scenario takes minutes.

**Sensitivities.** At an optimum x* with multipliers (λ_g, λ_x) of the design NLP the
objective's derivative with respect to a constant c of the model is, by the envelope theorem,
d f*/dc = ∂L/∂c = ∂f/∂c + λ_gᵀ ∂g/∂c (the bounds do not depend on c; CasADi's sign convention,
scaled NLP). :func:`aero_sensitivities` rebuilds the NLP's objective and rows with the
constants of :data:`~sailopt.physics.aero.FITTED_AERO_CONSTANTS` as CasADi symbols (the very
expressions of :func:`~.nlp.build_expressions`, same row order and scales; the periodic
model's orbit functions take the symbols as an input, :class:`~.periodic.OrbitModel`) and
evaluates ∂f/∂c and ∂g/∂c at x* by automatic differentiation: SX, the whole NLP inlined
(measured on the shipped periodic study, 1586 variables and 9385 rows: built in 1.8 s,
evaluated in 5 ms). Which multipliers λ_g the caller passes is its choice (a quasi-static
design: IPOPT's; a periodic one, whose optimum the certificate does not re-solve: the
least-squares multipliers of the KKT conditions at x*, ``sailopt.studies.design``).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache, partial

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics.aero import FITTED_AERO_CONSTANTS, FITTED_AERO_UNITS, FittedAeroConstants
from sailopt.physics.aero_scenarios import scenario

from .layout import bin_name
from .nlp import DesignNLP, build_expressions, design_nlp
from .periodic import periodic_bins
from .quasi_static import ENERGY_ROW, STABILITY_ROW
from .rows import WORK_ROW_J
from .solution import DesignSolution
from .spec import DESIGN_NAMES, OBJECTIVE_UNITS, DesignSpec, Site, qs_spec


def _plain(spec: DesignSpec) -> DesignSpec:
    """``spec`` as a single-scenario design NLP (nominal objective), whatever its own is."""
    return replace(spec, aero_scenarios=(), aero_objective="nominal")


def scenario_nlp(spec: DesignSpec, name: str) -> tuple[DesignNLP, FittedAeroConstants]:
    """(NLP, constants) that evaluate ``spec``'s designs under scenario ``name``: the
    quasi-static, AEP-maximising, single-scenario NLP of ``spec``, whose p carries the fitted
    model's constants (:func:`~.nlp.takes_aero_parameters`), built once for every scenario,
    and the scenario's constants as its ``aero`` argument (ValueError for a model that is not
    the fitted one)."""
    k = spec.constants
    if k.aero_model != "fitted":
        raise ValueError(f"aerodynamic scenarios are sets of the fitted model's constants; the "
                         f"spec's model is {k.aero_model!r}")
    base = replace(_plain(qs_spec(spec)), objective="aep")
    return design_nlp(base), scenario(name).applied(k.fitted_aero)


def scenario_solution(spec: DesignSpec, name: str, site, limits: dict, bounds: dict,
                      x_design) -> DesignSolution:
    """The design of ``x_design`` (physical x of ``spec``'s NLP, or of its quasi-static twin)
    under scenario ``name``: the design values fixed, the quasi-static schedule re-optimised by
    IPOPT for the largest AEP from the design's own schedule (a periodic design's start: the
    quasi-static start heuristic's schedule at its hardware)."""
    from .strategy import initial_guess

    nlp, aero = scenario_nlp(spec, name)
    x = np.asarray(x_design, dtype=float)
    values = {n: float(x[i]) for i, n in enumerate(DESIGN_NAMES)}
    if spec.robust and not spec.periodic and name in spec.aero_scenarios:
        # a robust NLP's own copy of this scenario's schedule
        own, copy = spec.layout(), spec.aero_scenarios.index(name)
        x0 = np.array(x[:len(nlp.layout)], dtype=float)
        for j in range(spec.n_bins):
            x0[nlp.layout.bin_slice(j)] = x[own.bin_slice(j, copy)]
    elif spec.periodic or len(x) != len(nlp.layout):
        x0 = initial_guess(nlp, values, site, bounds | {n: (v, v) for n, v in values.items()},
                           limits, aero=aero)
    else:
        x0 = x
    fixed = bounds | {n: (v, v) for n, v in values.items()}
    x0 = nlp.layout.with_values(x0, values)
    sol = nlp.solve(site, limits, fixed, x0, aero=aero)
    if sol.ok:
        return sol
    # a bin this scenario's wind cannot swing, or not stably, has only the isolated rest β = 0,
    # which IPOPT approaches without reaching (as in the design's own solve, strategy._dead_bins);
    # with the hardware fixed the bins share no variable, so the bins whose energy balance or
    # stability row IPOPT left violated and the design's resting ones are held at rest and the
    # others re-optimised
    tol = WORK_ROW_J * 1e-6
    amplitudes = nlp.layout.bin_values(x0, "amplitude_rad")
    rest = {j for j, b in enumerate(amplitudes) if b == 0.0}
    for attempt in range(nlp.spec.n_bins):  # until it converges or no further bin is violated
        bad = {name.split(":")[0] for name, value, _lo, hi, *_ in sol.rows
               if value > float(hi) + tol and name.endswith((ENERGY_ROW, STABILITY_ROW))}
        more = {j for j, v in enumerate(nlp.spec.bin_speeds_m_s) if f"bin {v:g} m/s" in bad}
        if attempt > 0 and not more - rest:
            break
        rest |= more
        held = fixed | {bin_name(j, "amplitude_rad"): (0.0, 0.0) for j in rest}
        sol = nlp.solve(site, limits, held, nlp.layout.with_bin_values(
            x0, "amplitude_rad", [0.0 if j in rest else b for j, b in enumerate(amplitudes)]),
            aero=aero)
        if sol.ok:
            break
    return sol


@lru_cache(maxsize=8)
def _parametric(spec: DesignSpec) -> ca.Function:
    """(x scaled, p, c) → (∂f/∂c, ∂g/∂c) of ``spec``'s NLP (scaled objective and rows) with
    the fitted model's constants c (:data:`FITTED_AERO_CONSTANTS` order) as symbols (the
    periodic model's orbit functions with c as their input)."""
    nlp = design_nlp(spec)
    c = ca.SX.sym("c", len(FITTED_AERO_CONSTANTS))
    fitted = FittedAeroConstants(**{n: c[i] for i, n in enumerate(FITTED_AERO_CONSTANTS)})
    sym_spec = replace(spec, constants=replace(spec.constants, fitted_aero=fitted))
    xs = ca.SX.sym("x_scaled", len(nlp.x_names))
    site, p = Site.symbols()
    x = xs * ca.DM(nlp.x_scale)
    bins = partial(periodic_bins, constants=c) if spec.periodic else None
    rows, outputs = build_expressions(sym_spec, x, site, bins)
    rows = rows.expanded()
    g = ca.vertcat(*rows.exprs) / ca.DM(nlp.row_scale)
    objective = {"aep": outputs["aep_J"], "cost": outputs["cost"],
                 "peak_leg_force": nlp.layout.value(x, "leg_force_design_N")}[spec.objective]
    f = objective / nlp.objective_scale
    return ca.Function("aero_parametric", [xs, p, c],
                       [ca.jacobian(f, c), ca.jacobian(g, c)])


def aero_sensitivities(spec: DesignSpec, site, x_phys, lam_g) -> list[dict]:
    """d(objective)/dc for every constant c of the fitted model (:data:`FITTED_AERO_CONSTANTS`)
    at the optimum ``x_phys`` of ``spec``'s NLP with its row multipliers ``lam_g`` (CasADi's
    signs, scaled rows): ∂L/∂c in the objective's unit per the constant's unit, with the
    constant's value and the elasticity (c/f) df/dc (-) where f ≠ 0."""
    if spec.constants.aero_model != "fitted":
        return []
    nlp = design_nlp(spec)
    x = np.asarray(x_phys, dtype=float)
    values = spec.constants.fitted_aero.values()
    c0 = np.array([float(values[n]) for n in FITTED_AERO_CONSTANTS])
    df, dg = _parametric(spec)(x / nlp.x_scale, Site.of(site).vector(), c0)
    grad = bk.to_numpy(df).ravel() + bk.to_numpy(dg).T @ np.asarray(lam_g, dtype=float).ravel()
    total = grad * nlp.objective_scale
    objective = float(nlp.evaluate(x, site)[1]["aep_J"]) if spec.objective == "aep" else None
    unit = OBJECTIVE_UNITS[spec.objective]
    out = []
    for name, value, d in zip(FITTED_AERO_CONSTANTS, c0, total, strict=True):
        row = {"constant": name, "value": float(value), "d_objective_d_constant": float(d),
               "unit": f"{unit} per {FITTED_AERO_UNITS[name]}"}
        row["elasticity"] = (float(d * value / objective) if objective else None)
        out.append(row)
    return out
