"""What a ``periodic`` design result stores of its orbits, and the constraint rows folded per
family (a periodic NLP has thousands of node rows; the result keeps each family's worst)."""

from __future__ import annotations

import math
import re

import numpy as np

from ..physics.tilt import closed_loop_windage
from ..problems import design as dn
from ..problems.design.periodic import node_times_s
from ..problems.design.quasi_static import guard_amplitude_rad

_NODE = re.compile(r"(, (?:node|interval) \d+| \[\d+\])")


def orbits(sol: dn.DesignSolution, spec: dn.DesignSpec) -> list[dict]:
    """Per bin: period (s), preload (m), the windage law's ceiling (-), neutral tilt (rad), node
    times (s) and states (tilt rad, rate rad/s), the windage the law commands at each node (-),
    the NLP's collocated nontrivial Floquet multiplier (-), cycle-mean electrical power (W) as
    the NLP found them (enough for ``sailopt check`` to re-simulate each orbit)."""
    N, K = spec.n_intervals, spec.degree
    k = spec.constants
    guard = guard_amplitude_rad(spec.tilt_limit_rad, k)
    out = []
    layout = spec.layout()
    for j in range(spec.n_bins):
        T, s, u, Z = dn.bin_parts(layout.bin_block(sol.x, j), N, K)
        terms = dn.tilt_terms_of(sol.outputs)
        q = terms.parameters(float(sol.outputs["wind_at_sail_m_s"][j]),
                             float(sol.outputs["neutral_tilt_rad"][j]), 1.0,
                             k.generator_efficiency)
        commanded = [float(closed_loop_windage(Z[:, i], u, guard, q, k))
                     for i in range(Z.shape[1])]
        out.append({"wind_speed_m_s": float(spec.bin_speeds_m_s[j]), "period_s": T,
                    "preload_m": s, "windage_max": u, "n_intervals": N,
                    "neutral_tilt_rad": float(sol.outputs["neutral_tilt_rad"][j]),
                    "node_time_s": node_times_s(T, N, K).tolist(),
                    "tilt_rad": Z[0].tolist(), "tilt_rate_rad_s": Z[1].tolist(),
                    "windage": commanded,
                    "floquet_radius_nlp": float(sol.outputs["floquet_radius"][j]),
                    "mean_power_W": float(sol.outputs["power_W"][j])})
    return out


def orbit_table(orbit_list: list[dict], drag_bound_W, wind_at_sail_m_s):
    """(header, rows) of the per-bin summary of the periodic model."""
    header = ["wind_speed_m_s", "wind_at_sail_m_s", "period_s", "tilt_min_deg", "tilt_max_deg",
              "neutral_tilt_deg", "windage_min", "windage_max", "power_W", "drag_bound_W"]
    rows = []
    for j, o in enumerate(orbit_list):
        tilt = np.degrees(o["tilt_rad"])
        rows.append([o["wind_speed_m_s"], float(wind_at_sail_m_s[j]), o["period_s"],
                     float(tilt.min()), float(tilt.max()), math.degrees(o["neutral_tilt_rad"]),
                     min(o["windage"]), max(o["windage"]), o["mean_power_W"],
                     float(drag_bound_W[j])])
    return header, rows


def folded_rows(rows, row_scale) -> list[tuple[str, float, float, float, str, float]]:
    """(name, value, lower, upper, unit, scale) with the rows of one family (names that differ
    only by ", node i" or " [i]") folded into their worst member: the largest violation or,
    where all hold, the smallest margin (equalities: the largest |residual|)."""
    groups: dict[str, list] = {}
    for (name, v, lo, hi, unit), sc in zip(rows, row_scale, strict=True):
        groups.setdefault(_NODE.sub("", name), []).append((v, lo, hi, unit, float(sc)))
    out = []
    for name, members in groups.items():
        def badness(m):
            v, lo, hi, _u, sc = m
            if not math.isfinite(v):
                return math.inf  # a NaN row is the worst of its family, never hidden
            if lo == hi:
                return abs(v - lo) / sc
            return max(lo - v if math.isfinite(lo) else -math.inf,
                       v - hi if math.isfinite(hi) else -math.inf) / sc
        v, lo, hi, unit, sc = max(members, key=badness)
        label = name if len(members) == 1 else f"{name} (worst of {len(members)})"
        out.append((label, v, lo, hi, unit, sc))
    return out


_DYNAMICS = (": collocation", ": continuity and periodicity", ": phase,")


def folded_sensitivities(sens: list[dict]) -> list[dict]:
    """Sensitivities per row family: the duals of a family's rows summed (by the envelope
    theorem, the objective's change when every row of the family is relaxed by one unit
    together); the orbit equations (collocation, continuity, phase) are dynamics, not limits,
    and are left out. Largest magnitude first."""
    groups: dict[tuple[str, str], float] = {}
    for s in sens:
        name = s["constraint"]
        if any(tag in name for tag in _DYNAMICS):
            continue
        key = (_NODE.sub("", name), s["unit"])
        groups[key] = groups.get(key, 0.0) + s["d_objective_d_limit"]
    out = [{"constraint": n, "d_objective_d_limit": v, "unit": u} for (n, u), v in groups.items()]
    return sorted(out, key=lambda r: -abs(r["d_objective_d_limit"]))
