"""`sailopt check` against edits of a fitted-model design's aerodynamic records (issue 19, item
4): ``aerodynamics`` (the AEP per named scenario with the hardware fixed, the expected and
worst-case AEP), ``aero_sensitivities`` (d objective / d constant from the NLP's multipliers)
and ``aep_per_scenario.csv``. The certificate's rule: it recomputes, never trusts a stored
figure, and whatever it cannot recompute fails, named.

A small fitted-model design (tests/aero_small.py) is written once by the current code. Its
records are recomputed once (the scenario re-solves, the KKT re-solve the sensitivities come
from) and many tampered copies are compared with them by the very comparisons ``check`` makes
(:func:`compare_bundle`, :func:`table_differences`, :func:`aero_sensitivity_checks`); one edit
of each kind also goes through ``sailopt check`` end to end. result.json of a design carries no
hash to re-seal (only a Pareto result's point files are sealed): an edit is caught by the
recomputation alone."""

import json
from pathlib import Path

import pytest

from sailopt.cli import main
from sailopt.config.loader import parse_study_dict
from sailopt.studies.certificate import recomputed
from sailopt.studies.design_rebuild import aero_sensitivity_checks, kkt_resolve, rebuilt_solution
from sailopt.studies.recompute import compare_bundle, parse_csv, table_differences
from sailopt.studies.results import csv_text
from tests.aero_small import check_failures as _check
from tests.aero_small import small_aero_study
from tests.result_copies import copy_result as _copy
from tests.result_copies import edit_result_json as _edit

NOMINAL, RING, RING_15, LOW_LD, HIGH_LD = range(5)  # the scenarios in the record's order


