"""`sailopt check` on a design result's duals and solver records (issue 16, item 2): the
sensitivities are certified as multipliers of the stored design (KKT stationarity solved with
the signs each side requires, no re-solve); the search log (log/: every start's and every sail
count's end, every stage's iterations and wall time, IPOPT's history) is outside the certified
set and named as not certified, and any of it put back into result.json fails; the kept
solve's status is a success for a feasible result; run and versions are provenance, checked
well-formed and named as not certified."""

import json
from pathlib import Path

import numpy as np
import pytest

from sailopt.cli import main
from sailopt.problems import design as dn
from tests.result_copies import copy_result as _copy
from tests.result_copies import edit_result_json as _edit

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def design_dir(tmp_path_factory):
    """A quasi-static design result written by the current code: the shipped study on the
    ring-wing aerodynamics, which has no aerodynamic scenarios (these tests are about the duals
    and the solver records; recomputing the fitted model's five scenario re-solves took about a
    minute per check, and the scenarios' own edits are tested in test_aero_scenario_tamper),
    with two starts per sail count (the shipped six took this fixture 138 s; a non-kept start
    is all the search-log tests need)."""
    import yaml

    base = tmp_path_factory.mktemp("design")
    study = yaml.safe_load((ROOT / "studies" / "seed_1kw_design.yaml").read_text())
    study["aerodynamics"] = {"model": "ring_wing", "stall_model": "seed"}
    study["n_starts"] = 2
    path = base / "seed_1kw_design.yaml"
    path.write_text(yaml.safe_dump(study))
    out = base / "seed_1kw_design"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    return out


def _check(d, capsys) -> tuple[int, str]:
    capsys.readouterr()
    rc = main(["check", str(d)])
    cap = capsys.readouterr()
    assert "Traceback" not in cap.out + cap.err
    return rc, cap.out


def test_genuine_design_passes_with_kkt_and_records(design_dir, tmp_path, capsys):
    rc, out = _check(_copy(design_dir, tmp_path), capsys)
    assert rc == 0, [ln for ln in out.splitlines() if "FAIL" in ln]
    assert "ok   KKT point without a re-solve" in out
    assert "ok   recorded sensitivities are multipliers" in out
    assert "ok   solver status consistent" in out


def test_a_determined_sensitivity_edited_by_one_percent_fails(design_dir, tmp_path, capsys):
    d = _copy(design_dir, tmp_path)

    def edit(r):
        s = r["sensitivities"][0]  # the largest: its dual is determined at the stored design
        s["d_objective_d_limit"] *= 1.01
    _edit(d, edit)
    rc, out = _check(d, capsys)
    assert rc == 1 and "FAIL recorded sensitivities are multipliers" in out


def test_a_sensitivity_of_an_inactive_row_fails(design_dir, tmp_path, capsys):
    d = _copy(design_dir, tmp_path)
    _edit(d, lambda r: r["sensitivities"].append(
        {"constraint": "moving mass within limit", "d_objective_d_limit": 1e6,
         "unit": "J per kg"}))
    rc, out = _check(d, capsys)
    assert rc == 1 and "sensitivity of moving mass within limit" in out \
        and "not active at the stored design" in out


def test_a_recorded_sensitivity_removed_fails(design_dir, tmp_path, capsys):
    d = _copy(design_dir, tmp_path)
    _edit(d, lambda r: r["sensitivities"].pop(1))
    rc, out = _check(d, capsys)
    assert rc == 1 and "FAIL recorded sensitivities are multipliers" in out


def test_the_search_log_is_named_not_certified_and_outside_the_certified_set(design_dir,
                                                                            tmp_path, capsys):
    """log/ (IPOPT's iteration history and the stage wall times) cannot be recomputed, so it is
    not certified: editing its numbers changes nothing the certificate or the report uses, and
    check says so in one NOT CERTIFIED line. Its shape is still the writer's: a file missing
    from it, an extra file in it, or the history put back among the certified files fails."""
    d = _copy(design_dir, tmp_path)
    conv = d / "log" / "convergence.csv"
    lines = conv.read_text().splitlines()
    for k in (3, len(lines) - 1):  # an interior row and the last one
        cells = lines[k].split(",")
        cells[1] = str(1.01 * float(cells[1]))
        lines[k] = ",".join(cells)
    conv.write_text("\n".join(lines) + "\n")
    stats = d / "log" / "solver_stats.csv"
    rows = stats.read_text().splitlines()
    rows[1] = ",".join([*rows[1].split(",")[:-1], "123.0"])
    stats.write_text("\n".join(rows) + "\n")
    rc, out = _check(d, capsys)
    starts = d / "log" / "starts.csv"  # a non-kept start's objective, edited
    rows = starts.read_text().splitlines()
    k = next(i for i, r in enumerate(rows) if r.endswith(",False") and ",J," in r)
    cells = rows[k].split(",")
    cells[3] = str(2.0 * float(cells[3]))
    rows[k] = ",".join(cells)
    starts.write_text("\n".join(rows) + "\n")
    rc, out = _check(d, capsys)
    assert rc == 0, [ln for ln in out.splitlines() if "FAIL" in ln]
    assert "ok   NOT CERTIFIED: log/ (by_n_sails.csv, convergence.csv" in out
    assert "convergence.csv" not in (d / "report.md").read_text()
    result = json.loads((d / "result.json").read_text())
    assert "starts" not in result and "by_n_sails" not in result["kpis"]
    assert set(result["solver"]) == {"name", "status", "note"}

    (d / "log" / "extra.csv").write_text("a\n1\n")
    rc, out = _check(d, capsys)
    assert rc == 1 and "FAIL log/extra.csv: not a file this result writes" in out
    (d / "log" / "extra.csv").unlink()
    conv.unlink()
    rc, out = _check(d, capsys)
    assert rc == 1 and "FAIL log/convergence.csv: missing" in out
    stats.rename(d / "solver_stats.csv")
    rc, out = _check(d, capsys)
    assert rc == 1 and "FAIL file solver_stats.csv: not a file this result writes" in out


