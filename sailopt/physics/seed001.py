"""Seed 001's cyclogram model (Sholanov et al. 2018, EAI Energy Web, §4 eqs. 3–9, Fig. 3), as
printed and in consistent form.

One coordinate for all four stages: z (m), the height of the mass centre S above its rest position,
positive up (seed 001's z_s along O_1^0 Z_0); v = ż (m/s).  G = M g > 0 (N).

* Stage 1 (eq. 6), t ∈ [0, T1], T1 = H/2 with H the wind-pulsation period: impulse quantisation of
  eq. 4, Δv_i = (1/M)[A1 (v_W − Σ_{j<i} Δv_j)² − G + R_iZ] Δt, Δt = T1/n, A1 = c_A ½ ρ S_P (the
  printed sum "Σ_{i=1}^{i−1}" reuses i; read as j < i).  The paper never says what R_iZ is; see
  :func:`seed001_first_stage`.  As printed, the relative wind (v_W − ż)² subtracts a *vertical*
  sail speed from a *horizontal* wind; a consistent apparent wind would be v_W ŷ − ż ẑ, of speed
  √(v_W² + ż²), with the lift normal to it.  Eq. 4 subtracts R_y in the z equation; eq. 6 adds R_iZ.
* Stage 2 (eq. 7) as printed, M z̈ − b ż − c(z − h) − G + R_nZ = 0, i.e.
  M z̈ = b ż + c(z − h) + G − R_nZ: spring and damper push *along* the motion (characteristic
  roots of M s² − b s − c = 0 are real, one positive), so the sail never stops.  Consistent:
  M z̈ + b ż + c(z − h) + G − R_nZ = 0 (spring free at z = h), ends when ż = 0 at z = h + h_C.
* Stage 3 (eq. 8) as printed, M z̈ − b ż + c(h_c − z) + G − R_Z = 0.  Its spring term is the
  remaining spring force only if its z is ζ, the distance travelled back from the turnaround
  (h_c = h_C); rewritten in the upward z this is exactly printed eq. 7 again (with R_Z), so it
  moves away instead of returning.  Consistent: the same equation as consistent stage 2, from
  (h + h_C, 0) down to z = h (spring relaxed), end speed v3 < 0.
* Stage 4 (eq. 9), M z̈ + G − R_Z = 0, is consistent as printed: the paper's uniformly retarded
  motion from v3 to 0 over the distance h gives z̈ = v3²/(2h) (upward), R_Z = G + M z̈.

Every stage uses the form M z̈ + β ż + κ (z − h) + f0 = 0: consistent (β, κ, f0) = (b, c, G − R),
printed (−b, −c, −(G − R)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from sailopt import backend as bk
from sailopt.errors import NotConvergedError
from sailopt.physics.inputs import check_choice, finite_scalar, nonnegative_scalar, positive_scalar
from sailopt.physics.seed000 import SeedWorkingBody, check_working_body

STAGE_MODELS = ("printed", "consistent")
FIRST_STAGE_REACTIONS = ("weight", "uniform_acceleration")


def _steps(n_steps) -> int:
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise ValueError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    return int(n_steps)


# --- stage 1: eq. 6 -----------------------------------------------------------------------------


def seed001_A1(body: SeedWorkingBody) -> float:
    """A1 = c_A ½ ρ S_P (N·s²/m²), seed 001 eq. 6.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.

    Returns
    -------
    float
        A1 in N·s²/m².
    """
    check_working_body(body)
    return body.c_A * 0.5 * body.air_density_kg_m3 * body.sail_area_m2


def seed001_lift_N(body: SeedWorkingBody, v_W_m_s, v_z_m_s):
    """Seed 001 eq. 4's lift A1 (v_W − ż)² (N) with the relative wind as printed.

    A vertical sail speed ż subtracted from the horizontal wind v_W.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s, v_z_m_s : float or SX/MX
        v_W and ż in m/s.

    Returns
    -------
    float or SX/MX
        The lift in N.
    """
    return seed001_A1(body) * (v_W_m_s - v_z_m_s) ** 2


def seed001_velocity_increment_m_s(body: SeedWorkingBody, v_W_m_s, v_before_m_s, R_iZ_N, dt_s):
    """One step of seed 001 eq. 6: Δv_i = (1/M)[A1 (v_W − v_before)² − G + R_iZ] Δt (m/s).

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float or SX/MX
        v_W in m/s.
    v_before_m_s : float or SX/MX
        v_before = Σ_{j<i} Δv_j in m/s.
    R_iZ_N : float or SX/MX
        R_iZ in N.
    dt_s : float or SX/MX
        Δt in s.

    Returns
    -------
    float or SX/MX
        Δv_i in m/s.
    """
    lift_N = seed001_lift_N(body, v_W_m_s, v_before_m_s)
    return (lift_N - body.weight_N + R_iZ_N) * dt_s / body.mass_kg


@dataclass(frozen=True)
class FirstStageResult:
    """Stage 1 of the cyclogram (eq. 6).

    Parameters
    ----------
    reaction : str
        How R_iZ was set ("weight", "uniform_acceleration" or "given").
    dt_s : float
        Δt in s.
    t_s, v_m_s, z_m : numpy.ndarray
        At the n + 1 step ends (v_i = Σ_{j≤i} Δv_j, z by the trapezoidal rule), in s, m/s, m.
    R_iZ_N : numpy.ndarray
        R_iZ per step (n) in N.
    R_nZ_N : float
        R_iZ at i = n in N.
    h_uniform_m : float
        a T1²/2 with a = v_W/T1, the seed's h, in m.
    """

    reaction: str
    dt_s: float
    t_s: np.ndarray
    v_m_s: np.ndarray
    z_m: np.ndarray
    R_iZ_N: np.ndarray
    R_nZ_N: float
    h_uniform_m: float


def seed001_first_stage(body: SeedWorkingBody, v_W_m_s, T1_s, n_steps,
                        reaction="weight") -> FirstStageResult:
    """Seed 001 eq. 6 quantised over n steps of Δt = T1/n.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float
        v_W in m/s.
    T1_s : float
        T1 in s.
    n_steps : int
        n (≥ 1).
    reaction : str, float or array_like, optional
        The paper leaves R_iZ open: ``"weight"``: R_iZ = G, the platform carries the weight, the G
        terms cancel and eq. 6 is explicit Euler for M v̇ = A1 (v_W − v)²;
        ``"uniform_acceleration"``: the paper's "uniformly accelerated" stage, a = v_W/T1
        prescribed and eq. 6 solved for R_iZ = M a − A1 (v_W − v_{i−1})² + G (the platform force
        that keeps it); or a number / n numbers (N): the given reactions.

    Returns
    -------
    FirstStageResult
        The stage.
    """
    check_working_body(body)
    v_w = positive_scalar("v_W_m_s", v_W_m_s)
    t1 = positive_scalar("T1_s", T1_s)
    n = _steps(n_steps)
    dt = t1 / n
    accel = v_w / t1
    if isinstance(reaction, str):
        check_choice("reaction", reaction, FIRST_STAGE_REACTIONS)
        given = np.full(n, body.weight_N)
        name = reaction
    else:
        try:
            values = np.asarray(reaction, dtype=float).ravel()
        except (TypeError, ValueError):
            values = np.array([np.nan])
        if values.size not in (1, n) or not np.isfinite(values).all():
            raise ValueError(f"reaction must be {FIRST_STAGE_REACTIONS}, a finite number or "
                             f"{n} finite numbers (N), got {reaction!r}")
        given = np.broadcast_to(values, (n,)).copy()
        name = "given"
    v = np.zeros(n + 1)
    r = given
    for i in range(1, n + 1):
        if name == "uniform_acceleration":
            r[i - 1] = (body.mass_kg * accel - float(seed001_lift_N(body, v_w, v[i - 1]))
                        + body.weight_N)
        v[i] = v[i - 1] + float(seed001_velocity_increment_m_s(body, v_w, v[i - 1], r[i - 1], dt))
    z = np.concatenate(([0.0], np.cumsum(0.5 * (v[:-1] + v[1:]) * dt)))
    return FirstStageResult(reaction=name, dt_s=dt, t_s=np.linspace(0.0, t1, n + 1), v_m_s=v,
                            z_m=z, R_iZ_N=r, R_nZ_N=float(r[-1]),
                            h_uniform_m=0.5 * accel * t1**2)


# --- stages 2–4: eqs. 7–9 ----------------------------------------------------------------------


def _coefficients(model, b, c, G, R):
    check_choice("model", model, STAGE_MODELS)
    if model == "consistent":
        return b, c, G - R
    return -b, -c, -(G - R)


def seed001_stage2_acceleration_m_s2(body: SeedWorkingBody, z_m, zdot_m_s, h_m, c_N_m, b_N_s_m,
                                     R_nZ_N, model="consistent"):
    """z̈ (m/s²) of seed 001 eq. 7.

    Printed: M z̈ = b ż + c(z − h) + G − R_nZ; consistent: M z̈ = −b ż − c(z − h) − G + R_nZ.
    Also eq. 8 for the return (R_nZ → R_Z), see module note.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    z_m, zdot_m_s : float
        z in m and ż in m/s.
    h_m : float
        h in m.
    c_N_m, b_N_s_m : float
        Spring c in N/m and damper b in N·s/m.
    R_nZ_N : float
        R_nZ in N.
    model : str, optional
        "consistent" (default) or "printed".

    Returns
    -------
    float
        z̈ in m/s².
    """
    check_working_body(body)
    beta, kappa, f0 = _coefficients(model, b_N_s_m, c_N_m, body.weight_N, R_nZ_N)
    return -(beta * zdot_m_s + kappa * (z_m - h_m) + f0) / body.mass_kg


def seed001_stage2_characteristic_roots(body: SeedWorkingBody, c_N_m, b_N_s_m,
                                        model="consistent") -> np.ndarray:
    """Roots s (1/s) of M s² + β s + κ = 0 for stage 2.

    Printed M s² − b s − c (real, one > 0 for c > 0: exponential growth), consistent M s² + b s + c
    (Re s ≤ 0).

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    c_N_m, b_N_s_m : float
        Spring c in N/m and damper b in N·s/m.
    model : str, optional
        "consistent" (default) or "printed".

    Returns
    -------
    numpy.ndarray
        The two roots in 1/s.
    """
    check_working_body(body)
    beta, kappa, _ = _coefficients(model, nonnegative_scalar("b_N_s_m", b_N_s_m),
                                   nonnegative_scalar("c_N_m", c_N_m), 0.0, 0.0)
    return np.roots([body.mass_kg, beta, kappa])


@dataclass(frozen=True)
class StageResult:
    """One ODE stage.

    Arrays at solver steps.

    Parameters
    ----------
    equation : str
        Which equation and model.
    ended : bool
        Its end event (stage 2: ż = 0; stage 3: z back at h) came before the horizon; otherwise
        the values are those at the horizon.
    T_s : float
        Duration in s.
    z_end_m, v_end_m_s : float
        End position (m) and speed (m/s).
    damper_work_J : float
        ∫ b ż² dt in J: dissipated in the consistent form, fed in by the printed signs.
    t_s, z_m, v_m_s : numpy.ndarray
        Time (s), position (m) and speed (m/s).
    """

    equation: str
    ended: bool
    T_s: float
    z_end_m: float
    v_end_m_s: float
    damper_work_J: float
    t_s: np.ndarray
    z_m: np.ndarray
    v_m_s: np.ndarray


def _horizon_s(body, b, c, t_max_s):
    if t_max_s is not None:
        return positive_scalar("t_max_s", t_max_s)
    if c > 0.0:
        return 4.0 * math.pi * math.sqrt(body.mass_kg / c)  # two undamped periods
    if b > 0.0:
        return 20.0 * body.mass_kg / b
    raise ValueError("t_max_s is needed when c_N_m = 0 and b_N_s_m = 0")


def _linear_stage(body, model, b, c, R, h, z0, v0, t_max, event_kind, equation):
    beta, kappa, f0 = _coefficients(model, b, c, body.weight_N, R)
    m = body.mass_kg

    def rhs(_t, y):
        return [y[1], -(beta * y[1] + kappa * (y[0] - h) + f0) / m, b * y[1] * y[1]]

    def event(_t, y):
        return y[1] if event_kind == "turnaround" else y[0] - h

    event.terminal = True
    event.direction = -1.0
    sol = solve_ivp(rhs, (0.0, t_max), [z0, v0, 0.0], method="DOP853", rtol=1e-11,
                    atol=1e-12, events=event)
    if sol.status == -1:
        raise NotConvergedError(f"seed 001 {equation}", "integration failed", sol.message)
    ended = sol.status == 1
    t_end, y_end = (sol.t_events[0][0], sol.y_events[0][0]) if ended else (sol.t[-1],
                                                                              sol.y[:, -1])
    return StageResult(equation=equation, ended=ended, T_s=float(t_end), z_end_m=float(y_end[0]),
                       v_end_m_s=float(y_end[1]), damper_work_J=float(y_end[2]), t_s=sol.t,
                       z_m=sol.y[0], v_m_s=sol.y[1])


def _stage_inputs(c_N_m, b_N_s_m, R_N, h_m):
    return (nonnegative_scalar("c_N_m", c_N_m), nonnegative_scalar("b_N_s_m", b_N_s_m),
            finite_scalar("R_N", R_N), finite_scalar("h_m", h_m))


def seed001_stage2(body: SeedWorkingBody, v0_m_s, h_m, c_N_m, b_N_s_m, R_nZ_N,
                   model="consistent", t_max_s=None) -> StageResult:
    """Stage 2 (eq. 7): from z = h at speed v0 > 0 until ż = 0 (turnaround at h + h_C).

    Or until ``t_max_s`` (default two undamped periods 4π√(M/c)). Spring c free at z = h.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v0_m_s : float
        v0 in m/s.
    h_m : float
        h in m.
    c_N_m, b_N_s_m : float
        Spring c in N/m and damper b in N·s/m.
    R_nZ_N : float
        Reaction R_nZ from stage 1 in N.
    model : str, optional
        "printed" (never returns, ``ended`` stays False) or "consistent" (default).
    t_max_s : float, optional
        Horizon in s.

    Returns
    -------
    StageResult
        The stage.
    """
    check_working_body(body)
    c, b, r, h = _stage_inputs(c_N_m, b_N_s_m, R_nZ_N, h_m)
    v0 = positive_scalar("v0_m_s", v0_m_s)
    return _linear_stage(body, model, b, c, r, h, h, v0, _horizon_s(body, b, c, t_max_s),
                         "turnaround", f"stage 2 (eq. 7, {model})")


def seed001_stage3(body: SeedWorkingBody, z_turn_m, h_m, c_N_m, b_N_s_m, R_Z_N,
                   model="consistent", t_max_s=None) -> StageResult:
    """Stage 3 (eq. 8): from rest at the turnaround z_turn > h until z is back at h.

    The spring is then relaxed; speed v3 = ``v_end_m_s`` < 0 there.  Printed eq. 8 in the reading
    of the module note is printed eq. 7 with R_Z; it moves away and ``ended`` stays False.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    z_turn_m, h_m : float
        z_turn and h in m.
    c_N_m, b_N_s_m : float
        Spring c in N/m and damper b in N·s/m.
    R_Z_N : float
        R_Z in N.
    model : str, optional
        "consistent" (default) or "printed".
    t_max_s : float, optional
        Horizon in s.

    Returns
    -------
    StageResult
        The stage.
    """
    check_working_body(body)
    c, b, r, h = _stage_inputs(c_N_m, b_N_s_m, R_Z_N, h_m)
    z_turn = finite_scalar("z_turn_m", z_turn_m)
    if z_turn <= h:
        raise ValueError(f"z_turn_m must exceed h_m={h!r}, got {z_turn_m!r}")
    return _linear_stage(body, model, b, c, r, h, z_turn, 0.0, _horizon_s(body, b, c, t_max_s),
                         "back_at_h", f"stage 3 (eq. 8, {model})")


def seed001_stage4(body: SeedWorkingBody, v3_m_s, h_m):
    """Stage 4 (eq. 9, M z̈ + G − R_Z = 0), uniformly retarded from v3 to rest over h.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v3_m_s : float or SX/MX
        v3 in m/s (downward).
    h_m : float or SX/MX
        The distance h in m.

    Returns
    -------
    zddot_m_s2 : float or SX/MX
        z̈ = v3²/(2h) in m/s².
    T4_s : float or SX/MX
        T4 = 2h/|v3| in s.
    R_Z_N : float or SX/MX
        R_Z = G + M z̈ in N.
    """
    check_working_body(body)
    if not bk.is_symbolic(h_m):
        positive_scalar("h_m", h_m)
    if not bk.is_symbolic(v3_m_s) and finite_scalar("v3_m_s", v3_m_s) == 0.0:
        raise ValueError("v3_m_s must be non-zero: stage 4 starts moving")
    accel = v3_m_s**2 / (2.0 * h_m)
    return accel, 2.0 * h_m / bk.fabs(v3_m_s), body.weight_N + body.mass_kg * accel


@dataclass(frozen=True)
class CyclogramResult:
    """The four stages of seed 001 Fig. 3.

    Parameters
    ----------
    model : str
        "printed" or "consistent".
    T1_s : float
        Stage-1 time in s.
    h_m : float
        The stage-1 displacement in m.
    stage1 : FirstStageResult
        Stage 1.
    stage2 : StageResult
        Stage 2.
    stage3 : StageResult or None
        Stage 3.
    stage4_deceleration_m_s2, stage4_T_s, stage4_R_Z_N : float or None
        Stage 4's z̈ (m/s²), time (s) and R_Z (N).
    returned : bool
        Stages 2 and 3 reached their ends and stage 4 brought S back to z = 0; otherwise the later
        stages are None and ``note`` says why.
    period_s : float or None
        T1 + T2 + T3 + T4 in s when returned.
    note : str
        What happened.
    """

    model: str
    T1_s: float
    h_m: float
    stage1: FirstStageResult
    stage2: StageResult
    stage3: StageResult | None
    stage4_deceleration_m_s2: float | None
    stage4_T_s: float | None
    stage4_R_Z_N: float | None
    returned: bool
    period_s: float | None
    note: str


def seed001_cyclogram(body: SeedWorkingBody, v_W_m_s, H_s, c_N_m, b_N_s_m=0.0, n_steps=200,
                      model="consistent", reaction="weight", R_Z_return_N=None,
                      t_max_s=None) -> CyclogramResult:
    """Seed 001's cyclogram (Fig. 3): the four stages in turn.

    Stage 1 (eq. 6) over T1 = H/2, stage 2 (eq. 7) from the stage-1 end speed (the paper says v_W,
    which the "uniform_acceleration" reading reaches), stage 3 (eq. 8) with R_Z = ``R_Z_return_N``
    (default G), stage 4 (eq. 9).  Stage 1 is eq. 6 for both models; ``model`` picks stages 2–3.

    Parameters
    ----------
    body : SeedWorkingBody
        The working body.
    v_W_m_s : float
        v_W in m/s.
    H_s : float
        H, the wind-pulsation period (not given in the paper), in s.
    c_N_m, b_N_s_m : float
        Spring c in N/m and damper b in N·s/m.
    n_steps : int, optional
        Stage-1 steps.
    model : str, optional
        "consistent" (default) or "printed".
    reaction : str, float or array_like, optional
        Stage 1's R_iZ (:func:`seed001_first_stage`).
    R_Z_return_N : float, optional
        R_Z of stage 3 in N.
    t_max_s : float, optional
        Horizon of stages 2 and 3 in s.

    Returns
    -------
    CyclogramResult
        The stages.
    """
    check_working_body(body)
    check_choice("model", model, STAGE_MODELS)
    t1 = 0.5 * positive_scalar("H_s", H_s)
    s1 = seed001_first_stage(body, v_W_m_s, t1, n_steps, reaction)
    h = float(s1.z_m[-1])
    r_return = body.weight_N if R_Z_return_N is None else finite_scalar("R_Z_return_N", R_Z_return_N)
    s2 = seed001_stage2(body, s1.v_m_s[-1], h, c_N_m, b_N_s_m, s1.R_nZ_N, model, t_max_s)

    def partial(s3, note):
        return CyclogramResult(model, t1, h, s1, s2, s3, None, None, None, False, None, note)

    if not s2.ended:
        return partial(None, f"stage 2 ({model}) never reached zero speed within "
                             f"{s2.T_s:.4g} s (speed {s2.v_end_m_s:.4g} m/s at the horizon)")
    s3 = seed001_stage3(body, s2.z_end_m, h, c_N_m, b_N_s_m, r_return, model, t_max_s)
    if not s3.ended:
        return partial(s3, f"stage 3 ({model}) never came back to z = h within {s3.T_s:.4g} s")
    accel, t4, r4 = seed001_stage4(body, s3.v_end_m_s, h)
    return CyclogramResult(model, t1, h, s1, s2, s3, float(accel), float(t4), float(r4), True,
                           t1 + s2.T_s + s3.T_s + float(t4), "returned to the start")
