"""Start designs of a multi-start (issue 18): the study's start and either ±10 % scalings of it
(:func:`perturbed_designs`, the shipped studies' default) or a scrambled Sobol sample over the
whole ``bounds`` box of the design values and each bin's schedule (:func:`space_filling_designs`),
and the ends grouped by basin (:func:`basins_of`).

A start design is a dict of floats by name: the design values (:data:`~.spec.DESIGN_NAMES`) and,
for a space-filling start, each bin's amplitude as a fraction of the admissible one
(``bin{j}_amplitude_fraction``) and its windage (``bin{j}_windage``), which
:func:`~.strategy.initial_guess` takes where they are given."""

from __future__ import annotations

import math

import numpy as np

from .layout import bin_name

START_SAMPLINGS = ("perturbed", "space_filling")
"""How the extra starts of a multi-start are drawn (a study's ``start_sampling``)."""
DEFAULT_SEED = 20261213
"""The seed of the start draws when a study gives none (the perturbed starts' historic one)."""
LOG_SCALE_UNITS = ("N", "N/m", "N·s/m")
"""Units of the design values drawn uniformly in log: forces, stiffness, damping span decades."""
LOG_SCALE_SPAN = 100.0
"""Any other value whose bounds (both > 0) span at least this ratio is drawn in log too."""
LOWER_FLOOR = 1e-3
"""A bound of 0 on a value the model needs positive is drawn from this fraction of the upper."""
INNER_OUTER_MAX = 0.8
"""A drawn inner diameter is at most this fraction of the drawn outer (d < D, a torus)."""
SECTION_CHORD_MAX = 0.9
"""A drawn section height is at most this fraction of the radial chord (D − d)/2."""
AMPLITUDE_FRACTION = (0.1, 0.9)
"""The range of each bin's start amplitude, as a fraction of the admissible amplitude."""
AMPLITUDE_KEY = "amplitude_fraction"
WINDAGE_KEY = "windage"


def perturbed_designs(design0: dict, n_extra: int = 2, relative: float = 0.1,
                      seed: int = DEFAULT_SEED) -> list[dict]:
    """``design0`` and ``n_extra`` copies with every value scaled by a factor drawn uniformly
    in [1 − relative, 1 + relative] (fixed seed, so every run uses the same starts)."""
    rng = np.random.default_rng(seed)
    names = sorted(design0)
    out = [dict(design0)]
    for _ in range(n_extra):
        factors = rng.uniform(1.0 - relative, 1.0 + relative, len(names))
        out.append({n: float(design0[n]) * f for n, f in zip(names, factors, strict=True)})
    return out


def log_scaled(name: str, unit: str, low: float, high: float) -> bool:
    """Whether the design value ``name`` (its ``unit``) is drawn uniformly in log between its
    bounds: forces, stiffness and damping (:data:`LOG_SCALE_UNITS`), and any value whose
    positive bounds span :data:`LOG_SCALE_SPAN` or more."""
    if high <= 0.0:
        return False
    return unit in LOG_SCALE_UNITS or (low > 0.0 and high / low >= LOG_SCALE_SPAN)


def _scaled(u: float, low: float, high: float, log: bool) -> float:
    """The unit-interval draw ``u`` mapped onto [low, high] (in log where ``log``)."""
    if high <= low:
        return float(low)
    if log:
        return float(math.exp(math.log(low) + u * (math.log(high) - math.log(low))))
    return float(low + u * (high - low))


def _drawn_value(name: str, u: float, bounds: dict, units: dict) -> float:
    low, high = (float(v) for v in bounds[name])
    if low <= 0.0 < high:
        # every design value of a start is positive (config's DesignStart)
        low = LOWER_FLOOR * high
    return _scaled(u, low, high, log_scaled(name, units.get(name, ""), low, high))


def _torus(values: dict, u: dict, bounds: dict) -> dict:
    """The drawn diameters and section height made a torus: d at most
    :data:`INNER_OUTER_MAX` D, h at most :data:`SECTION_CHORD_MAX` of the chord, each drawn
    over what is left of its box (the draw's coordinate kept, so the sample stays spread); D
    raised to the least that admits the inner diameter's lower bound where needed."""
    out = dict(values)
    if "inner_diameter_m" in out and "outer_diameter_m" in out:
        d_lo, d_hi = (float(v) for v in bounds["inner_diameter_m"])
        D_hi = float(bounds["outer_diameter_m"][1])
        D = max(out["outer_diameter_m"], min(D_hi, d_lo / INNER_OUTER_MAX))
        d_cap = min(d_hi, INNER_OUTER_MAX * D)
        out["outer_diameter_m"] = D
        out["inner_diameter_m"] = _scaled(u["inner_diameter_m"], min(d_lo, d_cap), d_cap, False)
    if "section_height_m" in out and "inner_diameter_m" in out:
        h_lo, h_hi = (float(v) for v in bounds["section_height_m"])
        chord = 0.5 * (out["outer_diameter_m"] - out["inner_diameter_m"])
        h_cap = min(h_hi, SECTION_CHORD_MAX * chord)
        h_lo = min(max(h_lo, LOWER_FLOOR * h_hi), h_cap)
        out["section_height_m"] = _scaled(u["section_height_m"], h_lo, h_cap, False)
    return out


