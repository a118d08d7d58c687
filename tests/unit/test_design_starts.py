"""Space-filling start designs and the basins of a multi-start's ends (issue 18, items 1-2):
the draws lie in the study's box, are the same for a seed, begin with the study's start and are
tori the model is defined on; ends are grouped by objective and design, the tie rule kept."""

import math

import numpy as np
import pytest

from sailopt.config.loader import parse_study_dict
from sailopt.errors import StudyInputError
from sailopt.physics.station import DESIGN_UNITS
from sailopt.problems.design import starts as st
from sailopt.problems.design.strategy import start_designs

BOUNDS = {"outer_diameter_m": (2.0, 8.0), "inner_diameter_m": (0.3, 2.5),
          "section_height_m": (0.3, 1.0), "mast_length_m": (4.0, 12.0),
          "upper_side_m": (0.6, 2.0), "lower_side_m": (1.0, 3.0),
          "platform_height_m": (0.5, 2.0), "stiffness_N_m": (1e3, 1e6),
          "damping_N_s_m": (1.0, 1e5), "leg_force_design_N": (0.0, 2e5),
          "leg_force_static_N": (0.0, 1e6), "leg_rate_max_m_rad": (0.0, 20.0),
          "windage": (0.1, 1.0), "preload_m": (0.0, 0.3)}
START = {"outer_diameter_m": 5.0, "inner_diameter_m": 1.26, "section_height_m": 0.7,
         "mast_length_m": 10.0, "upper_side_m": 1.2, "lower_side_m": 2.0,
         "platform_height_m": 1.0, "stiffness_N_m": 2e4, "damping_N_s_m": 500.0,
         "leg_force_design_N": 1e5, "leg_force_static_N": 1e4, "leg_rate_max_m_rad": 2.0}
N_BINS = 5


def _draw(n=32, seed=7, bounds=BOUNDS):
    return start_designs(START, n, "space_filling", bounds, N_BINS, seed)


def test_first_start_is_the_study_start_and_the_draw_is_fixed_by_its_seed():
    a, b, c = _draw(seed=7), _draw(seed=7), _draw(seed=8)
    assert len(a) == 32 and a[0] == START
    assert a == b
    assert a[1:] != c[1:]
    # fewer starts are the first ones of the same sample (a study can add starts)
    assert _draw(n=9, seed=7) == a[:9]


def test_every_draw_lies_in_the_box_and_is_a_torus():
    for d in _draw()[1:]:
        for name in START:
            lo, hi = BOUNDS[name]
            assert lo <= d[name] <= hi, name
            assert d[name] > 0.0, name  # the start's values are positive (config's DesignStart)
        assert d["inner_diameter_m"] <= st.INNER_OUTER_MAX * d["outer_diameter_m"]
        chord = 0.5 * (d["outer_diameter_m"] - d["inner_diameter_m"])
        assert d["section_height_m"] <= st.SECTION_CHORD_MAX * chord * (1 + 1e-12)
        for j in range(N_BINS):
            assert (st.AMPLITUDE_FRACTION[0] <= d[f"bin{j}_amplitude_fraction"]
                    <= st.AMPLITUDE_FRACTION[1])
            assert BOUNDS["windage"][0] <= d[f"bin{j}_windage"] <= BOUNDS["windage"][1]


def test_a_box_mostly_outside_the_tori_still_gives_tori():
    """Inner diameters up to 7 m against outer ones from 2 m: drawn independently most pairs
    would have d >= D; the repair keeps each draw a torus and inside the box."""
    box = dict(BOUNDS, outer_diameter_m=(2.0, 8.0), inner_diameter_m=(1.5, 7.0))
    for d in _draw(bounds=box)[1:]:
        assert 1.5 <= d["inner_diameter_m"] < d["outer_diameter_m"] <= 8.0
        assert d["outer_diameter_m"] >= 1.5 / st.INNER_OUTER_MAX


def test_decade_spanning_values_are_drawn_in_log():
    """Stiffness (1e3..1e6 N/m) and damping: about half of the draws below the geometric mean
    (a linear draw would put 1 in 1000 there for stiffness); the mast length is linear."""
    draws = _draw(n=65)[1:]
    for name in ("stiffness_N_m", "damping_N_s_m"):
        lo, hi = BOUNDS[name]
        below = sum(d[name] < math.sqrt(lo * hi) for d in draws)
        assert 26 <= below <= 38, (name, below)
        assert min(d[name] for d in draws) < 3 * lo and max(d[name] for d in draws) > hi / 3
    below_mid = sum(d["mast_length_m"] < 8.0 for d in draws)
    assert 26 <= below_mid <= 38
    assert st.log_scaled("leg_force_static_N", DESIGN_UNITS["leg_force_static_N"], 0.0, 1e6)
    assert not st.log_scaled("mast_length_m", "m", 4.0, 12.0)


def test_perturbed_starts_are_the_default_and_unchanged():
    """The shipped studies' starts: design0 and ±10 % scalings with the historic seed."""
    a = start_designs(START, 3)
    assert a == st.perturbed_designs(START, 2, seed=20261213)
    for d in a[1:]:
        for name, v in START.items():
            assert 0.9 * v <= d[name] <= 1.1 * v
    with pytest.raises(ValueError, match="sampling must be one of"):
        start_designs(START, 3, "lhs", BOUNDS, N_BINS)


