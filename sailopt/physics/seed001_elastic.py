"""Seed 001's elastic coefficient: the leg stiffness c that makes the cyclogram reach a stroke.

The iteration on c of seed 001 §4 over the stages of :mod:`sailopt.physics.seed001` (first
stage, then stage 2 until the stroke is reached), solved by bracketing and Brent's method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from sailopt.errors import NotConvergedError
from sailopt.physics.inputs import check_choice, nonnegative_scalar, positive_scalar
from sailopt.physics.seed000 import SeedWorkingBody, check_working_body
from sailopt.physics.seed001 import STAGE_MODELS, seed001_first_stage, seed001_stage2

# --- the iteration on c --------------------------------------------------------------------------


@dataclass(frozen=True)
class ElasticCoefficientResult:
    """c (N/m) whose stage 2 ends at zero speed after the stroke h_C.

    Only converged results are returned.

    Parameters
    ----------
    c_N_m : float
        c in N/m.
    stroke_m : float
        The stroke reached in m.
    T2_s : float
        The stage-2 time in s.
    iterations : int
        brentq's count.
    converged : bool
        True.
    bracket_N_m : tuple of float
        The bracket used, in N/m.
    """

    c_N_m: float
    stroke_m: float
    T2_s: float
    iterations: int
    converged: bool
    bracket_N_m: tuple[float, float]


def seed001_elastic_coefficient(body: SeedWorkingBody, v_W_m_s, H_s, stroke_m, b_N_s_m=0.0,
                                n_steps=200, model="consistent", reaction="weight",
                                c_bracket_N_m=None, max_expansions=15,
                                rtol=1e-10) -> ElasticCoefficientResult:
    """The paper's iteration on the elastic coefficient (§4).

    The softest c (N/m) for which stage 2 stops exactly after ``stroke_m`` = h_C (m), by brentq on
    h_C(c) − stroke.  Bracket: given, or grown by factors of 4 from the b = 0, R = G estimate
    c0 = M v1²/h_C².  Raises NotConvergedError when no c brackets the stroke (the printed eq. 7
    never stops; with damping b no c ≥ 0 reaches a stroke beyond ≈ M v1/b) or brentq fails.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float
        v_W in m/s.
    H_s : float
        H in s.
    stroke_m : float
        h_C in m.
    b_N_s_m : float, optional
        Damper b in N·s/m.
    n_steps : int, optional
        Stage-1 steps.
    model : str, optional
        "consistent" (default) or "printed".
    reaction : str, float or array_like, optional
        Stage 1's R_iZ.
    c_bracket_N_m : tuple of float, optional
        A bracket in N/m.
    max_expansions : int, optional
        Bracket growth steps.
    rtol : float, optional
        brentq's relative tolerance.

    Returns
    -------
    ElasticCoefficientResult
        c and the stroke it reaches.
    """
    check_working_body(body)
    check_choice("model", model, STAGE_MODELS)
    stroke = positive_scalar("stroke_m", stroke_m)
    b = nonnegative_scalar("b_N_s_m", b_N_s_m)
    s1 = seed001_first_stage(body, v_W_m_s, 0.5 * positive_scalar("H_s", H_s), n_steps, reaction)
    v1, h, r = float(s1.v_m_s[-1]), float(s1.z_m[-1]), s1.R_nZ_N
    if v1 <= 0.0:
        raise ValueError(f"stage 1 ends with speed {v1!r} m/s; stage 2 needs an upward speed")
    what = f"seed 001 elastic coefficient ({model} eq. 7)"

    def excess_m(c):
        s2 = seed001_stage2(body, v1, h, c, b, r, model)
        return (s2.z_end_m - h - stroke) if s2.ended else math.inf

    lo, hi = _bracket(excess_m, body.mass_kg * v1**2 / stroke**2, c_bracket_N_m, max_expansions,
                      what, stroke)
    # a soft end that never turns (inf) becomes a large finite value: brentq then bisects
    finite = 10.0 * stroke

    def objective(c):
        e = excess_m(c)
        return finite if math.isinf(e) else e

    root, info = brentq(objective, lo, hi, rtol=rtol, xtol=1e-14 * hi, full_output=True,
                        disp=False)
    s2 = seed001_stage2(body, v1, h, root, b, r, model)
    if not info.converged or not s2.ended or abs(s2.z_end_m - h - stroke) > 1e-6 * stroke:
        raise NotConvergedError(what, info.flag, f"c = {root!r} N/m gives stroke "
                                f"{s2.z_end_m - h!r} m for a target of {stroke!r} m")
    return ElasticCoefficientResult(c_N_m=float(root), stroke_m=float(s2.z_end_m - h),
                                    T2_s=s2.T_s, iterations=int(info.iterations),
                                    converged=True, bracket_N_m=(float(lo), float(hi)))


def _bracket(excess_m, c0, given, max_expansions, what, stroke):
    """(lo, hi) with excess(lo) > 0 ≥ excess(hi): h_C(c) falls as c grows."""
    if given is not None:
        lo, hi = (positive_scalar("c_bracket_N_m[0]", given[0]),
                  positive_scalar("c_bracket_N_m[1]", given[1]))
        if lo >= hi:
            raise ValueError(f"c_bracket_N_m must be increasing, got {given!r}")
        if not (excess_m(lo) > 0.0 >= excess_m(hi)):
            raise NotConvergedError(what, "no bracket", f"c in [{lo}, {hi}] N/m does not "
                                    f"bracket the stroke {stroke} m")
        return lo, hi
    lo = hi = c0
    if excess_m(c0) > 0.0:
        for _ in range(max_expansions):
            lo, hi = hi, hi * 4.0
            if excess_m(hi) <= 0.0:
                return lo, hi
    else:
        for _ in range(max_expansions):
            lo, hi = lo / 4.0, lo
            if excess_m(lo) > 0.0:
                return lo, hi
    raise NotConvergedError(what, "no bracket", f"no c in [{c0 / 4**max_expansions:.3g}, "
                            f"{c0 * 4**max_expansions:.3g}] N/m stops stage 2 at the stroke "
                            f"{stroke} m")
