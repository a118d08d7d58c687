"""The Python API (sailopt.api, re-exported from sailopt): a light import, typed results with
units, the shipped design's AEP from DesignProblem, run() with and without a result folder, and
the examples/ walkthrough."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import sailopt
from sailopt import api

ROOT = Path(__file__).resolve().parents[2]


def test_import_sailopt_is_light_and_pins_blas_first():
    """``import sailopt`` loads neither CasADi nor the studies, and the BLAS thread variables are
    set before anything can load MUMPS; the API appears on first use."""
    code = ("import os, sys, sailopt; print('casadi' in sys.modules, "
            "os.environ['OPENBLAS_NUM_THREADS']); sailopt.DesignProblem; "
            "print('casadi' in sys.modules)")
    env = {k: v for k, v in __import__("os").environ.items()
           if k not in sailopt.BLAS_THREAD_VARIABLES}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env).stdout.split()
    assert out == ["False", "1", "True"]
    assert "DesignProblem" in dir(sailopt)
    with pytest.raises(AttributeError, match="no attribute"):
        _ = sailopt.no_such_name


def test_quantity_is_a_float_with_its_unit():
    q = api.Quantity(95.5, "kWh", "aep_kWh")
    assert q == 95.5 and q + 1 == 96.5 and f"{q:.1f}" == "95.5"
    assert q.unit == "kWh" and repr(q) == "95.5 kWh"
    assert api.unit_of("peak_leg_force_N") == "N" and api.unit_of("planform_area_total_m2") == "m²"
    assert api.unit_of("rest_tilt_frequency_rad_s") == "rad/s" and api.unit_of("n_pareto") == "-"


def test_design_problem_reproduces_the_shipped_aep():
    """The issue's one-liner: the shipped quasi-static design's AEP, from the study (its kept
    sail count only: each count is solved on its own, so the kept one's starts and end are the
    shipped run's; the whole study is the regression test's)."""
    shipped = json.loads((ROOT / "results/seed_1kw_design/result.json").read_text())
    study = yaml.safe_load((ROOT / "studies/seed_1kw_design.yaml").read_text())
    study["n_sails"] = [int(shipped["design"]["n_sails"]["value"])]
    solution = sailopt.DesignProblem.from_study(study).solve()
    assert solution.ok
    assert solution.kpis["aep_kWh"] == pytest.approx(shipped["kpis"]["aep_kWh"], rel=1e-9)
    assert solution.kpis["aep_kWh"].unit == "kWh"
    assert solution.design.n_sails == shipped["design"]["n_sails"]["value"]
    for name, value in solution.design.to_values().items():
        assert value == pytest.approx(shipped["design"][name]["value"], rel=1e-9), name
    assert all(c.satisfied for c in solution.constraints)
    assert solution.sensitivities and all(s.unit.startswith("J per") for s in
                                          solution.sensitivities)


def _small_sizing() -> dict:
    study = yaml.safe_load((ROOT / "studies/seed_1kw_sizing.yaml").read_text())
    study["name"] = "api_sizing"
    return study


def test_design_problem_solves_with_the_studys_start_sampling(tmp_path):
    """DesignProblem.solve draws its starts as the study says: with space-filling starts
    (seeded) it keeps the design `run` keeps, every value to 1e-12 (the same starts, the same
    solves)."""
    from tests.integration.test_design import _study

    study = _study(n_sails=[1], n_starts=3, start_sampling="space_filling", start_seed=7)
    solution = sailopt.DesignProblem.from_study(study).solve()
    result = api.run(study, tmp_path / "out")
    assert solution.ok and result.ok
    run_values = json.loads((tmp_path / "out" / "result.json").read_text())["design"]
    for name, value in solution.design.to_values().items():
        assert value == pytest.approx(run_values[name]["value"], rel=1e-12), name


def test_run_without_a_folder_writes_nothing_and_with_one_writes_the_bundle(tmp_path,
                                                                             monkeypatch):
    monkeypatch.chdir(tmp_path)
    mem = sailopt.run(_small_sizing())
    assert mem.path is None and not list(tmp_path.iterdir())
    assert mem.ok and mem.status == "feasible"
    assert isinstance(mem.kpis["max_leg_force_N"], api.Quantity)
    assert mem.kpis["max_leg_force_N"].unit == "N"
    assert all(isinstance(c, api.Constraint) for c in mem.constraints)
    written = sailopt.run(_small_sizing(), out=tmp_path / "out")
    assert written.path == (tmp_path / "out").resolve()
    record = json.loads((written.path / "result.json").read_text())
    assert record["kpis"]["max_leg_force_N"] == pytest.approx(float(mem.kpis["max_leg_force_N"]))
    assert (written.path / "report.html").is_file()


def test_run_refuses_a_foreign_folder_naming_the_option(tmp_path):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    with pytest.raises(sailopt.api.StudyInputError, match="out"):
        sailopt.run(_small_sizing(), out=foreign)
    assert (foreign / "notes.txt").read_text() == "keep me"


def test_design_problem_needs_a_design_study():
    with pytest.raises(api.StudyInputError, match="design"):
        sailopt.DesignProblem.from_study(_small_sizing())


def test_walkthrough_example_runs(tmp_path):
    """examples/design_walkthrough.py (sizing → design → Pareto → simulation) runs on its quick
    grids and writes its figure."""
    proc = subprocess.run([sys.executable, str(ROOT / "examples/design_walkthrough.py"),
                           str(tmp_path), "--quick"], capture_output=True, text=True, cwd=ROOT,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    png = tmp_path / "walkthrough.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    aep = float(proc.stdout.split("AEP ")[1].split()[0])
    assert math.isfinite(aep) and aep > 0
