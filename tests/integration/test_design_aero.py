"""The design under the fitted aerodynamics and its named scenarios (issue 19, items 4 and 5):
the envelope theorem (a finite difference of the optimal AEP against the NLP's parametric
sensitivity ∂L/∂c), the robust objectives (one scenario: the plain optimum; worst case: never
above any scenario's AEP) and the hardware-fixed scenario AEP at the design's own scenario."""

import dataclasses
import math

import pytest

from sailopt.physics import tilt as dm
from sailopt.physics.aero import FittedRingWingAero, RingWingAero
from sailopt.problems import design as dn
from sailopt.problems.design import scenarios as sc
from tests.aero_small import optimum_central_difference
from tests.integration.test_design import BOUNDS, LIMITS, START  # test_design's small design

SITE = dn.Site(air_density_kg_m3=1.225, wind_scale_m_s=3.5, wind_shape=0.0,
               survival_wind_m_s=42.0, load_factor=1.35, windage_rate_max_per_s=0.5)
FITTED = dm.ModelConstants(aero_model="fitted", stall_model="data")
SPEC = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(2.0, 4.0, 6.0, 8.0),
                     tilt_limit_rad=math.radians(10), n_alpha=3, constants=FITTED)


@pytest.fixture(scope="module")
def plain():
    sol = dn.solve_design(SPEC, SITE, LIMITS, BOUNDS, START)
    assert sol.ok, sol.return_status
    return sol


def test_model_constants_choose_the_aerodynamics():
    """The one hook every model calls gives the seeds' ring wing by default (the results before
    issue 19) and the fitted model when chosen; the data stall model stalls at its 45° onset,
    the seeds' at β_M."""
    assert isinstance(dm.ModelConstants().ring_wing(1.2, 0.17), RingWingAero)
    model = FITTED.ring_wing(1.2, FITTED.stall_angle_rad(0.17))
    assert isinstance(model, FittedRingWingAero)
    assert model.stall_angle_rad == pytest.approx(math.radians(45.0))
    seed = dataclasses.replace(FITTED, stall_model="seed")
    assert seed.stall_angle_rad(0.17) == 0.17
    with pytest.raises(ValueError, match="stall_model"):
        dm.ModelConstants(stall_model="data")


def test_aep_sensitivity_is_the_envelope_theorem(plain):
    """Envelope theorem: dAEP*/dc = ∂L/∂c at the optimum. A central finite difference of the
    re-optimised AEP in the zero-lift drag and in the lift-slope factor matches the
    sensitivity from the NLP's multipliers within 1 % (plus 1e-3 of the largest)."""
    sens = {r["constant"]: r for r in sc.aero_sensitivities(SPEC, SITE, plain.x, plain.lam_g)}
    largest = max(abs(r["d_objective_d_constant"]) for r in sens.values())
    for name in ("zero_lift_drag_coefficient", "lift_slope_factor"):
        fd = optimum_central_difference(SPEC, SITE, LIMITS, BOUNDS, plain, name, 1e-4)
        assert sens[name]["d_objective_d_constant"] == pytest.approx(
            fd, rel=1e-2, abs=1e-3 * largest)


def test_expected_aep_over_one_scenario_is_the_plain_optimum(plain):
    """With the nominal scenario alone the expected AEP is the nominal AEP: the robust NLP is
    the plain one and reaches its optimum."""
    spec = dataclasses.replace(SPEC, aero_scenarios=("disc_wing",), aero_objective="expected")
    sol = dn.solve_design(spec, SITE, LIMITS, BOUNDS, START)
    assert sol.ok
    assert sol.outputs["aep_J"] == pytest.approx(plain.outputs["aep_J"], rel=1e-6)


def test_worst_case_aep_is_at_most_every_scenarios_aep():
    """The worst-case objective (a chain of smooth minima) is never above any scenario's AEP
    and at most (n − 1) τ ln 2 below the least; the nominal bins are the design's schedule."""
    names = ("disc_wing", "disc_band_high_ld")
    spec = dataclasses.replace(SPEC, aero_scenarios=names, aero_objective="worst_case")
    sol = dn.solve_design(spec, SITE, LIMITS, BOUNDS, START)
    assert sol.ok, sol.return_status
    aeps = [float(a) for a in sol.outputs["aep_scenario_J"]]
    assert len(aeps) == 2 and all(a > 0 for a in aeps)
    assert sol.outputs["aep_J"] <= min(aeps) + 1e-9 * max(aeps)
    assert sol.outputs["aep_J"] >= min(aeps) - spec.worst_case_smoothing_J * math.log(2.0)
    # each scenario's schedule re-optimised with the hardware fixed does at least as well
    for name, aep in zip(names, aeps, strict=True):
        end = sc.scenario_solution(spec, name, SITE, LIMITS, BOUNDS, sol.x)
        assert end.ok
        assert end.outputs["aep_J"] >= aep * (1 - 1e-6)


def test_scenario_aep_of_the_nominal_scenario_is_the_design_aep(plain):
    """Re-optimising the schedule of the design's own (nominal) scenario with its hardware
    fixed keeps the design's AEP: the design is an optimum of its own schedule."""
    end = sc.scenario_solution(SPEC, "disc_wing", SITE, LIMITS, BOUNDS, plain.x)
    assert end.ok
    assert end.outputs["aep_J"] == pytest.approx(plain.outputs["aep_J"], rel=1e-6)


def test_a_weak_bin_rests_rather_than_hold_the_design_at_its_stability_margin():
    """Energy balance of a resting bin: a bin the kept design holds at rest (β = 0) must rest
    stably — at a vanishing amplitude δ the PTO and friction take more work per cycle than the
    wind gives, W_pto + W_f − W_wind > 0, so it does not self-start. And the kept optimum is at
    least the plain IPOPT end (the swing kept at its stability margin): the rest is tried
    only as an alternative branch, kept where it is better."""
    from sailopt.problems.design.quasi_static import amplitude_cap_rad
    from sailopt.problems.design.strategy import REST_PROBE

    spec = dataclasses.replace(SPEC, bin_speeds_m_s=(1.0, 1.5, 2.0, 4.0, 6.0))
    sol = dn.solve_design(spec, SITE, LIMITS, BOUNDS, START)
    assert sol.ok, sol.return_status
    nlp = dn.design_nlp(spec)
    cold = nlp.solve(SITE, LIMITS, BOUNDS,
                     dn.initial_guess(nlp, START, SITE, BOUNDS, LIMITS))
    assert cold.ok
    assert sol.objective_value >= cold.objective_value * (1 - 1e-6)
    amplitudes = nlp.layout.bin_values(sol.x, "amplitude_rad")
    delta = REST_PROBE * amplitude_cap_rad(spec.tilt_limit_rad, spec.constants)
    probe = nlp.layout.with_bin_values(sol.x, "amplitude_rad", [delta] * spec.n_bins)
    _, outs = nlp.evaluate(probe, SITE)
    for j, beta in enumerate(amplitudes):
        if beta == 0.0:
            need = outs["work_pto_J"][j] + outs["work_friction_J"][j] - outs["work_wind_J"][j]
            assert need > 0.0, f"bin {spec.bin_speeds_m_s[j]} m/s held at rest self-starts"
    # this problem's plain end keeps the 1 and 1.5 m/s bins swinging at their stability margin
    # (measured: 117.8 MJ; at rest 122.4 MJ), so the check above is not vacuous
    assert any(beta == 0.0 for beta in amplitudes)
    assert sol.objective_value > cold.objective_value
