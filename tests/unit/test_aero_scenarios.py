"""The named aerodynamic scenarios are derived from the shipped fits (issue 19, item 4), and the
design study's aerodynamics section refuses what it cannot do, naming the field."""

import pytest
import yaml

from sailopt.config.loader import parse_study_dict
from sailopt.errors import StudyInputError
from sailopt.physics import aero_data, aero_scenarios
from sailopt.physics.aero import FITTED_CONSTANTS, FittedAeroConstants


def test_fit_scenarios_are_the_shipped_fits():
    """The disc and ring scenarios carry the attached-flow constants of their fits."""
    for name, fit in (("disc_wing", "potts_crowther_2002_frisbee"),
                      ("ring_ar1p0", "fletcher_1957_ring_ar1p0"),
                      ("ring_ar1p5", "fletcher_1957_ring_ar1p5")):
        for key, value in aero_scenarios.SCENARIOS[name].items():
            assert value == FITTED_CONSTANTS[fit][key]
    # the nominal scenario is the fitted model's default constants
    base = FittedAeroConstants()
    assert aero_scenarios.scenario("disc_wing").applied(base) == base


@pytest.mark.parametrize("name,sign", [("disc_band_low_ld", -1.0), ("disc_band_high_ld", 1.0)])
def test_band_scenarios_are_the_fits_confidence_band(name, sign):
    """The band scenarios are the disc fit moved by ∓2 σ of its lift-to-drag ratio at 10°
    (linearised least-squares covariance), re-derived from the shipped data to 1e-5; the
    lift-to-drag ratio moves the way the name says."""
    derived = aero_data.confidence_band_constants(
        "potts_crowther_2002_frisbee", sign * aero_scenarios.BAND_SIGMAS,
        aero_scenarios.BAND_INCIDENCE_RAD, aero_scenarios.BAND_ASPECT_RATIO)
    for key, value in aero_scenarios.SCENARIOS[name].items():
        assert value == pytest.approx(derived[key], rel=1e-5)
    base = FittedAeroConstants().model(aero_scenarios.BAND_ASPECT_RATIO, 0.7854)
    moved = aero_scenarios.scenario(name).applied(FittedAeroConstants()).model(
        aero_scenarios.BAND_ASPECT_RATIO, 0.7854)
    ratio = [float(cl) / float(cd) for cl, cd in (
        m.coefficients(aero_scenarios.BAND_INCIDENCE_RAD) for m in (base, moved))]
    assert sign * (ratio[1] - ratio[0]) > 0


def _study(aero: dict, **more):
    with open("studies/seed_1kw_design.yaml") as f:
        data = yaml.safe_load(f)
    return parse_study_dict(data | {"aerodynamics": aero} | more, "study")


def test_default_is_the_fitted_model_with_every_scenario():
    s = _study({})
    assert (s.aerodynamics.model, s.aerodynamics.stall_model) == ("fitted", "data")
    assert s.aerodynamics.scenario_names()[0] == "disc_wing"
    assert set(s.aerodynamics.scenario_names()) == set(aero_scenarios.SCENARIO_NAMES)


@pytest.mark.parametrize("aero,more,field", [
    ({"model": "ring_wing", "stall_model": "data"}, {}, "stall_model"),
    ({"model": "ring_wing", "stall_model": "seed", "scenarios": ["disc_wing"]}, {}, "scenarios"),
    ({"scenarios": ["ring_ar1p0"]}, {}, "scenarios must include"),
    ({"scenarios": ["nope"]}, {}, "aerodynamics.scenarios"),
    ({"objective": "worst_case"}, {"power_model": "periodic"}, "aerodynamics.objective"),
])
def test_aerodynamics_section_refuses_with_the_field_named(aero, more, field):
    with pytest.raises(StudyInputError, match=field):
        _study(aero, **more)