def space_filling_designs(design0: dict, bounds: dict, n_starts: int, n_bins: int,
                          units: dict, seed: int = DEFAULT_SEED) -> list[dict]:
    """``design0`` and ``n_starts − 1`` start designs from a scrambled Sobol sample (seeded:
    the same starts on every run and machine) of the unit cube of the design values of
    ``design0`` and, per bin, the amplitude fraction (:data:`AMPLITUDE_FRACTION`) and the
    windage (``bounds["windage"]``), mapped onto ``bounds`` (in log where
    :func:`log_scaled`; a lower bound of 0 from :data:`LOWER_FLOOR` of the upper). Every draw
    is a torus (:func:`_torus`): the model's preconditions hold in every start.

    ``units``: each design value's unit (:data:`~sailopt.physics.station.DESIGN_UNITS`)."""
    from scipy.stats import qmc

    if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
        raise ValueError(f"n_starts must be an integer >= 1, got {n_starts!r}")
    names = sorted(design0)
    missing = [n for n in names if n not in bounds]
    if missing:
        raise ValueError(f"space-filling starts need bounds of {', '.join(missing)}")
    bin_keys = [bin_name(j, key) for j in range(n_bins) for key in (AMPLITUDE_KEY, WINDAGE_KEY)]
    out = [dict(design0)]
    if n_starts == 1:
        return out
    m = max(1, math.ceil(math.log2(n_starts - 1)))
    cube = qmc.Sobol(len(names) + len(bin_keys), scramble=True,
                     rng=np.random.default_rng(seed)).random_base2(m)[:n_starts - 1]
    w_lo, w_hi = (float(v) for v in bounds.get("windage", (0.1, 1.0)))
    for row in cube:
        u = dict(zip(names + bin_keys, (float(v) for v in row), strict=True))
        values = _torus({n: _drawn_value(n, u[n], bounds, units) for n in names}, u, bounds)
        for j in range(n_bins):
            values[bin_name(j, AMPLITUDE_KEY)] = _scaled(
                u[bin_name(j, AMPLITUDE_KEY)], *AMPLITUDE_FRACTION, False)
            values[bin_name(j, WINDAGE_KEY)] = _scaled(u[bin_name(j, WINDAGE_KEY)], w_lo, w_hi,
                                                       False)
        out.append(values)
    return out


def start_schedule(design0: dict, n_bins: int) -> tuple[list | None, list | None]:
    """(amplitude fractions, windages) of each bin that a start design gives, each None where
    it gives none (then :func:`~.strategy.initial_guess` uses its defaults)."""
    def read(key):
        names = [bin_name(j, key) for j in range(n_bins)]
        if not all(n in design0 for n in names):
            return None
        return [float(design0[n]) for n in names]

    return read(AMPLITUDE_KEY), read(WINDAGE_KEY)


BASIN_OBJECTIVE_REL = 1e-6
"""Converged ends whose objectives differ by less than this (relative) and whose designs are
within :data:`BASIN_DESIGN_REL` are one basin."""
BASIN_DESIGN_REL = 1e-3
"""Largest difference of any design value between two ends of one basin, as a fraction of
that value's bound range (the study's box)."""


def _box_distance(a: np.ndarray, b: np.ndarray, span: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / span)) if len(span) else 0.0


def basins_of(objectives: list[float | None], designs: list[np.ndarray | None], spans,
              maximise: bool) -> list[int | None]:
    """The basin of each end (1 = the best objective's basin, 2 the next, ...; None for a
    failed end, whose objective is None): the ends, best first, each joining the first basin
    whose best end is within :data:`BASIN_OBJECTIVE_REL` in objective and
    :data:`BASIN_DESIGN_REL` of the box (``spans``, one per design value) in design, else
    opening the next basin. Ends of equal objective keep their start order, so the numbering
    does not depend on rounding beyond the tolerances."""
    sign = 1.0 if maximise else -1.0
    span = np.maximum(np.asarray(spans, dtype=float), 1e-300)
    order = sorted((k for k, f in enumerate(objectives) if f is not None),
                   key=lambda k: (-sign * float(objectives[k]), k))
    heads: list[int] = []
    basin: list[int | None] = [None] * len(objectives)
    for k in order:
        f, x = float(objectives[k]), np.asarray(designs[k], dtype=float)
        for b, h in enumerate(heads):
            fh = float(objectives[h])
            if (abs(f - fh) <= BASIN_OBJECTIVE_REL * max(abs(fh), 1e-300)
                    and _box_distance(x, np.asarray(designs[h], dtype=float), span)
                    <= BASIN_DESIGN_REL):
                basin[k] = b + 1
                break
        else:
            heads.append(k)
            basin[k] = len(heads)
    return basin


def basin_summary(starts: list[dict]) -> dict:
    """The spread of a multi-start's ends from its ``starts`` records (each with ``start``,
    ``status``, ``objective`` and ``basin``): how many starts there were, how many failed (with
    IPOPT's status), each basin's objective and starts (best first), and the sentence the
    report shows ("12 of 16 starts reached the best basin")."""
    basins: dict[int, dict] = {}
    for st in starts:
        b = st.get("basin")
        if b is None:
            continue
        rec = basins.setdefault(int(b), {"basin": int(b), "objective": st["objective"],
                                         "unit": st.get("unit", ""), "starts": []})
        rec["starts"].append(int(st["start"]))
    ranked = [basins[b] for b in sorted(basins)]
    for rec in ranked:
        rec["n_starts"] = len(rec["starts"])
    failed = [{"start": int(st["start"]), "status": st["status"]} for st in starts
              if st.get("basin") is None]
    n = len(starts)
    best = ranked[0]["n_starts"] if ranked else 0
    sentence = (f"{best} of {n} starts reached the best basin" if ranked
                else f"none of {n} starts converged")
    if len(ranked) > 1:
        sentence += f", {len(ranked) - 1} other basin{'s' if len(ranked) > 2 else ''}"
    if failed:
        sentence += f", {len(failed)} failed"
    return {"n_starts": n, "n_failed": len(failed), "n_basins": len(ranked),
            "best": ranked[0] if ranked else None,
            "second_best": ranked[1] if len(ranked) > 1 else None,
            "basins": ranked, "failed": failed, "summary": sentence}
