"""ε-constraint Pareto fronts of the design NLP: maximise the AEP subject to a sweep of limits on a
second objective (the cost budget by default), each point warm-started from its neighbour's
primal and dual solution, with the NLP built once. Failed points and dominated points are kept
and marked, never dropped."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from . import design as dn
from .design.strategy import SAME_OPTIMUM_REL


@dataclass
class FrontPoint:
    """One ε-constraint solve.

    Parameters
    ----------
    epsilon : float
        The limit value ε (in the limit's unit; cost units for the cost budget).
    n_sails : int
        Number of sails.
    status, return_status : str
        sailopt's and IPOPT's status.
    aep_J : float
        AEP in J.
    cost : float
        Cost proxy (cost units).
    peak_leg_force_N : float
        The legs' design force in N.
    iterations : int
        IPOPT iterations.
    warm : bool
        Whether it was warm-started.
    x, lam_x, lam_g : list of float
        The design vector and its duals (for the next warm start).
    design : dict
        Design value name → value (SI).
    bins : list, optional
        Per bin: [wind at sail m/s, power W, C_D,max].
    planform_area_m2 : float, optional
        Total planform area in m².
    """

    epsilon: float
    n_sails: int
    status: str
    return_status: str
    aep_J: float
    cost: float
    peak_leg_force_N: float
    iterations: int
    warm: bool
    x: list[float]
    lam_x: list[float]
    lam_g: list[float]
    design: dict
    bins: list = field(default_factory=list)  # per bin: [wind at sail m/s, power W, C_D,max]
    planform_area_m2: float = 0.0

    @property
    def ok(self) -> bool:
        """True when the solve's status is optimal."""
        return self.status == "optimal"

    def to_dict(self) -> dict:
        """The point as a plain dict (field name → value).

        Returns
        -------
        dict
            Its fields.
        """
        return dict(self.__dict__)

    @classmethod
    def from_dict(cls, d: dict) -> FrontPoint:
        """The inverse of :meth:`to_dict`.

        Parameters
        ----------
        d : dict
            Field name → value.

        Returns
        -------
        FrontPoint
            The point.
        """
        return cls(**d)


def _point(eps: float, sol: dn.DesignSolution, warm: bool, iterations: int,
           status: str) -> FrontPoint:
    design = {n: float(sol.value(n)) for n in dn.DESIGN_NAMES}
    out = sol.outputs
    bins = [[float(out["wind_at_sail_m_s"][j]), float(out["power_W"][j]),
             float(out["drag_coefficient_max"][j])] for j in range(len(out["power_W"]))]
    return FrontPoint(float(eps), sol.n_sails, status, sol.return_status,
                      float(out["aep_J"]), float(out["cost"]),
                      float(sol.value("leg_force_design_N")), int(iterations), warm,
                      sol.x.tolist(), sol.lam_x.tolist(), sol.lam_g.tolist(), design, bins,
                      float(out["planform_area_m2"]))


def rows_hold(nlp: dn.DesignNLP, sol: dn.DesignSolution, rel_tol: float = 1e-6) -> bool:
    """Every constraint row of ``sol`` within its bounds, to ``rel_tol`` of the row's scale.

    The rows are re-evaluated after the windage trim; the tolerance is IPOPT's on the scaled rows.

    Parameters
    ----------
    nlp : DesignNLP
        The NLP (its ``row_scale``).
    sol : DesignSolution
        The solution.
    rel_tol : float, optional
        Relative tolerance (dimensionless).

    Returns
    -------
    bool
        Whether every row holds.
    """
    for (_, v, lo, hi, _), sc in zip(sol.rows, nlp.row_scale, strict=True):
        slack = rel_tol * float(sc)
        if v < lo - slack or v > hi + slack:
            return False
    return True


def _refined(nlp: dn.DesignNLP, site, limits: dict, bounds: dict,
             sol: dn.DesignSolution) -> tuple[dn.DesignSolution, int]:
    """(the better of a warm chain point ``sol`` and IPOPT cold from its x, the cold solve's
    iterations). A warm start keeps IPOPT near the neighbour's active set and ends at a nearby
    KKT point; cold from the same x the barrier re-centres and can leave it. Measured on the
    shipped front (``pareto_aep_cost``): cold from every converged warm point from ε = 1933 up
    ended 0.5-0.6 % higher (e.g. 104.994 → 105.638 kWh at the chosen point), 18-56
    iterations, 0.6-2.0 s; a softer warm start (μ_init 1e-2, bound push 1e-4) did not."""
    again = nlp.solve(site, limits, bounds, sol.x)
    if not again.ok:
        return sol, again.iterations
    sign = 1.0 if nlp.spec.objective == "aep" else -1.0
    if sign * again.objective_value <= sign * sol.objective_value + SAME_OPTIMUM_REL * abs(
            sol.objective_value):
        return sol, again.iterations
    better = dn.settle_flat_directions(nlp, dn.trim_windage(nlp, again, site), site)
    return better, again.iterations


def epsilon_chain(spec: dn.DesignSpec, site, limits: dict, bounds: dict, design0: dict,
                  epsilons: list[float], limit_name: str = "cost_budget", warm: bool = True,
                  done: list[FrontPoint] | None = None,
                  on_point: Callable[[FrontPoint], None] | None = None,
                  n_starts: int = 1) -> list[FrontPoint]:
    """Solve the NLP of ``spec`` for ``limits[limit_name] = ε`` over ``epsilons`` in order.

    Parameters
    ----------
    spec : DesignSpec
        What fixes the NLP's graph.
    site : Site
        The site (:class:`~sailopt.problems.design.Site`).
    limits, bounds : dict
        Limit name → value and variable name → (lower, upper), SI.
    design0 : dict
        The start design (name → value, SI).
    epsilons : list of float
        The ε values, in the limit's unit.
    limit_name : str, optional
        Which limit is swept (default the cost budget).
    warm : bool, optional
        Each point starts from the previous converged point (x, λ_x, λ_g and IPOPT's warm
        start); a warm solve that fails is retried cold (its iterations count too).
    done : list of FrontPoint, optional
        Points already computed (a resumed chain continues after them).
    on_point : callable, optional
        Called with each new point.
    n_starts : int, optional
        Start designs of each cold solve (:func:`sailopt.problems.design.solve_design`).

    Returns
    -------
    list of FrontPoint
        One point per ε, failed ones included.
    """
    nlp = dn.design_nlp(spec)
    points = list(done or [])
    last = next((p for p in reversed(points) if p.ok), None)
    for eps in epsilons[len(points):]:
        lim = dict(limits) | {limit_name: float(eps)}
        sol, iters, used_warm = None, 0, False
        if warm and last is not None:
            sol = nlp.solve(site, lim, bounds, np.asarray(last.x), np.asarray(last.lam_x),
                            np.asarray(last.lam_g), warm=True)
            iters, used_warm = sol.iterations, True
            if sol.ok:
                sol = dn.settle_flat_directions(nlp, dn.trim_windage(nlp, sol, site), site)
                sol, more = _refined(nlp, site, lim, bounds, sol)
                iters += more
        if sol is None or not sol.ok:
            cold = dn.solve_design(spec, site, lim, bounds, design0, n_starts=n_starts)
            iters += sum(st["iterations"] for st in cold.stages)
            sol, used_warm = cold, False
        # a point whose rows do not hold after the post-solve trim is not a result
        status = sol.status if not sol.ok or rows_hold(nlp, sol) else "violated_after_trim"
        point = _point(eps, sol, used_warm, iters, status)
        points.append(point)
        if point.ok:
            last = point
        if on_point is not None:
            on_point(point)
    return points


def mark_front(points: list[FrontPoint], rel_tol: float = 1e-6) -> list[str]:
    """Label each point "failed", "dominated" or "pareto".

    "failed": not converged or infeasible; "dominated": another converged point has at least its
    AEP at no more cost, and is better in one by more than ``rel_tol``, the solver's relative
    accuracy.

    Parameters
    ----------
    points : list of FrontPoint
        The points.
    rel_tol : float, optional
        Relative tolerance (dimensionless).

    Returns
    -------
    list of str
        One label per point.
    """
    labels = []
    for p in points:
        if not p.ok:
            labels.append("failed")
            continue
        dominated = any(q.ok and q is not p and q.aep_J >= p.aep_J * (1 - rel_tol)
                        and q.cost <= p.cost * (1 + rel_tol)
                        and (q.aep_J > p.aep_J * (1 + rel_tol) or q.cost < p.cost * (1 - rel_tol))
                        for q in points)
        labels.append("dominated" if dominated else "pareto")
    return labels