@pytest.mark.parametrize("edit, text", [
    # a record of the search put back into result.json is not a figure the certificate
    # recomputes: it fails as one the result does not have
    (lambda r: r["solver"].__setitem__("iterations", 123), "solver.iterations: recorded, but"),
    (lambda r: r.__setitem__("starts", [{"start": 1, "status": "Solve_Succeeded",
                                         "objective": 1.0, "unit": "J", "kept": True}]),
     "starts: recorded, but"),
    (lambda r: r["kpis"].__setitem__("by_n_sails", {"1": {"status": "Solve_Succeeded",
                                                         "objective": 1.0}}),
     "kpis.by_n_sails: recorded, but"),
    (lambda r: r["solver"].__setitem__("status", "Maximum_Iterations_Exceeded"),
     "solver record: solver.status 'Maximum_Iterations_Exceeded' for a feasible result"),
    # provenance: not certified, but it must be what the writer writes
    (lambda r: r["run"].__setitem__("wall_time_s", -1.0), "provenance: run.wall_time_s"),
    (lambda r: r["run"].__setitem__("by_hand", True), "provenance: run.by_hand"),
    (lambda r: r["versions"].__setitem__("sailopt", "any text"), "provenance: versions.sailopt"),
    (lambda r: r.pop("versions"), "provenance: versions: missing"),
])
def test_search_records_and_provenance_edits_fail(design_dir, tmp_path, capsys, edit, text):
    d = _copy(design_dir, tmp_path)
    _edit(d, edit)
    rc, out = _check(d, capsys)
    fails = [ln for ln in out.splitlines() if "FAIL" in ln]
    assert rc == 1 and any(text in ln for ln in fails), fails


def test_provenance_is_named_not_certified(design_dir, tmp_path, capsys):
    """run and versions cannot be recomputed (a re-run is another run): checked well-formed,
    named as not certified, and an edit that keeps them well-formed is not a failure."""
    d = _copy(design_dir, tmp_path)
    _edit(d, lambda r: r["run"].__setitem__("wall_time_s", 1.5))
    rc, out = _check(d, capsys)
    assert rc == 0, [ln for ln in out.splitlines() if "FAIL" in ln]
    assert "ok   NOT CERTIFIED: run, versions (provenance" in out


@pytest.fixture(scope="module")
def periodic_dir(tmp_path_factory):
    """A small periodic design result written by the current code (three bins, six wind
    directions: seconds, where the shipped periodic study takes minutes)."""
    from tests.periodic_small import small_periodic_result

    return small_periodic_result(tmp_path_factory.mktemp("periodic"), "periodic_small_records")


def test_periodic_sensitivities_recomputed_and_a_tamper_fails(periodic_dir):
    """A periodic design's sensitivities are recomputed as multipliers of its stored design
    (sparse signed least squares over its active rows, ~400 here, no re-solve: every equality
    row of the orbits is among them): the genuine record holds, its largest sensitivity ×1.01
    does not."""
    from sailopt.config.loader import parse_study_dict
    from sailopt.studies.design_rebuild import rebuilt_x
    from sailopt.studies.duals import kkt_certificate

    r = json.loads((periodic_dir / "result.json").read_text())
    spec, inputs, x = rebuilt_x(parse_study_dict(r["study"], "result.json study"), r)
    checks, info = kkt_certificate(spec, inputs, x, r["sensitivities"])
    assert all(c.ok for c in checks), [(c.name, c.value, c.note) for c in checks]
    nlp = dn.design_nlp(spec)
    lo, hi = nlp.row_bounds(inputs.limits)
    equalities = set(np.flatnonzero(lo == hi))
    assert info["residual"] <= 1e-6 and equalities <= set(info["rows"].tolist())
    assert len(info["rows"]) > len(equalities)  # and some limits bind
    tampered = [dict(s) for s in r["sensitivities"]]
    tampered[0]["d_objective_d_limit"] *= 1.01
    checks, _ = kkt_certificate(spec, inputs, x, tampered)
    assert not checks[-1].ok and "recorded sensitivities are multipliers" in checks[-1].name
