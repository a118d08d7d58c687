"""The robust design path end to end (issue 19, item 4): a design study with
``aerodynamics: {model: fitted, stall_model: data, objective: expected | worst_case}`` run
through the CLI (one quasi-static NLP, a copy of every bin's cycle per scenario, the hardware
shared) must certify (``sailopt check``: the design and every scenario's schedule rebuilt from
result.json, the figures recomputed, the KKT re-solve, the 3-D steady runs), and its
figures obey the objectives' laws. A tampered ``design.scenario_schedules`` fails check.

The studies are the small fitted-model design of tests/aero_small.py: the expected objective
over all five scenarios, the worst case over the disc fit and its confidence band (with the
ring-wing fits the worst case is ring_ar1p5, whose ring makes no power on any hardware: the
objective is then 0 whatever the design, a degenerate problem)."""

import json
import math
from pathlib import Path

import pytest

from sailopt.cli import main
from tests.aero_small import check_failures as _check
from tests.aero_small import small_aero_study
from tests.result_copies import copy_result as _copy
from tests.result_copies import edit_result_json as _edit

ALL = ["disc_wing", "ring_ar1p0", "ring_ar1p5", "disc_band_low_ld", "disc_band_high_ld"]
BAND = ["disc_wing", "disc_band_low_ld", "disc_band_high_ld"]
SMOOTHING_J = 1e4  # the study's default worst_case_smoothing_J


