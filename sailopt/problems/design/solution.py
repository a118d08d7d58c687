"""One solve of the design NLP (:class:`DesignSolution`) and what is done with it afterwards:
the objective, the flat directions settled (:func:`trim_windage`, :func:`tighten_leg_rate_bound`:
each returns a new solution), the convergence check."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from sailopt.errors import NotConvergedError
from sailopt.physics import tilt
from sailopt.physics.station import Design, ModelConstants

from .. import portable
from .layout import PERIODIC_STATE_START, bin_parts
from .quasi_static import trimmed_windage
from .spec import DESIGN_NAMES, DesignSpec, Site, tilt_terms_of


@dataclass
class DesignSolution:
    """One solve. ``status``: "optimal", "infeasible" or "not_converged"; ``x`` the physical
    variables named by ``x_names``; ``rows`` (name, value, lower, upper, unit) of every
    constraint at ``x``; ``outputs`` the model's outputs there (SI, named by unit)."""

    status: str
    return_status: str
    iterations: int
    wall_time_s: float
    objective_value: float
    x: np.ndarray
    x_names: list[str]
    lam_x: np.ndarray
    lam_g: np.ndarray
    x_scaled: np.ndarray
    rows: list[tuple[str, float, float, float, str]]
    outputs: dict[str, np.ndarray]
    sensitivities: list[dict] = field(default_factory=list)
    stages: list[dict] = field(default_factory=list)
    n_sails: int = 1
    history: dict = field(default_factory=dict)  # IPOPT per-iteration obj, inf_pr, inf_du
    quasi_static: DesignSolution | None = None  # periodic model: the homotopy's first stage
    starts: list[dict] = field(default_factory=list)  # multi-start: every start's end

    @property
    def ok(self) -> bool:
        return self.status == "optimal"

    def value(self, name: str) -> float:
        """The variable ``name`` (its unit: the name's suffix)."""
        return float(self.x[self.x_names.index(name)])

    def bin_values(self, name: str) -> np.ndarray:
        """Every wind bin's variable ``name`` (e.g. "amplitude_rad"), bin order."""
        out, j = [], 0
        while f"bin{j}_{name}" in self.x_names:
            out.append(self.value(f"bin{j}_{name}"))
            j += 1
        return np.array(out)

    def design(self, constants: ModelConstants | None = None) -> Design:
        """The solution's design as a :class:`~sailopt.physics.station.Design`."""
        return Design(*(self.value(n) for n in DESIGN_NAMES), n_sails=self.n_sails,
                      constants=constants or ModelConstants())

    def with_changes(self, **changes) -> DesignSolution:
        """A copy with some fields replaced."""
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """JSON-safe and exact (:mod:`portable`): a start solved on a Dask worker or stored as
        a point file comes back as the same solution (:meth:`from_dict`)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["quasi_static"] = None if self.quasi_static is None else self.quasi_static.to_dict()
        return portable.encode(out)

    @classmethod
    def from_dict(cls, data: dict) -> DesignSolution:
        d = portable.decode(data)
        d["rows"] = [tuple(r) for r in d["rows"]]
        qs = d.pop("quasi_static")
        return cls(**d, quasi_static=None if qs is None else cls.from_dict(qs))

    def violations(self, tol: float = 1e-6) -> list[tuple[str, float]]:
        """(name, violation in the row's unit), largest relative first."""
        out = []
        for name, v, lo, hi, _unit in self.rows:
            scale = max(1.0, abs(lo) if math.isfinite(lo) else 0.0,
                        abs(hi) if math.isfinite(hi) else 0.0)
            excess = max(lo - v, v - hi, 0.0)
            if excess > tol * scale:
                out.append((name, excess, excess / scale))
        return [(n, e) for n, e, _ in sorted(out, key=lambda t: -t[2])]


def objective_of(spec: DesignSpec, x_phys, outputs: dict) -> float:
    """The study's objective at physical x with the model's outputs there: AEP (J), cost proxy
    (cost units) or the design leg force (N)."""
    if spec.objective == "aep":
        return float(outputs["aep_J"])
    if spec.objective == "cost":
        return float(outputs["cost"])
    return float(x_phys[DESIGN_NAMES.index("leg_force_design_N")])


def _re_evaluated(nlp, sol: DesignSolution, x: np.ndarray, site) -> DesignSolution:
    g, outputs = nlp.evaluate(x, site)
    rows = [(n, float(v), a, b, un) for (n, _, a, b, un), v in zip(sol.rows, g, strict=True)]
    return replace(sol, x=x, outputs=outputs, rows=rows)


def tighten_leg_rate_bound(nlp, sol: DesignSolution, site) -> DesignSolution:
    """The solution with G (m/rad) set to the largest tilt leg rate over every wind direction,
    the value its rows allow at the least. G enters the objective only through the cost (leg
    stroke 2Gβ) and every other row only as G × |·| ≤ limit, so at an optimum where G is above
    that rate the AEP and peak-force objectives are flat in G, its rows have zero multipliers,
    and lowering G keeps the point feasible and optimal: the reported G and cost no longer
    depend on where IPOPT stopped along that flat direction. ``nlp`` the solution's
    :class:`~.nlp.DesignNLP`."""
    rates = [v for name, v, *_ in sol.rows if name.startswith("tilt leg rate within G")]
    G = sol.value("leg_rate_max_m_rad")
    tight = math.sqrt(max(G**2 + max(rates), 0.0))
    if tight >= G:
        return sol
    x = nlp.layout.with_values(sol.x, {"leg_rate_max_m_rad": tight})
    out = _re_evaluated(nlp, sol, x, site)
    return replace(out, objective_value=objective_of(nlp.spec, out.x, out.outputs))


def tighten_static_force_bound(nlp, sol: DesignSolution, site) -> DesignSolution:
    """The solution with the static leg-force envelope F_qs (N) set to the largest static leg
    force over the sampled poses, the least its rows allow. F_qs enters no objective, and every
    other row only through the swing headroom F_des − F_qs, which lowering it widens: at an
    optimum with F_qs above that force, lowering it keeps the point feasible and optimal, and
    the reported F_qs no longer depends on where IPOPT stopped along that flat direction
    (measured on the periodic study: 15,483 N natively, 15,479 N with another libm, at the
    same optimum to 1e-9). ``nlp`` the solution's :class:`~.nlp.DesignNLP`."""
    # rows ±f_i − F_qs ≤ 0: their largest value plus F_qs is the largest |f_i|
    return _lowered_to_rows(nlp, sol, site, "leg_force_static_N", lambda name: name.endswith(
        ("force within static envelope (upper side)", "force within static envelope (lower side)")))


def tighten_design_force_bound(nlp, sol: DesignSolution, site) -> DesignSolution:
    """The solution with the legs' design force F_des (N) lowered to the least its rows allow:
    every row that holds it (survival with the sail folded, static plus swing force) reads
    ``… − F_des ≤ 0``, and the only other place it enters is the cost (leg energy F_des × stroke),
    which lowering it reduces. Where the cost budget is not binding the AEP is flat in F_des and
    the reported value depended on the start (198,603 against 198,634 N between two starts at
    the same 95.536 kWh); where it binds, F_des is already at that least value. ``nlp`` the
    solution's :class:`~.nlp.DesignNLP`."""
    return _lowered_to_rows(nlp, sol, site, "leg_force_design_N",
                            lambda name: "within design force" in name)


def _lowered_to_rows(nlp, sol: DesignSolution, site, variable: str, holds) -> DesignSolution:
    """``variable`` lowered to the least the rows ``holds(name)`` select allow, each of them
    ``… − variable ≤ 0`` (so their largest value plus the variable is that least value)."""
    value = sol.value(variable)
    excess = [v for name, v, *_ in sol.rows if holds(name)]
    tight = max(value + max(excess), 0.0) if excess else value
    if tight >= value:
        return sol
    out = _re_evaluated(nlp, sol, nlp.layout.with_values(sol.x, {variable: tight}), site)
    return replace(out, objective_value=objective_of(nlp.spec, out.x, out.outputs))


_CLOSED_SIDE = "within the cylinder's closed and open lengths (closed side)"
_OPEN_SIDE = "within the cylinder's closed and open lengths (open side)"
_DEAD_LENGTH = "leg stroke within what a cylinder of the closed length gives"


def settle_cylinder_lengths(nlp, sol: DesignSolution, site) -> DesignSolution:
    """The cylinder's closed length L_c (m) raised to the largest the sampled poses allow
    (min L_i less the sampling margin) and its open length L_o (m) set to what a cylinder of
    that closed length gives, 2 L_c − d (d the dead length), at most the legs' length limit. L_c
    and L_o enter no objective and no other row, so the optimum is flat along them (IPOPT ends
    anywhere on 2 L_c − L_o ≥ d: 2.9012 against 2.9014 m between two runs of the periodic study);
    this canonical pair is the longest stroke a cylinder that fits gives, the same on any
    machine. Unchanged when the rows are not there or the pair would not hold."""
    margin = [lo for name, _v, lo, _hi, _u in sol.rows if name.endswith(_CLOSED_SIDE)]
    closed = [v - lo for name, v, lo, _hi, _u in sol.rows if name.endswith(_CLOSED_SIDE)]
    opened = [v - lo for name, v, lo, _hi, _u in sol.rows if name.endswith(_OPEN_SIDE)]
    dead = [lo for name, _v, lo, _hi, _u in sol.rows if name == _DEAD_LENGTH]
    longest = [hi for name, _v, _lo, hi, _u in sol.rows
               if name.endswith(" length") and name.startswith("pose ")]
    if not (closed and opened and dead):
        return sol
    L_c, L_o = sol.value("leg_length_closed_m"), sol.value("leg_length_open_m")
    tight_c = L_c + min(closed)  # rows L_i − L_c ≥ margin
    least_o = L_o - min(opened)  # rows L_o − L_i ≥ margin
    new_o = 2.0 * tight_c - dead[0]
    if longest:  # the pose rows hold the legs the sampling margin inside the length limit
        new_o = min(new_o, min(longest) + margin[0])
    if new_o < least_o:
        return sol
    x = nlp.layout.with_values(sol.x, {"leg_length_closed_m": tight_c,
                                       "leg_length_open_m": new_o})
    out = _re_evaluated(nlp, sol, x, site)
    return out if len(out.violations()) <= len(sol.violations()) else sol


def settle_resting_orbits(nlp, sol: DesignSolution, site) -> DesignSolution:
    """A periodic bin whose orbit does not swing (tilt and rate constant to 1e-7) rests at an
    equilibrium, where the period, the windage ceiling and the preload are flat directions:
    such a bin is set to the canonical rest — windage vented (u_j = u_min, so the law commands
    u_min in every state), period 2π/ω₀ of the rest mode, the preload that centres the rest at
    φ = 0 against the vented sail's moment (k|g|s = M_a(0, 0, u_min)) and every node at rest.
    Kept only where no row is violated more than before."""
    spec, layout = nlp.spec, nlp.layout
    if not spec.periodic:
        return sol
    k = spec.constants
    N, K = spec.n_intervals, spec.degree
    terms = tilt_terms_of(sol.outputs)
    x = np.array(sol.x, dtype=float)
    changed = False
    for j in range(spec.n_bins):
        _T, _s, _u, Z = bin_parts(layout.bin_block(x, j), N, K)
        if np.ptp(Z[0]) > 1e-7 or np.max(np.abs(Z[1])) > 1e-7:
            continue
        q = terms.parameters(float(sol.outputs["wind_at_sail_m_s"][j]), 0.0,
                             float(site.air_density_kg_m3), k.generator_efficiency)
        moment = float(tilt.aero_moment_Nm(0.0, 0.0, k.vented_windage, q, k))
        preload = moment / (sol.value("stiffness_N_m") * float(terms.leg_rate_norm_m_rad))
        block = np.zeros_like(layout.bin_block(x, j))
        block[:PERIODIC_STATE_START] = (2.0 * math.pi / float(sol.outputs["omega_rad_s"]),
                                        preload, k.vented_windage)
        x = layout.with_bin_block(x, j, block)
        changed = True
    if not changed:
        return sol
    out = _re_evaluated(nlp, sol, x, site)
    if len(out.violations()) > len(sol.violations()):
        return sol
    return replace(out, objective_value=objective_of(spec, out.x, out.outputs))


def settle_flat_directions(nlp, sol: DesignSolution, site) -> DesignSolution:
    """G, then F_qs, then F_des lowered to the least their rows allow, the cylinder lengths
    and (periodic) every resting orbit set to canonical values (each a direction along which
    the optimum is flat): the reported design no longer depends on where IPOPT stopped."""
    site = Site.of(site)
    sol = tighten_static_force_bound(nlp, tighten_leg_rate_bound(nlp, sol, site), site)
    sol = tighten_design_force_bound(nlp, sol, site)
    return settle_resting_orbits(nlp, settle_cylinder_lengths(nlp, sol, site), site)


def trim_windage(nlp, sol: DesignSolution, site) -> DesignSolution:
    """The solution with each u_j replaced by the windage that closes its energy balance
    exactly (the objective does not depend on u_j once the balance holds as an inequality:
    :func:`~.quasi_static.trimmed_windage`) and the preload re-centred (quasi-static model)."""
    k = nlp.spec.constants
    layout = nlp.layout
    vented = layout.with_bin_values(sol.x, "windage", [k.vented_windage] * nlp.spec.n_bins)
    _, outs_vented = nlp.evaluate(vented, site)
    windage = [trimmed_windage(layout.bin_value(sol.x, j, "windage"),
                               outs_vented["work_wind_J"][j], sol.outputs, j, k.vented_windage)
               for j in range(nlp.spec.n_bins)]
    x = layout.with_bin_values(sol.x, "windage", windage)
    _, outs = nlp.evaluate(x, site)
    x = layout.with_bin_values(x, "preload_m", outs["preload_target_m"])
    return _re_evaluated(nlp, sol, x, site)


def require_converged(sol: DesignSolution) -> DesignSolution:
    """``sol`` if it is optimal; otherwise :class:`NotConvergedError` with IPOPT's status."""
    if not sol.ok:
        worst = ", ".join(f"{n} ({e:.3g})" for n, e in sol.violations()[:5])
        raise NotConvergedError("design NLP", sol.return_status, worst)
    return sol
