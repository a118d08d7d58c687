"""Solver faults are reported with what failed and where, never written as a feasible result,
and the certificate rejects them."""

import json
from pathlib import Path

import numpy as np

from sailopt.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_design_stopped_at_iteration_limit_is_not_a_result(tmp_path, capsys):
    """IPOPT stopped by max_iter: status 'not_converged', exit 1, the certificate rejects it."""
    text = (ROOT / "studies" / "seed_1kw_design.yaml").read_text().replace(
        "n_sails: [1, 2]", "n_sails: [2]") + "max_iterations: 5\n"
    study = tmp_path / "limited.yaml"
    study.write_text(text)
    out = tmp_path / "limited"
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "IPOPT: Maximum_Iterations_Exceeded" in err
    res = json.loads((out / "result.json").read_text())
    assert res["status"] == "not_converged" and res["solver"]["status"] != "Solve_Succeeded"
    assert main(["check", str(out)]) == 1
    assert "FAIL solver status" in capsys.readouterr().out


def test_nonfinite_simulation_is_reported_not_written(tmp_path, capsys):
    """A step far too large for the stiffest mode blows the RK4 up: the run stops with the step
    where the state became non-finite, exit 1, and no result directory."""
    text = (ROOT / "studies" / "simulate_steady.yaml").read_text()
    text = "\n".join(ln for ln in text.splitlines() if not ln.startswith("simulation:"))
    text += "\nsimulation: {duration_s: 20.0, step_s: 0.1, tilt_limit_deg: 10.5}\n"
    study = tmp_path / "stiff.yaml"
    study.write_text(text)
    out = tmp_path / "stiff"
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "did not converge: non-finite state at step" in err
    assert not out.exists()


def test_singular_pose_in_sizing_fails_the_constraint():
    """A platform yawed onto its singular orientation: the sizing study counts the singular
    poses and fails, instead of printing huge forces."""
    from sailopt.config.loader import parse_study_text
    from sailopt.studies.sizing import run_sizing

    text = (ROOT / "studies" / "seed_1kw_sizing.yaml").read_text().replace(
        "home_yaw_deg: 60.0", "home_yaw_deg: -30.0").replace("n_wind_directions: 36",
                                                            "n_wind_directions: 4")
    out = run_sizing(parse_study_text(text))
    sing = [c for c in out.bundle.result["constraints"] if c["name"] == "singular poses"][0]
    assert not out.ok and not sing["satisfied"] and sing["value"] >= 1


def test_infeasible_qp_request_is_flagged_not_raised():
    """A return moment far beyond what the preload stroke can give: least-violation answer with
    the infeasible status, inside the box."""
    from sailopt.physics.platform_geometry import PlatformGeometry
    from sailopt.problems.preload import PreloadQPConfig, PreloadQPFast, build_preload_qp

    geom = PlatformGeometry.octahedral(1.2, 2.0, 1.0)
    cfg = PreloadQPConfig(stiffness_N_m=4e4, l_max_m=0.3)
    data = build_preload_qp(cfg, geom, *geom.home_pose, np.zeros(6), 0.3, np.full(6, 0.15),
                            np.full(6, 0.15), M_ref_Nm=1e9)
    res = PreloadQPFast(cfg).solve(data)
    assert res.status == "infeasible_least_violation" and not res.feasible
    assert np.all(res.l_m >= -1e-12) and np.all(res.l_m <= 0.3 + 1e-12)


def test_ipopt_statuses_map_to_honest_sailopt_statuses():
    """Only success is a result: restoration failure, iteration limit and invalid numbers are
    'not_converged', IPOPT's infeasibility is 'infeasible'."""
    from sailopt.problems.design import status_of

    assert status_of("Solve_Succeeded") == "optimal"
    for status in ("Restoration_Failed", "Maximum_Iterations_Exceeded", "Invalid_Number_Detected",
                   "Error_In_Step_Computation", "Maximum_CpuTime_Exceeded"):
        assert status_of(status) == "not_converged"
    assert status_of("Infeasible_Problem_Detected") == "infeasible"