def _run(folder: Path, name: str, **aerodynamics) -> Path:
    out = folder / name
    assert main(["run", str(small_aero_study(folder, name, **aerodynamics)), "--out", str(out),
                 "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def expected_dir(tmp_path_factory) -> Path:
    return _run(tmp_path_factory.mktemp("robust"), "aero_expected", objective="expected")


@pytest.fixture(scope="module")
def worst_dir(tmp_path_factory) -> Path:
    return _run(tmp_path_factory.mktemp("robust"), "aero_worst_case", objective="worst_case",
                scenarios=BAND)


def _result(d: Path) -> dict:
    return json.loads((d / "result.json").read_text())


def test_expected_design_certifies_and_its_aep_is_the_scenarios_mean(expected_dir, tmp_path,
                                                                     capsys):
    """check holds. The robust NLP carries every scenario's static loads, so no scenario is
    overloaded. The expected AEP is the mean of the per-scenario AEPs; with the hardware fixed
    the scenario copies share no variable, so the NLP's objective (kpis.aep_J) is the mean of
    each scenario's own optimum: the hardware-fixed re-solves reproduce it (to 1e-6), and the
    nominal copy's AEP (kpis.aep_nominal_J) is the nominal scenario's. The worst case is the
    least scenario AEP and names its scenario."""
    rc, fails = _check(_copy(expected_dir, tmp_path), capsys)
    assert rc == 0, fails
    r = _result(expected_dir)
    aero, kpis = r["aerodynamics"], r["kpis"]
    assert aero["objective"] == kpis["aep_over_scenarios"] == "expected"
    assert [s["name"] for s in aero["scenarios"]] == ALL
    assert all(s["status"] == "optimal" and s["static_overload_N"] == 0.0
               for s in aero["scenarios"])
    aeps = [s["aep_J"] for s in aero["scenarios"]]
    assert aero["expected_aep_J"] == pytest.approx(sum(aeps) / len(aeps), rel=1e-12)
    assert kpis["aep_J"] == pytest.approx(aero["expected_aep_J"], rel=1e-6)
    assert kpis["aep_nominal_J"] == pytest.approx(aeps[0], rel=1e-6)
    assert aero["worst_case_aep_J"] == min(aeps)
    assert aero["worst_case_scenario"] == ALL[aeps.index(min(aeps))]
    assert all(aero["worst_case_aep_J"] <= a for a in aeps)
    assert sorted(r["design"]["scenario_schedules"]) == sorted(ALL[1:])


def test_worst_case_design_certifies_and_is_at_most_every_scenario(worst_dir, tmp_path,
                                                                   capsys):
    """check holds. The worst-case objective (a chain of smooth minima of width τ) is never
    above any scenario's AEP (each re-optimised with the hardware fixed does at least as well as
    its copy in the NLP), and at the optimum the least scenario's copy is optimal for its own
    schedule, so the objective is within (n − 1) τ ln 2 of the least re-optimised AEP."""
    rc, fails = _check(_copy(worst_dir, tmp_path), capsys)
    assert rc == 0, fails
    r = _result(worst_dir)
    aero, kpis = r["aerodynamics"], r["kpis"]
    assert aero["objective"] == kpis["aep_over_scenarios"] == "worst_case"
    assert [s["name"] for s in aero["scenarios"]] == BAND
    aeps = [s["aep_J"] for s in aero["scenarios"]]
    assert all(s["status"] == "optimal" for s in aero["scenarios"])
    assert aero["worst_case_aep_J"] == min(aeps)
    assert aero["worst_case_scenario"] == BAND[aeps.index(min(aeps))]
    assert all(kpis["aep_J"] <= a * (1 + 1e-9) for a in aeps)
    assert kpis["aep_J"] >= min(aeps) - (len(aeps) - 1) * SMOOTHING_J * math.log(2.0)
    assert aero["expected_aep_J"] == pytest.approx(sum(aeps) / len(aeps), rel=1e-12)
    assert sorted(r["design"]["scenario_schedules"]) == sorted(BAND[1:])


def _amplitude_edit(r):
    """The largest swinging amplitude below the cap of the disc band's high-L/D copy, -1 %."""
    sched = r["design"]["scenario_schedules"]["disc_band_high_ld"]
    j = max((j for j, b in enumerate(sched) if 0.0 < b["amplitude_deg"] < 7.99),
            key=lambda j: sched[j]["amplitude_deg"])
    sched[j]["amplitude_deg"] *= 0.99


@pytest.mark.parametrize("which", ["expected", "worst_case"])
def test_a_scenario_schedule_edited_fails_check(expected_dir, worst_dir, tmp_path, capsys,
                                                which):
    """One bin's amplitude of one scenario's copy edited by 1 %: the rebuilt NLP at the edited
    schedule no longer meets that copy's rows (named by the scenario) nor is it a KKT point."""
    d = _copy(expected_dir if which == "expected" else worst_dir, tmp_path)
    _edit(d, _amplitude_edit)
    rc, fails = _check(d, capsys)
    assert rc == 1, fails
    assert any("FAIL KKT point of the current model" in f for f in fails), fails
    assert any("recorded constraint: scenario disc_band_high_ld: bin" in f for f in fails), fails


@pytest.mark.parametrize("edit, text", [
    (lambda s: s.pop("disc_band_low_ld"), "design.scenario_schedules: the scenarios"),
    (lambda s: s.__setitem__("ring_ar2p0", s.pop("ring_ar1p0")),
     "design.scenario_schedules: the scenarios"),
    (lambda s: s["ring_ar1p0"].pop(), "design.scenario_schedules.ring_ar1p0: 5 wind bins"),
    (lambda s: s["ring_ar1p0"][2].pop("windage"),
     "design.scenario_schedules.ring_ar1p0[2].windage is not a finite number"),
], ids=["dropped", "renamed", "a bin dropped", "a field dropped"])
def test_a_scenario_schedule_dropped_or_renamed_cannot_be_rebuilt(expected_dir, tmp_path,
                                                                  capsys, edit, text):
    """The robust design is rebuilt from every scenario's schedule: one missing, renamed or
    short cannot be rebuilt, and what cannot be recomputed fails, named."""
    d = _copy(expected_dir, tmp_path)
    _edit(d, lambda r: edit(r["design"]["scenario_schedules"]))
    rc, fails = _check(d, capsys)
    assert rc == 1 and any("cannot recompute the design result" in f and text in f
                           for f in fails), fails


def test_the_robust_figures_edited_fail_check(expected_dir, tmp_path, capsys):
    """The expected and worst-case AEP, a scenario's AEP, the nominal copy's AEP and the name of
    the objective: each edit is named by check."""
    d = _copy(expected_dir, tmp_path)

    def edit(r):
        aero = r["aerodynamics"]
        aero["expected_aep_J"] *= 1.01
        aero["worst_case_aep_J"] *= 0.99
        aero["scenarios"][1]["aep_J"] *= 1.01
        r["kpis"]["aep_nominal_J"] *= 1.001
        r["kpis"]["aep_over_scenarios"] = "worst_case"
    _edit(d, edit)
    rc, fails = _check(d, capsys)
    assert rc == 1
    for text in ("aerodynamics.expected_aep_J: recorded", "aerodynamics.worst_case_aep_J: recorded",
                 "aerodynamics.scenarios[1].aep_J: recorded", "kpis.aep_nominal_J: recorded",
                 "kpis.aep_over_scenarios: recorded 'worst_case'"):
        assert any(text in f for f in fails), (text, fails)
