"""The duals of a stored design certified with no re-solve (for ``sailopt check``): the stored
point x as an ε-KKT point of the current model, its multipliers recovered by a sparse,
sign-constrained least squares (:func:`sailopt.problems.design.kkt.signed_least_squares`), and
what a result records of its duals compared with them — a design result's folded
sensitivities (:func:`kkt_certificate`) and a Pareto point's full multiplier vectors
(:func:`stored_duals_certificate`).

The KKT conditions of the scaled NLP (CasADi's signs: λ ≥ 0 at an upper bound, ≤ 0 at a lower
one, either at an equality) are checked as an ε-KKT point: stationarity ‖∇f + Jᵀλ_g + λ_x‖∞
and complementarity max |λ_i|·slack_i, both relative to max(1, ‖∇f‖∞) and at most
:data:`KKT_TOL`. The candidate active set is every row and bound within :data:`ACTIVE_TOL`
(scaled) of a bound: an interior-point optimum leaves rows that bind at a slack of order μ/λ
(measured on the shipped periodic design: slacks up to 1e-4 on the windage-rate rows; with only
the rows within 1e-6 stationarity did not close, 6.7e-4), and the complementarity term, a row
of the least squares per candidate, keeps a multiplier off a row that does not bind."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..problems import design as dn
from ..problems.design.kkt import signed_least_squares
from ..problems.design.nlp import ACTIVE_TOL
from .recompute import Check

OBJECTIVE_UNIT = dn.OBJECTIVE_UNITS

KKT_TOL = 1e-6
"""Largest stationarity residual and complementarity (scaled NLP) relative to max(1, ‖∇f‖∞)."""
SENSITIVITY_REL_TOL = 1e-3
"""Relative tolerance of a recorded dual (less accurate than the primal figures; README "The
certificate")."""
SENSITIVITY_FLOOR = 1e-5
"""Absolute floor of that tolerance, relative to the largest recorded dual."""
HELD_WEIGHT = 1e-3
"""A held sum's tie row is weighted 1 / (this × its tolerance): it closes to about this."""
HELD_SLACK = 1e-2
"""A held sum may leave its interval by this fraction of its tolerance (the tie is a weighted
row, not an exact equation)."""


@dataclass(frozen=True)
class KKTSystem:
    """The KKT conditions at a stored point: ``A`` (the candidate rows' Jacobian transposed
    beside the candidate bounds' unit columns, scaled NLP), ``grad`` (∇f), per column its sign
    bounds ``lo``/``hi``, its slack (scaled) and its index among the rows (``rows``) or the
    variables (``bnds``); ``scale`` = max(1, ‖∇f‖∞)."""

    nlp: dn.DesignNLP
    A: sp.csc_matrix
    grad: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    slack: np.ndarray
    rows: np.ndarray
    bnds: np.ndarray
    x_lower: np.ndarray
    scale: float

    @property
    def tol(self) -> float:
        return KKT_TOL * self.scale

    def stationarity(self, lam: np.ndarray) -> float:
        """‖∇f + A λ‖∞ / scale."""
        return float(np.abs(self.grad + self.A @ lam).max(initial=0.0)) / self.scale

    def complementarity(self, lam: np.ndarray) -> float:
        """max |λ_i|·slack_i / scale."""
        return float(np.abs(lam * self.slack).max(initial=0.0)) / self.scale

    def row_multipliers(self, lam: np.ndarray) -> np.ndarray:
        """The full λ_g (one per row of the NLP, scaled rows, CasADi's signs: IPOPT's
        ``lam_g`` convention) of the multipliers ``lam`` of :meth:`solve`: the candidate rows'
        entries in place, 0 off the candidate set (the bounds' entries dropped)."""
        out = np.zeros(len(self.nlp.row_names))
        out[self.rows] = np.asarray(lam, dtype=float)[:len(self.rows)]
        return out

    def solve(self, lo=None, hi=None, extra=None, extra_rhs=None) -> np.ndarray:
        """Multipliers minimising (stationarity / tol)² + Σ (λ_i slack_i / tol)² + ‖E z − e‖²
        within the sign bounds (or the given ``lo``/``hi``), z = (λ, auxiliaries): ``extra``
        (sparse rows E over the k multipliers and any auxiliary columns after them, already
        weighted) and ``extra_rhs`` (e); ``lo``/``hi`` then bound the auxiliaries too.
        Returns z."""
        k = self.A.shape[1]
        n_aux = 0 if extra is None else extra.shape[1] - k
        with_slack = np.flatnonzero(self.slack > 0.0)
        comp = sp.csc_matrix((self.slack[with_slack] / self.tol,
                              (np.arange(len(with_slack)), with_slack)),
                             shape=(len(with_slack), k + n_aux))
        stat = sp.hstack([self.A / self.tol, sp.csc_matrix((self.A.shape[0], n_aux))])
        blocks = [stat, comp]
        rhs = [-self.grad / self.tol, np.zeros(len(with_slack))]
        if extra is not None and extra.shape[0]:
            blocks.append(sp.csc_matrix(extra))
            rhs.append(np.asarray(extra_rhs, dtype=float))
        return signed_least_squares(sp.vstack(blocks, format="csc"), np.concatenate(rhs),
                                    self.lo if lo is None else lo,
                                    self.hi if hi is None else hi)


def kkt_system(spec, inputs, x, limits: dict | None = None) -> KKTSystem:
    """The :class:`KKTSystem` of the stored physical point ``x`` of ``spec``'s NLP."""
    nlp = dn.design_nlp(spec)
    limits = limits or inputs.limits
    t = nlp.kkt_terms(x, inputs.site, limits, inputs.bounds, active_tol=ACTIVE_TOL)
    grad, J = t["grad"], t["jac"]
    rows = np.flatnonzero(t["g_lower"] | t["g_upper"])
    bnds = np.flatnonzero(t["x_lower"] | t["x_upper"])
    A = sp.hstack([J[rows].T, sp.identity(len(grad), format="csc")[:, bnds]]).tocsc()
    # λ ≤ 0 at a lower bound, ≥ 0 at an upper one, either sign at an equality
    lo = np.concatenate([np.where(t["g_lower"][rows], -np.inf, 0.0),
                         np.where(t["x_lower"][bnds], -np.inf, 0.0)])
    hi = np.concatenate([np.where(t["g_upper"][rows], np.inf, 0.0),
                         np.where(t["x_upper"][bnds], np.inf, 0.0)])
    lbg, ubg = nlp.row_bounds(limits)
    lbx, ubx = (b / nlp.x_scale for b in nlp.x_bounds(inputs.bounds))

    def gap(v, lo_b, hi_b, at_lo, at_hi):
        both = at_lo & at_hi
        s = np.where(at_lo, np.abs(v - lo_b), np.abs(hi_b - v))
        return np.where(both, 0.0, s)

    slack = np.concatenate([
        gap(t["g"][rows], lbg[rows], ubg[rows], t["g_lower"][rows], t["g_upper"][rows]),
        gap(t["x"][bnds], lbx[bnds], ubx[bnds], t["x_lower"][bnds], t["x_upper"][bnds])])
    return KKTSystem(nlp, A, grad, lo, hi, slack, rows, bnds, t["x_lower"][bnds],
                     max(1.0, float(np.abs(grad).max(initial=0.0))))


def least_squares_row_multipliers(spec, inputs, x, limits: dict | None = None) -> np.ndarray:
    """The full λ_g (scaled rows, CasADi's signs) of the stored physical point ``x``: the
    sign-constrained least-squares multipliers of its KKT conditions (:meth:`KKTSystem.solve`,
    the ones :func:`kkt_certificate` checks), a deterministic function of ``x``, the limits
    and the bounds alone (no solve, no stored dual)."""
    system = kkt_system(spec, inputs, x, limits)
    return system.row_multipliers(system.solve())


def _family(name: str, unit: str) -> str | None:
    """The folded family a row's sensitivity is reported under (None: a dynamics row)."""
    from . import design_orbits as do

    folded = do.folded_sensitivities([{"constraint": name, "d_objective_d_limit": 1.0,
                                       "unit": unit}])
    return folded[0]["constraint"] if folded else None


def _ekkt_check(system: KKTSystem, lam: np.ndarray, tag: str) -> tuple[Check, float, float]:
    stat, comp = system.stationarity(lam), system.complementarity(lam)
    worst = max(stat, comp)
    return (Check(f"{tag}KKT point without a re-solve: stationarity {stat:.2g} and "
                  f"complementarity {comp:.2g} of the active set's multipliers "
                  f"({len(system.rows)} rows, {len(system.bnds)} bounds within "
                  f"{ACTIVE_TOL:g} of a bound, signs held)", worst, KKT_TOL,
                  "relative to max(1, ‖∇f‖∞)", worst <= KKT_TOL), stat, comp)


def kkt_certificate(spec, inputs, x, stored: list[dict] | None, limits: dict | None = None,
                    where: str = "") -> tuple[list, dict]:
    """The stored point ``x`` as an ε-KKT point, with no re-solve, and its recorded
    sensitivities as multipliers of it.

    ``stored`` (the result's sensitivities, folded per family, largest first, possibly cut to
    the first 40): the same least squares with every recorded family's sensitivity held to its
    value (within :data:`SENSITIVITY_REL_TOL` and the floor) and every other family's
    multipliers to at most the smallest recorded magnitude (all of them when the list is not
    cut) must still close — where the active rows are dependent (the windage trim leaves the
    energy balance and the windage bound both active) the multipliers are not unique, and the
    record is certified when it is *a* set of multipliers of the point.

    Parameters
    ----------
    spec, inputs
        The design NLP's structure and typed inputs (:func:`.design.problem_inputs`).
    x : numpy.ndarray
        The stored design vector (physical units).
    stored : list of dict or None
        The recorded sensitivities (``constraint``, ``d_objective_d_limit``), or None for the
        KKT check only.
    limits : dict, optional
        Limits other than the study's (a Pareto point's ε).
    where : str
        A prefix of every check's name.

    Returns
    -------
    (list of Check, dict)
        The checks and the free solve's ``residual`` (stationarity, relative), ``rows``,
        ``bounds`` and ``lam``.
    """
    system = kkt_system(spec, inputs, x, limits)
    nlp = system.nlp
    tag = f"{where}: " if where else ""
    lam = system.solve()
    check, stat0, comp0 = _ekkt_check(system, lam, tag)
    checks = [check]
    info = {"residual": stat0, "complementarity": comp0, "rows": system.rows,
            "bounds": system.bnds, "lam": lam}
    if stored is None:
        return checks, info
    rows, bnds = system.rows, system.bnds
    f_rows, f_vars = nlp.sensitivity_factors()
    factor = np.concatenate([f_rows[rows], f_vars[bnds]])
    names = [_family(nlp.row_names[i], f"{OBJECTIVE_UNIT[spec.objective]} per "
                     f"{nlp.row_units[i]}") for i in rows]
    names += [_family(f"bound: {nlp.x_names[i]} ({'lower' if low else 'upper'})", "")
              for i, low in zip(bnds, system.x_lower, strict=True)]
    recorded = {s["constraint"]: float(s["d_objective_d_limit"]) for s in stored}
    biggest = max((abs(v) for v in recorded.values()), default=0.0)
    floor = SENSITIVITY_FLOOR * (biggest or abs(nlp.objective_scale))
    cut = min((abs(v) for v in recorded.values()), default=0.0) if len(stored) >= 40 else 0.0
    families = sorted({n for n in names if n is not None})
    # a recorded family below the floor is zero within the tolerance (an interior-point
    # multiplier μ/slack of a row near its bound): it needs no active row to carry it
    unknown = sorted(n for n in set(recorded) - set(families) if abs(recorded[n]) > floor)
    checks += [Check(f"{tag}sensitivity of {n}: recorded {recorded[n]:.6g}, but the row is "
                     "not active at the stored design (its dual is 0)", 0.0, None, "-", False)
               for n in unknown[:12]]
    # every family's sum of multipliers t_n, an auxiliary column bounded to the recorded value
    # within its tolerance σ (an unrecorded family: to at most the smallest recorded magnitude),
    # tied to the multipliers by a row weighted 1 / (HELD_WEIGHT σ): held, not traded against
    # stationarity
    k = len(names)
    e_rows, e_cols, e_vals, t_lo, t_hi, sig, centre, width = [], [], [], [], [], [], [], []
    for j, n in enumerate(families):
        members = np.array([i for i, m in enumerate(names) if m == n])
        s = recorded.get(n, 0.0)
        sigma = SENSITIVITY_REL_TOL * abs(s) + floor + (0.0 if n in recorded else cut)
        w = 1.0 / (HELD_WEIGHT * sigma)
        e_rows += [j] * (len(members) + 1)
        e_cols += [*members.tolist(), k + j]
        e_vals += [*(w * factor[members]).tolist(), -w]
        t_lo.append(s - sigma)
        t_hi.append(s + sigma)
        sig.append(n)
        centre.append(s)
        width.append(sigma)
    nf = len(families)
    E = sp.csc_matrix((e_vals, (e_rows, e_cols)), shape=(nf, k + nf))
    z = system.solve(np.concatenate([system.lo, t_lo]), np.concatenate([system.hi, t_hi]), E,
                     np.zeros(nf))
    held = z[:k]
    stat, comp = system.stationarity(held), system.complementarity(held)
    sums = E[:, :k] @ held * HELD_WEIGHT * np.array(width) if nf else np.zeros(0)
    miss = [(abs(v - c) / w, n) for v, c, w, n in zip(sums, centre, width, sig, strict=True)]
    worst = max(miss, default=(0.0, "-"))
    ok = (stat <= 1.5 * max(KKT_TOL, stat0) and comp <= 1.5 * max(KKT_TOL, comp0)
          and worst[0] <= 1.0 + HELD_SLACK)
    checks.append(Check(
        f"{tag}recorded sensitivities are multipliers of the stored design ({len(recorded)} "
        f"recorded, within {SENSITIVITY_REL_TOL:g} relative + {SENSITIVITY_FLOOR:g} of the "
        "largest; the others at most the smallest recorded)", worst[0], 1.0,
        "tolerances", ok, f"worst: {worst[1]}; stationarity {stat:.3g}, complementarity "
        f"{comp:.3g}"))
    return checks, info


def stored_duals_certificate(spec, inputs, x, lam_x, lam_g, limits: dict | None = None,
                             where: str = "") -> list:
    """A stored point's full multiplier vectors (CasADi's signs, scaled NLP: a Pareto point's
    ``lam_x`` and ``lam_g``) certified as multipliers of its stored x: off the candidate
    active set every stored multiplier is 0 within the floor (:data:`SENSITIVITY_FLOOR` of the
    largest); on it each has the sign its side requires, and the least squares with every
    multiplier held within :data:`SENSITIVITY_REL_TOL` relative + the floor of its stored value
    closes as well as the free one (where the active rows are dependent, the stored vector is
    certified when it is *a* set of multipliers of the point).

    Parameters
    ----------
    spec, inputs
        The design NLP's structure and typed inputs.
    x : numpy.ndarray
        The stored design vector (physical units).
    lam_x, lam_g : numpy.ndarray
        The stored multipliers of the bounds and rows (scaled NLP, CasADi's signs).
    limits : dict, optional
        The point's limits (its ε).
    where : str
        A prefix of every check's name.

    Returns
    -------
    list of Check
    """
    system = kkt_system(spec, inputs, x, limits)
    nlp = system.nlp
    tag = f"{where}: " if where else ""
    lam_x, lam_g = np.asarray(lam_x, dtype=float), np.asarray(lam_g, dtype=float)
    if lam_x.shape != (len(nlp.x_names),) or lam_g.shape != (len(nlp.row_names),):
        return [Check(f"{tag}stored multipliers: {lam_x.size} bounds and {lam_g.size} rows, "
                      f"the model has {len(nlp.x_names)} and {len(nlp.row_names)}", 0.0, None,
                      "-", False)]
    if not (np.all(np.isfinite(lam_x)) and np.all(np.isfinite(lam_g))):
        return [Check(f"{tag}stored multipliers: not all finite", 0.0, None, "-", False)]
    free = system.solve()
    stat0, comp0 = system.stationarity(free), system.complementarity(free)
    biggest = float(max(np.abs(lam_x).max(initial=0.0), np.abs(lam_g).max(initial=0.0)))
    floor = SENSITIVITY_FLOOR * biggest
    names = [f"row {nlp.row_names[i]}" for i in system.rows] + [
        f"bound {nlp.x_names[i]}" for i in system.bnds]
    off = [(abs(float(lam_g[i])), f"row {nlp.row_names[i]}")
           for i in np.setdiff1d(np.arange(len(lam_g)), system.rows)]
    off += [(abs(float(lam_x[i])), f"bound {nlp.x_names[i]}")
            for i in np.setdiff1d(np.arange(len(lam_x)), system.bnds)]
    bad = sorted((v, n) for v, n in off if v > floor)[::-1]
    checks = [Check(f"{tag}stored multiplier of {n}: {v:.6g}, but it is not active at the "
                    "stored x (its multiplier is 0)", v, floor, "-", False) for v, n in bad[:6]]
    stored = np.concatenate([lam_g[system.rows], lam_x[system.bnds]])
    sigma = SENSITIVITY_REL_TOL * np.abs(stored) + floor
    lo = np.maximum(system.lo, stored - sigma)
    hi = np.minimum(system.hi, stored + sigma)
    wrong = np.flatnonzero(lo > hi)
    checks += [Check(f"{tag}stored multiplier of {names[i]}: {stored[i]:.6g} has the wrong sign "
                     "for its side", float(stored[i]), 0.0, "-", False) for i in wrong[:6]]
    if len(wrong):
        return checks
    held = system.solve(lo, hi)
    stat, comp = system.stationarity(held), system.complementarity(held)
    ok = stat <= 1.5 * max(KKT_TOL, stat0) and comp <= 1.5 * max(KKT_TOL, comp0) and not bad
    checks.append(Check(
        f"{tag}stored multipliers ({len(lam_g)} rows, {len(lam_x)} bounds) are multipliers of "
        f"the stored x (each within {SENSITIVITY_REL_TOL:g} relative + {SENSITIVITY_FLOOR:g} of "
        "the largest)", max(stat, comp), 1.5 * max(KKT_TOL, stat0, comp0),
        "relative to max(1, ‖∇f‖∞)", ok,
        f"held: stationarity {stat:.3g}, complementarity {comp:.3g}; free {stat0:.3g}, "
        f"{comp0:.3g}"))
    return checks
