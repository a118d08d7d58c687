"""The periodic homotopy's orbit stage bin by bin: with the design held, the bins' orbit rows
share no variable, so each bin is a small NLP of its own (the design, its tilt terms, the wind
at the sail and the site enter as parameters), solved from several start orbits, the best
converged end kept.

Why not one NLP of all bins: solved together, the bins share IPOPT's line search and barrier,
so a rounding-level change in one bin (another CPU's libm) moves every bin's path and the solve
ends at another combination of the bins' local optima. Measured at the shipped periodic study's
third start, design held: 64.09 kWh natively and 69.26 kWh with glibc's FMA/AVX kernels switched
off (``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX``), 213 and 217 iterations. Bin by bin,
several bins have two local orbits (5 m/s: 10.9 and 15.4 W, 6 m/s: 20.5 and 24.7 W at that
design), and each bin's best is what the homotopy continues from. One bin's NLP has about 500
variables: built once per structure (0.5 s), solved in 0.1–0.8 s.
"""

from __future__ import annotations

import types
from dataclasses import dataclass, fields
from functools import lru_cache

import casadi as ca
import numpy as np

from sailopt.physics.station import Design, TiltTerms

from .layout import PERIODIC_STATE_START, VariableLayout
from .nlp import DesignNLP, design_nlp, tilt_terms_of
from .periodic import periodic_bins
from .rows import Rows, resolve_bounds
from .spec import DESIGN_NAMES, DesignSpec, Site, status_of

START_AMPLITUDE_FACTORS = (1.0, 0.5, 1.5)
"""A bin's start orbits: its block with the node states (tilt, rate) scaled by these factors."""

_TILT_FIELDS = tuple(f.name for f in fields(TiltTerms))[:10]  # the terms the orbit rows read
_POWER_SCALE_W = 10.0
_TIE_W = 1e-7  # ends of one optimum differ by rounding: ties within this go to the first start


@dataclass(frozen=True)
class StageRecord:
    """A homotopy stage that is not one NLP solve: its status, iterations (all solves) and
    wall time (s), as a stage table row reads them."""

    return_status: str
    iterations: int
    wall_time_s: float


@dataclass(frozen=True)
class BinOrbitEnd:
    """One start of one bin: the orbit's mean electrical power (W), IPOPT's status and
    iteration count, and the bin's block (physical values, the bin layout)."""

    power_W: float
    return_status: str
    iterations: int
    block: np.ndarray

    @property
    def ok(self) -> bool:
        return status_of(self.return_status) == "optimal"


def _one_bin(spec: DesignSpec, speed_m_s: float):
    # what periodic_bins reads of a spec, for a single bin (a DesignSpec needs two or more)
    return types.SimpleNamespace(
        constants=spec.constants, n_intervals=spec.n_intervals, degree=spec.degree,
        tilt_limit_rad=spec.tilt_limit_rad, node_margin=spec.node_margin,
        floquet_radius=spec.floquet_radius, bin_speeds_m_s=(speed_m_s,))


