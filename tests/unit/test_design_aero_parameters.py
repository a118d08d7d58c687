"""The fitted aerodynamic constants as parameters of the quasi-static design NLP: an
aerodynamic scenario re-solves the design's own NLP with other parameter values instead of a
build per scenario. Invariance: given a scenario's constants as parameters, the NLP evaluates
every row and output exactly as an NLP built with those constants does."""

from dataclasses import replace

import numpy as np
import pytest

from sailopt.physics.aero_scenarios import scenario
from sailopt.physics.tilt import ModelConstants
from sailopt.problems import design as dn
from sailopt.problems.design import scenarios
from sailopt.problems.design.nlp import DesignNLP, takes_aero_parameters

FITTED = ModelConstants(aero_model="fitted", stall_model="data")
SPEC = dn.DesignSpec(n_sails=2, bin_speeds_m_s=(4.0, 8.0), tilt_limit_rad=0.17, n_alpha=4,
                     constants=FITTED)
SITE = dn.Site(1.225, 4.0, 0.0, 40.0, 1.35, 0.5)
START = {"outer_diameter_m": 5.0, "inner_diameter_m": 1.26, "section_height_m": 0.7,
         "mast_length_m": 10.0, "upper_side_m": 1.2, "lower_side_m": 2.0,
         "platform_height_m": 1.0, "stiffness_N_m": 2e4, "damping_N_s_m": 500.0,
         "leg_force_design_N": 1e5, "leg_force_static_N": 1e4, "leg_rate_max_m_rad": 2.0}


@pytest.mark.parametrize("name", ["ring_ar1p0", "disc_band_high_ld"])
def test_constants_as_parameters_evaluate_as_constants_built_in(name):
    nlp = dn.design_nlp(SPEC)
    assert takes_aero_parameters(SPEC) and len(nlp.aero_names) == 7
    aero = scenario(name).applied(FITTED.fitted_aero)
    built = DesignNLP(replace(SPEC, constants=replace(FITTED, fitted_aero=aero)))
    assert built.aero_names  # (its own constants, as parameters too)
    bounds = nlp.default_bounds() | {"windage": (0.1, 1.0), "stiffness_N_m": (1e3, 1e6)}
    x = dn.initial_guess(nlp, START, SITE, bounds)
    g_param, out_param = nlp.evaluate(x, SITE, aero)
    g_built, out_built = built.evaluate(x, SITE)
    np.testing.assert_allclose(g_param, g_built, rtol=1e-13, atol=1e-12)
    for key in ("aep_J", "power_W", "preload_target_m"):
        np.testing.assert_allclose(out_param[key], out_built[key], rtol=1e-13, atol=1e-12)
    # and the nominal constants are the default: other constants change the rows
    g_nominal, _ = nlp.evaluate(x, SITE)
    assert np.max(np.abs(g_nominal - g_param)) > 1e-6


def test_every_scenario_re_solves_the_designs_own_nlp():
    """The scenarios of a quasi-static AEP design share its NLP (one build; one NLP of its
    structure for a design that names its scenarios); models whose constants are built in
    refuse other constants by name."""
    own = dn.design_nlp(SPEC)
    for name in ("disc_wing", "ring_ar1p0", "ring_ar1p5"):
        nlp, aero = scenarios.scenario_nlp(SPEC, name)
        assert nlp is own and aero == scenario(name).applied(FITTED.fitted_aero)
    named = replace(SPEC, aero_scenarios=("disc_wing", "ring_ar1p0", "ring_ar1p5"))
    assert len({id(scenarios.scenario_nlp(named, n)[0]) for n in named.aero_scenarios}) == 1
    ring = dn.design_nlp(replace(SPEC, constants=ModelConstants()))
    assert ring.aero_names == ()
    with pytest.raises(ValueError, match="aero must be None"):
        ring.params(SITE, FITTED.fitted_aero)