@pytest.fixture(scope="module")
def design_dir(tmp_path_factory) -> Path:
    """The small design on the fitted model (nominal objective, all five scenarios)."""
    folder = tmp_path_factory.mktemp("aero")
    out = folder / "aero_small"
    assert main(["run", str(small_aero_study(folder)), "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture(scope="module")
def fresh(design_dir):
    """(result as stored, the recomputed bundle, the keys check does not compare, spec,
    inputs, the KKT re-solve): what ``check`` computes, computed once."""
    result, outcome, skip, _ = recomputed(design_dir)
    spec, inputs, sol, _ = rebuilt_solution(parse_study_dict(result["study"]), result)
    return result, outcome.bundle, skip, spec, inputs, kkt_resolve(spec, inputs, sol)


def _fails(fresh, edit) -> list[str]:
    """The failing comparisons of result.json after ``edit``: the leaves (compare_bundle) and
    the aerodynamic sensitivities (recomputed from the KKT re-solve's multipliers)."""
    result, bundle, skip, spec, inputs, again = fresh
    tampered = json.loads(json.dumps(result))
    edit(tampered)
    checks = compare_bundle(bundle, tampered, None, skip=skip)
    checks += aero_sensitivity_checks(tampered, spec, inputs, again)
    return [c.name for c in checks if not c.ok]


def test_the_genuine_record_certifies_and_obeys_its_laws(design_dir, fresh, capsys):
    """The untampered result passes check (every scenario recomputed, the sensitivities
    recomputed, the 3-D steady runs). The record's laws: the nominal scenario re-optimised with
    the design's own hardware keeps the design's AEP (the design is an optimum of its own
    schedule); the overloaded scenario has no AEP and no column of powers; with a scenario that
    has no AEP the expected and worst-case AEP are null and the worst case names it."""
    result, bundle, *_ = fresh
    assert _fails(fresh, lambda r: None) == []
    rc, fails = _check(_copy(design_dir, design_dir.parent / "genuine"), capsys)
    assert rc == 0, fails
    aero = result["aerodynamics"]
    sc = aero["scenarios"]
    assert [s["name"] for s in sc] == ["disc_wing", "ring_ar1p0", "ring_ar1p5",
                                      "disc_band_low_ld", "disc_band_high_ld"]
    assert sc[NOMINAL]["aep_J"] == pytest.approx(result["kpis"]["aep_J"], rel=1e-6)
    # this design's hardware does not carry the low-L/D band's static loads (as the shipped one)
    assert sc[LOW_LD]["status"] == "hardware_overloaded" and sc[LOW_LD]["aep_J"] is None
    assert sc[LOW_LD]["static_overload_N"] > 0
    assert aero["expected_aep_J"] is None and aero["worst_case_aep_J"] is None
    assert aero["worst_case_scenario"] == "disc_band_low_ld"
    header, rows = parse_csv((design_dir / "aep_per_scenario.csv").read_text())
    assert header == ["wind_speed_m_s", *(f"power_{s['name']}_W" for s in sc)]
    assert all(r[1 + LOW_LD] == "" for r in rows)


def _scale(path, factor):
    """An edit multiplying the leaf at ``path`` (a tuple of keys) by ``factor``."""
    def edit(r):
        node = r
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] *= factor
    return edit


def _set(path, value):
    def edit(r):
        node = r
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return edit


def _both(*edits):
    def edit(r):
        for e in edits:
            e(r)
    return edit


S = ("aerodynamics", "scenarios")
SCENARIO_EDITS = [
    # a scenario's AEP, alone and with its kWh figure edited to match
    ("ring AEP +1 %", _scale((*S, RING, "aep_J"), 1.01), "aerodynamics.scenarios[1].aep_J"),
    ("high-L/D kWh -1 %", _scale((*S, HIGH_LD, "aep_kWh"), 0.99),
     "aerodynamics.scenarios[4].aep_kWh"),
    ("nominal AEP and kWh +0.1 %", _both(_scale((*S, NOMINAL, "aep_J"), 1.001),
                                         _scale((*S, NOMINAL, "aep_kWh"), 1.001)),
     "aerodynamics.scenarios[0].aep_J"),
    # a scenario dropped, renamed, reordered
    ("scenario dropped", lambda r: r["aerodynamics"]["scenarios"].pop(RING_15),
     "aerodynamics.scenarios: 4 entries recorded, 5 recomputed"),
    ("scenario renamed", _set((*S, RING, "name"), "ring_ar1p2"),
     "aerodynamics.scenarios[1].name: recorded 'ring_ar1p2'"),
    ("scenarios swapped", lambda r: r["aerodynamics"]["scenarios"].reverse(),
     "aerodynamics.scenarios[0].name: recorded 'disc_band_high_ld'"),
    ("scenario added", lambda r: r["aerodynamics"]["scenarios"].append(
        dict(r["aerodynamics"]["scenarios"][RING], name="ring_ar2p0")),
     "aerodynamics.scenarios: 6 entries recorded, 5 recomputed"),
    # a scenario's constants, its description
    ("scenario C_D0 edited", _scale((*S, HIGH_LD, "constants", "zero_lift_drag_coefficient"),
                                    1.1),
     "aerodynamics.scenarios[4].constants.zero_lift_drag_coefficient"),
    ("scenario description edited", _set((*S, RING, "description"), "measured in our tunnel"),
     "aerodynamics.scenarios[1].description"),
    # the overloaded scenario made to carry its loads, its excess edited
    ("overloaded scenario given an AEP",
     _both(_set((*S, LOW_LD, "status"), "optimal"), _set((*S, LOW_LD, "aep_J"), 4.0e8),
           _set((*S, LOW_LD, "aep_kWh"), 4.0e8 / 3.6e6),
           _set((*S, LOW_LD, "static_overload_N"), 0.0)),
     "aerodynamics.scenarios[3].status: recorded 'optimal'"),
    ("overload halved", _scale((*S, LOW_LD, "static_overload_N"), 0.5),
     "aerodynamics.scenarios[3].static_overload_N"),
    ("a scenario's status", _set((*S, RING, "status"), "hardware_overloaded"),
     "aerodynamics.scenarios[1].status"),
    # the expected and worst-case figures (null here: a scenario has no AEP)
    ("expected AEP given", _set(("aerodynamics", "expected_aep_J"), 2.5e8),
     "aerodynamics.expected_aep_J: recorded 250000000.0, recomputed None"),
    ("worst case given", _set(("aerodynamics", "worst_case_aep_J"), 1.0),
     "aerodynamics.worst_case_aep_J: recorded 1.0, recomputed None"),
    ("worst case renamed", _set(("aerodynamics", "worst_case_scenario"), "ring_ar1p5"),
     "aerodynamics.worst_case_scenario: recorded 'ring_ar1p5'"),
    ("objective renamed", _set(("aerodynamics", "objective"), "worst_case"),
     "aerodynamics.objective: recorded 'worst_case'"),
    ("record removed", lambda r: r.pop("aerodynamics"), "aerodynamics: missing"),
    ("figure added", _set(("aerodynamics", "best_case_aep_J"), 4.0e8),
     "aerodynamics.best_case_aep_J: recorded, but not a figure this result has"),
]

SENSITIVITY_EDITS = [
    ("C_D0 sensitivity +1 %", lambda r: _sens(r, "zero_lift_drag_coefficient").__setitem__(
        "d_objective_d_constant", 1.01 * _sens(r, "zero_lift_drag_coefficient")[
            "d_objective_d_constant"]),
     "aero_sensitivities: zero_lift_drag_coefficient stored"),
    ("e sensitivity sign flipped", lambda r: _sens(r, "oswald_efficiency").__setitem__(
        "d_objective_d_constant", -_sens(r, "oswald_efficiency")["d_objective_d_constant"]),
     "aero_sensitivities: oswald_efficiency stored"),
    # a negligible constant's sensitivity given 2e-3 of the largest (the tolerance's floor is
    # 1e-3 of the largest: multipliers are less accurate than primal figures)
    ("C_N90 sensitivity made significant", lambda r: _sens(r, "normal_force_coefficient")
     .__setitem__("d_objective_d_constant", 2e-3 * max(
         abs(s["d_objective_d_constant"]) for s in r["aero_sensitivities"])),
     "aero_sensitivities: normal_force_coefficient stored"),
    # an elasticity is d objective / d constant x value / objective of its own d: exact
    ("C_D0 elasticity doubled", lambda r: _sens(r, "zero_lift_drag_coefficient").__setitem__(
        "elasticity", 2.0 * _sens(r, "zero_lift_drag_coefficient")["elasticity"]),
     "aero_sensitivities: zero_lift_drag_coefficient.elasticity stored"),
    ("a negligible elasticity made 0.01", lambda r: _sens(r, "normal_force_coefficient")
     .__setitem__("elasticity", 0.01), "aero_sensitivities: normal_force_coefficient.elasticity"),
    ("an elasticity nulled", lambda r: _sens(r, "data_stall_angle_rad").__setitem__(
        "elasticity", None), "aero_sensitivities: data_stall_angle_rad.elasticity stored None"),
    ("a constant's value", lambda r: _sens(r, "lift_slope_factor").__setitem__(
        "value", 1.3), "aero_sensitivities: lift_slope_factor.value stored 1.3"),
    # the record's form: exactly the writer's fields, numbers as numbers
    ("a field added", lambda r: _sens(r, "lift_slope_factor").__setitem__("note", "tunnel"),
     "aero_sensitivities: lift_slope_factor.note: recorded, but not a figure"),
    ("a field removed", lambda r: _sens(r, "lift_slope_factor").pop("elasticity"),
     "aero_sensitivities: lift_slope_factor.elasticity: missing"),
    ("a number as text", lambda r: _sens(r, "zero_lift_drag_coefficient").__setitem__(
        "d_objective_d_constant", str(_sens(r, "zero_lift_drag_coefficient")[
            "d_objective_d_constant"])),
     "aero_sensitivities: zero_lift_drag_coefficient malformed (not a number)"),
    ("a boolean", lambda r: _sens(r, "normal_force_coefficient").__setitem__(
        "d_objective_d_constant", False),
     "aero_sensitivities: normal_force_coefficient malformed (not a number)"),
    ("a constant renamed", lambda r: _sens(r, "lift_slope_factor").__setitem__(
        "constant", "lift_slope"), "aero_sensitivities: lift_slope_factor expected"),
    ("a unit", lambda r: _sens(r, "data_stall_angle_rad").__setitem__("unit", "J per deg"),
     "aero_sensitivities: data_stall_angle_rad expected"),
    ("one dropped", lambda r: r["aero_sensitivities"].pop(2),
     "aero_sensitivities: 7 constants expected"),
    ("all removed", lambda r: r.pop("aero_sensitivities"),
     "aero_sensitivities: 7 constants expected"),
    ("two swapped", lambda r: r["aero_sensitivities"].reverse(),
     "aero_sensitivities: lift_slope_factor expected"),
]


def _sens(r, name) -> dict:
    return next(s for s in r["aero_sensitivities"] if s["constant"] == name)


@pytest.mark.parametrize("what, edit, text", SCENARIO_EDITS + SENSITIVITY_EDITS,
                         ids=[e[0] for e in SCENARIO_EDITS + SENSITIVITY_EDITS])
def test_an_edited_aerodynamic_record_fails_named(fresh, what, edit, text):
    """Each edit of the scenario record or the sensitivities is caught by the comparison check
    makes, and the failing line names the edited figure."""
    fails = _fails(fresh, edit)
    assert any(text in f for f in fails), (what, fails)


def test_an_edited_aep_per_scenario_cell_fails_named(design_dir, fresh, tmp_path):
    """Every cell of aep_per_scenario.csv is recomputed (the scenario re-solves' per-bin powers):
    a power edited by 1 %, the overloaded scenario's empty column given powers, a column
    dropped or renamed, a row dropped: each fails, named."""
    _, bundle, *_ = fresh
    table = bundle.tables["aep_per_scenario"]
    header, rows = parse_csv((design_dir / "aep_per_scenario.csv").read_text())

    def differences(h, rs):
        path = tmp_path / "aep_per_scenario.csv"
        path.write_text(csv_text(h, rs))
        return table_differences("aep_per_scenario", table, path)

    assert differences(header, rows) == []
    edited = [list(r) for r in rows]
    edited[2][1 + HIGH_LD] *= 1.01
    assert any(d.startswith("row 3, power_disc_band_high_ld_W: recorded")
               for d in differences(header, edited))
    filled = [list(r) for r in rows]
    for r in filled:
        r[1 + LOW_LD] = r[1 + NOMINAL]
    assert any(d.startswith("row 1, power_disc_band_low_ld_W: recorded")
               for d in differences(header, filled))
    assert differences([h for i, h in enumerate(header) if i != 1 + RING],
                       [[x for i, x in enumerate(r) if i != 1 + RING] for r in rows])[0] \
        .startswith("header ")
    renamed = [h.replace("ring_ar1p0", "ring_ar1p2") for h in header]
    assert differences(renamed, rows)[0].startswith("header ")
    assert differences(header, rows[:-1]) == ["4 rows recorded, 5 recomputed"]


# --- end to end: one edit of each kind through `sailopt check` ------------------------------

@pytest.mark.parametrize("what, edit, text", [
    ("scenario AEP", _scale((*S, HIGH_LD, "aep_J"), 1.01),
     "FAIL result.json: aerodynamics.scenarios[4].aep_J: recorded"),
    ("scenario dropped", lambda r: r["aerodynamics"]["scenarios"].pop(RING_15),
     "FAIL result.json: aerodynamics.scenarios: 4 entries recorded, 5 recomputed"),
    ("expected AEP given", _set(("aerodynamics", "expected_aep_J"), 2.5e8),
     "FAIL result.json: aerodynamics.expected_aep_J: recorded"),
    ("C_D0 sensitivity", SENSITIVITY_EDITS[0][1],
     "FAIL aero_sensitivities: zero_lift_drag_coefficient stored"),
], ids=["scenario AEP", "scenario dropped", "expected AEP", "sensitivity"])
def test_check_fails_an_edited_record_end_to_end(design_dir, tmp_path, capsys, what, edit, text):
    d = _copy(design_dir, tmp_path)
    _edit(d, edit)
    rc, fails = _check(d, capsys)
    assert rc == 1 and any(text in f for f in fails), (what, fails)


def test_check_fails_an_edited_or_deleted_aep_per_scenario_csv(design_dir, tmp_path, capsys):
    d = _copy(design_dir, tmp_path)
    path = d / "aep_per_scenario.csv"
    header, rows = parse_csv(path.read_text())
    rows[3][1 + NOMINAL] *= 0.99
    path.write_text(csv_text(header, rows))
    rc, fails = _check(d, capsys)
    assert rc == 1 and any("aep_per_scenario.csv: row 4, power_disc_wing_W: recorded" in f
                           for f in fails), fails
    path.unlink()
    rc, fails = _check(d, capsys)
    assert rc == 1 and any("aep_per_scenario.csv: missing" in f for f in fails), fails