class BinOrbitNLP:
    """One bin's periodic orbit (the rows of :func:`~.periodic.periodic_bins`, its mean power
    maximised) with the station as parameters: built once per spec, solved per bin and start.

    The parameter vector is the design values (:data:`~.spec.DESIGN_NAMES`), the tilt terms,
    the wind at the sail (m/s) and the site (:class:`~.spec.Site` order)."""

    def __init__(self, spec: DesignSpec, ipopt_options: dict):
        layout = VariableLayout([], spec.bin_variables(), 1)
        self.scale = layout.scales
        n_p = len(DESIGN_NAMES) + len(_TILT_FIELDS) + 1 + len(Site.names())
        p = ca.SX.sym("station", n_p)
        values = [p[i] for i in range(n_p)]
        nd, nt = len(DESIGN_NAMES), len(_TILT_FIELDS)
        design = Design(**dict(zip(DESIGN_NAMES, values[:nd], strict=True)),
                        n_sails=spec.n_sails, constants=spec.constants)
        terms = TiltTerms(**dict(zip(_TILT_FIELDS, values[nd:nd + nt], strict=True)))
        site = Site.from_vector(values[nd + nt + 1:])
        xs = ca.SX.sym("bin_scaled", len(layout))
        rows = Rows()
        powers, _ = periodic_bins(_one_bin(spec, spec.bin_speeds_m_s[0]), layout,
                                  xs * ca.DM(self.scale), design, terms, [values[nd + nt]],
                                  site, rows)
        rows = rows.expanded()
        self._lower, self._upper = rows.lower, rows.upper
        self._row_scale = np.array(rows.scales)
        g = ca.vertcat(*rows.exprs) / ca.DM(self._row_scale)
        self.solver = ca.nlpsol("bin_orbit", "ipopt",
                                {"x": xs, "p": p, "f": -powers[0] / _POWER_SCALE_W, "g": g},
                                {"ipopt": ipopt_options, "print_time": False})

    def solve(self, station: np.ndarray, limits: dict, lbx, ubx, block0) -> BinOrbitEnd:
        """Solve from the physical block ``block0`` within physical bounds ``lbx``/``ubx``."""
        lo, hi = np.asarray(lbx) / self.scale, np.asarray(ubx) / self.scale
        sol = self.solver(x0=np.clip(np.asarray(block0) / self.scale, lo, hi), p=station,
                          lbx=lo, ubx=hi, lbg=resolve_bounds(self._lower, limits) / self._row_scale,
                          ubg=resolve_bounds(self._upper, limits) / self._row_scale)
        stats = self.solver.stats()
        return BinOrbitEnd(-float(sol["f"]) * _POWER_SCALE_W, stats["return_status"],
                           int(stats["iter_count"]), np.asarray(sol["x"]).ravel() * self.scale)


@lru_cache(maxsize=4)
def bin_orbit_nlp(spec: DesignSpec) -> BinOrbitNLP:
    """The bin orbit NLP of a periodic spec, with the periodic design NLP's IPOPT options."""
    return BinOrbitNLP(spec, design_nlp(spec).ipopt_options(warm=True))


def station_parameters(nlp: DesignNLP, x: np.ndarray, site: Site, j: int) -> np.ndarray:
    """The parameter vector of bin ``j``'s orbit NLP at the design of the physical ``x``."""
    _, outs = nlp.evaluate(x, site)
    terms = tilt_terms_of(outs)
    return np.concatenate([np.asarray(nlp.layout.design_part(x), dtype=float),
                           [float(getattr(terms, f)) for f in _TILT_FIELDS],
                           [float(outs["wind_at_sail_m_s"][j])], site.vector()])


def best_orbits(nlp: DesignNLP, x: np.ndarray, site: Site, limits: dict, bounds: dict
                ) -> tuple[np.ndarray, list[list[BinOrbitEnd]]]:
    """Every bin's orbit at the design of ``x`` (physical; the design held), each the best
    converged end of the :data:`START_AMPLITUDE_FACTORS` starts made from the bin's block in
    ``x``; a bin with no converged start keeps its block. Returns (the new x, every end)."""
    spec, layout = nlp.spec, nlp.layout
    solver = bin_orbit_nlp(spec)
    lbx, ubx = nlp.x_bounds(bounds)
    z0 = PERIODIC_STATE_START
    n_state = 2 * spec.n_intervals * (spec.degree + 1)
    out = np.array(x, dtype=float)
    every = []
    for j in range(spec.n_bins):
        sl = layout.bin_slice(j)
        station = station_parameters(nlp, x, site, j)
        ends = []
        for factor in START_AMPLITUDE_FACTORS:
            block = np.array(x[sl], dtype=float)
            block[z0:z0 + n_state] *= factor  # φ and φ̇ at every node: same period, other swing
            ends.append(solver.solve(station, limits, lbx[sl], ubx[sl], block))
        good = [e for e in ends if e.ok]
        if good:
            top = max(e.power_W for e in good)
            out = layout.with_bin_block(out, j, next(e.block for e in good
                                                     if e.power_W >= top - _TIE_W))
        every.append(ends)
    return out, every
