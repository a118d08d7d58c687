"""problems.design.layout and spec: the decision vector read and edited by name (every edit
returns a new array), the site parameter, and the post-solve edits returning new solutions."""

import math

import casadi as ca
import numpy as np
import pytest

from sailopt.problems import design as dn
from sailopt.problems.design.layout import VariableLayout, base_name, bin_parts

SPEC = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(3.0, 5.0, 7.0), tilt_limit_rad=0.17)


def test_layout_names_indices_and_blocks():
    layout = SPEC.layout()
    assert len(layout) == len(dn.DESIGN_NAMES) + 3 * 3
    assert layout.names[:len(dn.DESIGN_NAMES)] == dn.DESIGN_NAMES
    assert layout.bin_index(1, "windage") == layout.index("bin1_windage")
    assert layout.names[layout.bin_slice(2)] == ["bin2_amplitude_rad", "bin2_windage",
                                                 "bin2_preload_m"]
    assert base_name("bin2_windage") == "windage" and base_name("bin0_n3_tilt_rad") \
        == "tilt_rad"
    x = np.arange(len(layout), dtype=float)
    assert layout.value(x, "mast_length_m") == x[dn.DESIGN_NAMES.index("mast_length_m")]
    np.testing.assert_array_equal(layout.bin_values(x, "preload_m"),
                                  [x[layout.index(f"bin{j}_preload_m")] for j in range(3)])
    sx = ca.SX.sym("x", len(layout))
    assert ca.is_equal(layout.bin_value(sx, 2, "amplitude_rad"),
                       sx[layout.index("bin2_amplitude_rad")])


def test_layout_edits_return_new_arrays():
    layout = VariableLayout([("a_m", "m", 1.0)], [("u", "-", 1.0), ("s_m", "m", 0.1)], 2)
    x = np.zeros(len(layout))
    y = layout.with_values(x, {"a_m": 3.0})
    z = layout.with_bin_values(y, "s_m", [0.1, 0.2])
    w = layout.with_bin_block(z, 0, [5.0, 6.0])
    assert not x.any()
    assert list(y) == [3.0, 0, 0, 0, 0] and list(z) == [3.0, 0, 0.1, 0, 0.2]
    assert list(w) == [3.0, 5.0, 6.0, 0, 0.2]
    np.testing.assert_array_equal(layout.scales, [1.0, 1.0, 0.1, 1.0, 0.1])


def test_periodic_bin_block_parts():
    N, K = 4, 2
    names = [n for n, _, _ in dn.DesignSpec(
        n_sails=1, bin_speeds_m_s=(3.0, 5.0), tilt_limit_rad=0.17, power_model="periodic",
        n_intervals=N, degree=K).bin_variables()]
    n_nodes = N * (K + 1)
    assert names[:3] == ["period_s", "preload_m", "windage"] and len(names) == 3 + 2 * n_nodes
    block = np.arange(len(names), dtype=float)
    T, s, u, Z = bin_parts(block, N, K)
    assert (T, s, u) == (0.0, 1.0, 2.0) and Z.shape == (2, n_nodes)
    assert Z[0, 1] == block[names.index("n1_tilt_rad")]
    assert Z[1, -1] == block[-1] == len(names) - 1


def test_site_vector_and_coercion():
    site = dn.Site(1.2, 3.5, 0.0, 42.0, 1.35, 0.5)
    np.testing.assert_array_equal(site.vector(), [1.2, 3.5, 0.0, 42.0, 1.35, 0.5])
    assert dn.Site.of(site) is site and dn.Site.of([1.2, 3.5, 0.0, 42.0, 1.35, 0.5]) == site
    assert dn.PARAMETERS[0] == "air_density_kg_m3"
    with pytest.raises(ValueError, match="finite"):
        dn.Site.of([1.2, 3.5, 0.0, math.inf, 1.35, 0.5])
    sym, p = dn.Site.symbols()
    assert ca.is_equal(sym.load_factor, p[4])


def test_post_solve_edits_leave_the_solution_unchanged():
    """trim_windage and tighten_leg_rate_bound return new solutions; the solve's own record
    keeps its x, rows and outputs."""
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(2.0, 4.0, 6.0, 8.0),
                         tilt_limit_rad=math.radians(10), n_alpha=3)
    from tests.integration.test_design import BOUNDS, LIMITS, PARAMS, START

    nlp = dn.design_nlp(spec)
    raw = nlp.solve(PARAMS, LIMITS, BOUNDS, dn.initial_guess(nlp, START, PARAMS, BOUNDS, LIMITS))
    assert raw.ok
    before = (raw.x.copy(), list(raw.rows), dict(raw.outputs))
    trimmed = dn.trim_windage(nlp, raw, PARAMS)
    tight = dn.tighten_leg_rate_bound(nlp, trimmed, PARAMS)
    np.testing.assert_array_equal(raw.x, before[0])
    assert raw.rows == before[1] and raw.outputs.keys() == before[2].keys()
    assert trimmed is not raw and tight.value("leg_rate_max_m_rad") <= raw.value(
        "leg_rate_max_m_rad")
    assert np.all(trimmed.bin_values("windage") <= raw.bin_values("windage") + 1e-15)


def test_nlp_cache_is_bounded():
    from sailopt.problems.design.nlp import design_nlp

    assert design_nlp.cache_info().maxsize == 8
    assert design_nlp(SPEC) is design_nlp(SPEC)
