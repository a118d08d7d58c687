"""Directions along which a design optimum is flat are settled to canonical values after the
solve, so that the kept design does not depend on where IPOPT stopped (on another CPU it stops
elsewhere on the same flat face): the cylinder lengths and, in the periodic model, an orbit at
rest."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from sailopt.problems import design as dn
from sailopt.problems.design.solution import settle_cylinder_lengths
from tests.integration.test_design import BOUNDS, LIMITS, PARAMS, SMALL, START

ROOT = Path(__file__).resolve().parents[2]


def _rows(sol, suffix):
    return [(v, lo, hi) for name, v, lo, hi, _u in sol.rows if name.endswith(suffix)]


def test_cylinder_lengths_are_the_longest_stroke_that_fits():
    """L_c enters only the rows L_i − L_c ≥ margin and 2 L_c − L_o ≥ d, L_o only L_o − L_i ≥ margin
    and that one: after the solve L_c is the largest the sampled legs allow (its tightest closed
    side row holds with equality) and L_o = min(2 L_c − d, the leg length limit), every row
    holding; settling again changes nothing (idempotent), and the objective is unchanged."""
    from sailopt.studies.design import solution_constraints

    sol = dn.solve_design(SMALL, PARAMS, LIMITS, BOUNDS, START)
    # every row within IPOPT's tolerance (1e-6 of its scale), as result.json records it
    assert sol.ok and all(c["satisfied"] for c in solution_constraints(sol, SMALL))
    closed = _rows(sol, "cylinder's closed and open lengths (closed side)")
    opened = _rows(sol, "cylinder's closed and open lengths (open side)")
    assert min(v - lo for v, lo, _ in closed) == pytest.approx(0.0, abs=1e-12)
    assert min(v - lo for v, lo, _ in opened) >= -1e-12
    L_c, L_o = sol.value("leg_length_closed_m"), sol.value("leg_length_open_m")
    d = LIMITS["cylinder_dead_length_m"]
    assert L_o == pytest.approx(min(2 * L_c - d, LIMITS["leg_length_max_m"]), abs=1e-12)
    again = settle_cylinder_lengths(dn.design_nlp(SMALL), sol, PARAMS)
    np.testing.assert_array_equal(again.x, sol.x)
    assert again.objective_value == sol.objective_value


@pytest.fixture(scope="module")
def resting_result():
    """The shipped periodic design (the regression test re-runs it and compares every figure,
    so it is what the code produces): its 1 m/s bin does not swing."""
    return json.loads((ROOT / "results" / "seed_1kw_design_periodic" / "result.json").read_text())


def test_an_orbit_at_rest_is_the_canonical_rest(resting_result):
    """A bin the wind cannot swing (1 m/s against the legs' friction) rests at an equilibrium,
    where the period, the windage ceiling and the preload are flat: it is stored vented
    (u_j = u_min, so the law commands u_min in every state), at the rest tilt mode's period,
    with every node exactly at rest and no power; the swinging bins are untouched."""
    r = resting_result
    assert r["status"] == "feasible"
    rest, *swinging = r["orbits"]
    assert rest["wind_speed_m_s"] == 1.0
    assert rest["windage_max"] == r["study"]["model"]["vented_windage"]
    assert max(map(abs, rest["tilt_rad"])) == 0.0 and max(map(abs, rest["tilt_rate_rad_s"])) == 0.0
    assert rest["mean_power_W"] == 0.0
    assert all(np.ptp(o["tilt_rad"]) > math.radians(1) for o in swinging)
