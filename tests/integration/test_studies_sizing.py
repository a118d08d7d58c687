"""The sizing study and the platform calculator end to end: numbers a reader can check by hand,
the result directory contract, and reproducibility."""

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from sailopt.cli import main
from sailopt.config.loader import load_study
from sailopt.studies.platform_calc import platform_report
from sailopt.studies.sizing import run_sizing

ROOT = Path(__file__).resolve().parents[2]
SEED_STUDY = ROOT / "studies" / "seed_1kw_sizing.yaml"


@pytest.fixture(scope="module")
def seed_result(tmp_path_factory):
    out = tmp_path_factory.mktemp("res") / "seed"
    assert main(["run", str(SEED_STUDY), "--out", str(out), "--quiet"]) == 0
    return out, json.loads((out / "result.json").read_text())


def test_seed_areas_match_hand_calculation(seed_result):
    """S = 2N/(ηρv³): 209.0 m² at 2.5 m/s and 120.9 m² at 3 m/s (ρ = 1.225, η = 0.5, N = 1 kW)."""
    _, res = seed_result
    by_speed = {c["wind_speed_m_s"]: c for c in res["design"]["sails_by_speed"]
                if "unfolded" not in c["case"]}
    assert by_speed[2.5]["seed_area_m2"] == pytest.approx(2 * 1000 / (0.5 * 1.225 * 2.5**3), rel=1e-12)
    assert by_speed[3.0]["seed_area_m2"] == pytest.approx(2 * 1000 / (0.5 * 1.225 * 27), rel=1e-12)
    for c in by_speed.values():  # frontal areas of the identical sails add up to S
        assert c["frontal_area_total_m2"] == pytest.approx(c["seed_area_m2"], rel=1e-9)
        assert c["outer_diameter_m"] <= 8.0 + 1e-12


def test_seed_sizing_claim_flagged_in_audit(seed_result):
    """η = 0.5 on the frontal area exceeds the drag-device bound (4/27)·1.24 = 0.184."""
    _, res = seed_result
    lines = [ln for ln in res["audit"]["lines"] if ln["area_name"] == "sail frontal"]
    assert lines and all("EXCEEDS DRAG-DEVICE BOUND" in ln["flags"] for ln in lines)
    assert all(ln["power_coefficient"] == pytest.approx(0.5, rel=1e-9) for ln in lines)


def test_result_contract(seed_result):
    out, res = seed_result
    for key in ("study", "design", "kpis", "constraints", "audit", "versions", "status", "run"):
        assert key in res
    assert set(res["versions"]) >= {"sailopt", "casadi", "python"}
    for c in res["constraints"]:
        assert set(c) >= {"name", "value", "lower", "upper", "unit", "satisfied"}
    assert res["status"] == "feasible"
    rows = list(csv.DictReader((out / "poses.csv").open()))
    study = load_study(SEED_STUDY)
    n_cases = len(study.sizing.design_wind_speeds_m_s) + 1
    assert len(rows) == n_cases * study.loads.n_wind_directions * (study.loads.n_tilts + 1)
    assert not list(out.parent.glob(".seed*")), "staging folders left behind"


def test_statics_of_every_pose_balance(seed_result):
    """Each row's leg forces satisfy Σ f_i u_i + F = 0 (seed 000 eq. 18, force part): checked
    from the CSV alone with the leg directions rebuilt from the pose."""
    from sailopt.physics.platform import tilt_pose
    from sailopt.physics.platform_geometry import leg_unit_vectors
    from sailopt.studies.build import platform_geometry

    out, _ = seed_result
    study = load_study(SEED_STUDY)
    geom = platform_geometry(study.platform)
    rows = list(csv.DictReader((out / "poses.csv").open()))
    for row in rows[:: max(1, len(rows) // 40)]:
        p, R = tilt_pose(geom, math.radians(float(row["alpha_deg"])),
                         math.radians(float(row["tilt_deg"])),
                         study.working_body.mass_centre_height_m)
        u = leg_unit_vectors(geom, p, R)
        u = u if u.shape == (6, 3) else u.T
        f = np.array([float(row[f"f{n}_N"]) for n in geom.leg_names])
        F = np.array([float(row[k]) for k in ("Fx_N", "Fy_N", "Fz_N")])
        np.testing.assert_allclose(u.T @ f + F, 0.0, atol=1e-6 * max(1.0, np.abs(F).max()))


def test_same_study_same_bytes(tmp_path):
    """Reproducibility: two runs give identical result.json apart from the 'run' block."""
    study = load_study(SEED_STUDY)
    a = run_sizing(study, ROOT / "studies").bundle.result
    b = run_sizing(study, ROOT / "studies").bundle.result
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def test_infeasible_study_exits_1_and_names_constraint(tmp_path, capsys):
    text = SEED_STUDY.read_text().replace("leg_force_rating_N: 300000.0", "leg_force_rating_N: 10.0")
    study = tmp_path / "tight.yaml"
    study.write_text(text)
    out = tmp_path / "tight"
    assert main(["run", str(study), "--out", str(out)]) == 1
    assert "FAILED: leg force, worst pose and case" in capsys.readouterr().err
    assert json.loads((out / "result.json").read_text())["status"] == "infeasible"


def test_platform_calculator_regular_octahedron_vertical_load():
    """Regular octahedron (a = b, H = a√(2/3)): legs of length a; a vertical load W splits into
    six equal compressions W/(6 cos γ) with cos γ = H/a."""
    a = 1.3
    H = a * math.sqrt(2 / 3)
    rep = platform_report(a, a, H, 60.0, wrench=(0, 0, -900.0, 0, 0, 0))
    np.testing.assert_allclose(rep["leg_lengths_m"], a, rtol=1e-12)
    np.testing.assert_allclose(rep["leg_forces_N"], 900 / (6 * H / a), rtol=1e-12)
    assert not rep["singular"]
    assert len(rep["nodes_upper_m"]) == 3 and len(rep["legs"]) == 6


def test_platform_calculator_reports_singular_pose(capsys):
    """a = b octahedral platform rotated 90° about the vertical from its central pose is singular
    (Fichter 1986): reported as singular with no forces, exit 1."""
    code = main(["platform", "--a", "1", "--b", "1", "--height", "0.8", "--pose", "0", "0", "0.8",
                 "0", "0", "90", "--wrench", "0", "0", "-100", "0", "0", "0", "--json"])
    rep = json.loads(capsys.readouterr().out)
    assert code == 1 and rep["singular"] and rep["leg_forces_N"] is None
    assert rep["condition_number"] is None


def test_platform_calculator_bad_input_exit_2(capsys):
    assert main(["platform", "--a", "-1", "--b", "1", "--height", "1"]) == 2
    assert "--a: must be a positive length" in capsys.readouterr().err


def test_report_is_self_contained_and_regenerates(seed_result, tmp_path):
    """report.html embeds its figures (opens offline), report.md lists every constraint, and
    'sailopt report' regenerates both from the directory alone."""
    import shutil

    out, res = seed_result
    html_text = (out / "report.html").read_text()
    assert html_text.count("data:image/png;base64,") == len(list(out.glob("fig_*.png"))) == 4
    assert "src='http" not in html_text and 'src="http' not in html_text
    md = (out / "report.md").read_text()
    for c in res["constraints"]:
        assert c["name"] in md
    assert "EXCEEDS DRAG-DEVICE BOUND" in md
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "report.md").unlink()
    assert main(["report", str(copy)]) == 0
    assert (copy / "report.md").read_text() == md


def test_report_of_missing_result_exit_2(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "no result.json" in capsys.readouterr().err
