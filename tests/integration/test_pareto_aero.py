"""A Pareto front's chosen design under the named aerodynamic scenarios (issue 19): the records a
design study writes (``aerodynamics``: the AEP per scenario with the hardware fixed and the
schedule re-optimised; ``aero_sensitivities``; ``aep_per_scenario.csv``), for the front's
chosen point only, in its report, and recomputed by ``sailopt check`` from the stored point (a
Pareto result's result.json carries no hash: an edit is caught by the recomputation).

A small front of the shipped study (tests/pareto_small.py: two budgets, one start, six wind
directions, whole-m/s bins, no 3-D runs), written once by the current code."""

import json
from pathlib import Path

import pytest

from sailopt.cli import main
from sailopt.studies.recompute import parse_csv
from tests.aero_small import check_failures
from tests.pareto_small import small_pareto_study
from tests.result_copies import copy_result, edit_result_json

HIGH_LD = 4  # disc_band_high_ld, the fifth scenario of the record
CD0 = 2  # zero_lift_drag_coefficient, the third constant


@pytest.fixture(scope="module")
def front_dir(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("pareto_aero")
    out = folder / "pareto_aero_small"
    study = small_pareto_study(folder, n_points=2)
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 0
    return out


def test_the_chosen_design_has_the_design_studys_records(front_dir):
    """The chosen point's scenario record and sensitivities have the design study's form; the
    nominal scenario re-optimised with the chosen hardware, from the point's own schedule, has
    at least its AEP; each elasticity is d × value / AEP; the report shows both tables and the
    worst scenario beside the headline."""
    r = json.loads((front_dir / "result.json").read_text())
    k = r["design"]["chosen_point"]["value"]
    aero, sens = r["aerodynamics"], r["aero_sensitivities"]
    sc = aero["scenarios"]
    assert [s["name"] for s in sc] == ["disc_wing", "ring_ar1p0", "ring_ar1p5",
                                      "disc_band_low_ld", "disc_band_high_ld"]
    aep = r["front"][k]["aep_J"]
    assert sc[0]["aep_J"] >= aep * (1 - 1e-6)
    assert [s["constant"] for s in sens][CD0] == "zero_lift_drag_coefficient"
    assert len(sens) == 7 and sens[CD0]["d_objective_d_constant"] > 0  # a drag machine
    for s in sens:
        assert set(s) == {"constant", "value", "d_objective_d_constant", "unit", "elasticity"}
        assert s["elasticity"] == pytest.approx(
            s["d_objective_d_constant"] * s["value"] / aep, rel=1e-9, abs=1e-15)
    header, rows = parse_csv((front_dir / "aep_per_scenario.csv").read_text())
    assert header == ["wind_speed_m_s", *(f"power_{s['name']}_W" for s in sc)]
    assert len(rows) == 12  # 1-12 m/s, whole-m/s bins
    report = (front_dir / "report.md").read_text()
    assert f"Chosen design (point {k}): AEP per aerodynamic scenario" in report
    assert f"Chosen design (point {k}): sensitivity of the objective" in report
    assert "chosen design's AEP, worst aerodynamic scenario" in report


def test_check_fails_an_edited_chosen_design_record(front_dir, tmp_path, capsys):
    """One copy, two edits: the chosen design's high-L/D scenario AEP +1 % and its C_D0
    sensitivity +1 %. check fails on exactly these two, each named (and result.json's count of
    differences), beside the small study's one expected failure (no 3-D runs:
    ``verification: none``)."""
    d = copy_result(front_dir, tmp_path)

    def edit(r):
        r["aerodynamics"]["scenarios"][HIGH_LD]["aep_J"] *= 1.01
        r["aero_sensitivities"][CD0]["d_objective_d_constant"] *= 1.01

    edit_result_json(d, edit)
    rc, fails = check_failures(d, capsys)
    assert rc == 1
    assert len(fails) == 4, fails
    assert any("not verified in the 3-D model" in f for f in fails), fails
    assert any("result.json reproduced" in f for f in fails), fails
    assert any(f"result.json: aerodynamics.scenarios[{HIGH_LD}].aep_J: recorded" in f
               for f in fails), fails
    assert any(f"result.json: aero_sensitivities[{CD0}].d_objective_d_constant: recorded" in f
               for f in fails), fails