def test_initial_guess_takes_the_drawn_schedule():
    """A quasi-static start built from a draw has each bin's amplitude at the drawn fraction of
    the admissible one and the drawn windage; without them, ½ and 1 as before."""
    from sailopt.physics.tilt import breakdown_angle_rad
    from sailopt.problems import design as dn

    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(2.0, 4.0, 6.0, 8.0, 10.0),
                         tilt_limit_rad=math.radians(10), n_alpha=3)
    nlp = dn.design_nlp(spec)
    site = dn.Site(1.225, 3.5, 0.0, 42.0, 1.35, 1000.0)
    bounds = BOUNDS | {"amplitude_rad": (0.0, math.radians(10))}
    for d in _draw(n=4)[1:]:
        x = dn.initial_guess(nlp, d, site, bounds)
        assert np.all(np.isfinite(x))
        lay = nlp.layout
        beta_m = breakdown_angle_rad(*(lay.value(x, n) for n in (
            "outer_diameter_m", "inner_diameter_m", "section_height_m")), 0.3)
        cap = min(beta_m, spec.tilt_limit_rad)
        np.testing.assert_allclose(lay.bin_values(x, "amplitude_rad"),
                                   [d[f"bin{j}_amplitude_fraction"] * cap for j in range(N_BINS)])
        np.testing.assert_allclose(lay.bin_values(x, "windage"),
                                   [d[f"bin{j}_windage"] for j in range(N_BINS)])
    x0 = dn.initial_guess(nlp, START, site, bounds)
    np.testing.assert_allclose(nlp.layout.bin_values(x0, "windage"), 1.0)


def test_basins_group_by_objective_and_design_best_first():
    spans = [1.0, 1.0]
    objectives = [10.0, 12.0, 12.0 * (1 - 1e-9), None, 12.0, 11.0]
    designs = [np.array([0.1, 0.1]), np.array([0.5, 0.5]), np.array([0.5, 0.5 + 1e-5]), None,
               # same objective, another design: another basin
               np.array([0.9, 0.5]), np.array([0.3, 0.3])]
    assert st.basins_of(objectives, designs, spans, maximise=True) == [4, 1, 1, None, 2, 3]
    # minimising: the smallest objective is basin 1
    assert st.basins_of(objectives, designs, spans, maximise=False)[0] == 1


def test_basin_summary_says_how_many_reached_the_best():
    starts = [{"start": 1, "status": "Solve_Succeeded", "objective": 5.0, "unit": "J",
               "basin": 2},
              {"start": 2, "status": "Solve_Succeeded", "objective": 7.0, "unit": "J",
               "basin": 1},
              {"start": 3, "status": "Infeasible_Problem_Detected", "objective": None,
               "unit": "J", "basin": None},
              {"start": 4, "status": "Solve_Succeeded", "objective": 7.0, "unit": "J",
               "basin": 1}]
    s = st.basin_summary(starts)
    assert s["summary"] == "2 of 4 starts reached the best basin, 1 other basin, 1 failed"
    assert s["best"]["starts"] == [2, 4] and s["best"]["objective"] == 7.0
    assert s["second_best"]["starts"] == [1]
    assert s["failed"] == [{"start": 3, "status": "Infeasible_Problem_Detected"}]


def _study(**over):
    return {"name": "x", "kind": "design"} | over


def test_config_start_sampling():
    """space_filling allows up to 64 starts and a start near the torus limit (its draws are
    tori by construction); perturbed keeps its limits; a Pareto study keeps perturbed."""
    s = parse_study_dict(_study(start_sampling="space_filling", n_starts=32, start_seed=3))
    assert (s.start_sampling, s.n_starts, s.start_seed) == ("space_filling", 32, 3)
    assert parse_study_dict(_study()).start_sampling == "perturbed"
    with pytest.raises(StudyInputError, match="at most 8 perturbed starts"):
        parse_study_dict(_study(n_starts=9))
    near = {"outer_diameter_m": 2.0, "inner_diameter_m": 1.8}
    parse_study_dict(_study(start=near, n_starts=4, start_sampling="space_filling"))
    with pytest.raises(StudyInputError, match="n_starts > 1"):
        parse_study_dict(_study(start=near, n_starts=4))
    with pytest.raises(StudyInputError, match="applies to design studies"):
        parse_study_dict({"name": "p", "kind": "pareto", "start_sampling": "space_filling"})


def test_trust_box_is_the_start_plus_minus_a_fraction_of_each_range_inside_the_bounds():
    """The periodic design-free stage's trust box: each design value's bounds narrowed to
    v ± f·(hi − lo), clipped to its own bounds; other bounds (the schedule's) untouched."""
    from sailopt.problems.design.strategy import trust_box

    bounds = BOUNDS | {"bin 3 m/s: amplitude_rad": (0.0, 0.2)}
    design = {"outer_diameter_m": 7.5, "mast_length_m": 6.0, "damping_N_s_m": 1.0}
    box = trust_box(bounds, design, 0.1)
    assert box["outer_diameter_m"] == pytest.approx((6.9, 8.0), abs=1e-12)  # 7.5 + 0.6 > 8
    assert box["mast_length_m"] == pytest.approx((5.2, 6.8), abs=1e-12)
    assert box["damping_N_s_m"] == pytest.approx((1.0, 1.0 + 0.1 * (1e5 - 1.0)), rel=1e-12)
    for name in set(bounds) - set(design):
        assert box[name] == bounds[name]
    assert trust_box(bounds, design, 1.0)["mast_length_m"] == BOUNDS["mast_length_m"]
