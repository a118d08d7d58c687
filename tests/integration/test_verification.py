"""Verification in the consistent 3-D model (issue 15, items 1–3): a design result read as a
station (round trip of mass, mass centre and rest tilt mode), the criteria holding on a design
whose recorded powers are what the 3-D model delivers, failing with the power reason on a
mis-modelled one (recorded power ×1.5), the energy balance of every run, and `sailopt verify`'s
exit codes. Short runs on three low wind bins with CasADi's virtual machine."""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from sailopt.cli import main
from sailopt.problems.simulation import static_equilibrium
from sailopt.problems.verification import (
    DesignSimulator,
    RunEnvelope,
    SteadyRun,
    VerificationLimits,
    judge,
    scheduled_ceiling,
)
from sailopt.studies.design_full_model import rest_tilt_mode
from sailopt.studies.verification import design_station, verify

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "results" / "seed_1kw_design"
KEEP = (4, 6, 8)  # the 3, 4 and 5 m/s bins of the shipped schedule


def test_design_station_round_trip():
    """The simulated station has the design's moving mass, mass-centre height, rest tilt
    frequency and pivot height (result.json kpis) to 1e-6."""
    station = design_station(SHIPPED)
    kpis = json.loads((SHIPPED / "result.json").read_text())["kpis"]
    model = station.station_model()
    assert model.mass.mass_kg == pytest.approx(kpis["moving_mass_kg"], rel=1e-6)
    assert model.mass.com_height_m == pytest.approx(kpis["mass_centre_height_m"], rel=1e-6)
    mode, _ = rest_tilt_mode(station.design)  # from the 12-state model's linearization
    assert math.sqrt(mode.eigenvalue_rad2_s2) == pytest.approx(
        kpis["rest_tilt_frequency_rad_s"], rel=1e-6)
    assert mode.pivot_height_m == pytest.approx(kpis["tilt_pivot_height_m"], rel=1e-6)
    # the constant-force support carries the weight: home is the equilibrium in still air
    x_eq = static_equilibrium(model, 0.0)
    assert np.allclose(x_eq[:3], model.geometry.home_position_m, atol=1e-9)
    assert np.allclose(x_eq[3:6], 0.0, atol=1e-9)
    assert station.control.windage_rate_max_per_s == pytest.approx(0.5)


def test_scheduled_ceiling_interpolates_and_holds():
    assert scheduled_ceiling(4.5, (4.0, 5.0), (1.0, 0.5)) == pytest.approx(0.75)
    assert scheduled_ceiling(3.0, (4.0, 5.0), (1.0, 0.5)) == pytest.approx(1.0)
    assert scheduled_ceiling(9.0, (4.0, 5.0), (1.0, 0.5)) == pytest.approx(0.5)


def _low_wind_result(tmp: Path, name: str, powers, amplitudes_rad=None) -> Path:
    """A copy of the shipped design result with only the 3, 4, 5 m/s bins and the given
    recorded powers (and amplitudes)."""
    result = json.loads((SHIPPED / "result.json").read_text())
    result["study"]["bins"] = {"first_m_s": 3.0, "last_m_s": 5.0, "width_m_s": 1.0}
    result["design"]["schedule"] = [result["design"]["schedule"][j] for j in KEEP]
    for b, a in zip(result["design"]["schedule"], amplitudes_rad or [], strict=False):
        b["amplitude_deg"] = math.degrees(a)
    result["kpis"]["power_per_bin_W"] = list(powers)
    out = tmp / name
    out.mkdir()
    (out / "result.json").write_text(json.dumps(result))
    return out


def test_holds_when_recorded_power_is_the_3d_power_and_fails_when_scaled(tmp_path):
    """A design whose recorded powers are the 3-D model's holds (steady runs settle, tilt and
    incidence stay low at 3–5 m/s); the same design with its recorded powers ×1.5 fails, with
    the power criterion named for every bin."""
    opts = {"quick": True, "compiled": False, "max_duration_s": 240.0, "step_s": 0.01}
    shipped = json.loads((SHIPPED / "result.json").read_text())["kpis"]["power_per_bin_W"]
    first = verify(_low_wind_result(tmp_path, "as_designed", [shipped[j] for j in KEEP]), **opts)
    measured = [s.electrical_power_W for s in first.steady]
    amps = [s.amplitude_rad for s in first.steady]
    assert all(s.envelope.energy_residual_relative < 1e-6 for s in first.steady)
    assert all(p > 0 for p in measured)
    good = verify(_low_wind_result(tmp_path, "calibrated", measured, amps), **opts)
    assert good.holds, good.verdict.reasons
    bad = verify(_low_wind_result(tmp_path, "scaled", [1.5 * p for p in measured], amps), **opts)
    assert not bad.holds
    power_reasons = [r for r in bad.verdict.reasons if "3-D power" in r and "differs -3" in r]
    assert [r.split(":")[0] for r in power_reasons] == [
        "steady 3 m/s", "steady 4 m/s", "steady 5 m/s"], bad.verdict.reasons
    assert len(bad.verdict.reasons) == 3  # nothing but the power criterion fails


def test_judge_names_fall_over_and_limit_breaches():
    lim = VerificationLimits(math.radians(10), math.radians(10), 1e5, 0.3, 0.5, 3.0)
    ok = RunEnvelope(tilt_max_rad=0.05, leg_length_min_m=1.0, leg_length_max_m=2.0,
                     leg_force_max_N=1e4, stroke_max_m=0.1, duration_s=100.0)
    run = SteadyRun(5.0, 0.5, True, [0.05], 0.05, 0.0, 6.0, 10.0, 20.0, ok)
    assert judge([10.0], [run], [("NTM", ok)], lim).holds
    fallen = RunEnvelope(fell_over=True, failure="tilt beyond 45°", duration_s=12.0)
    strong = RunEnvelope(**(ok.to_dict() | {"leg_force_max_N": 2e5, "stroke_max_m": 0.4}))
    v = judge([10.0], [run], [("NTM a", fallen), ("EOG", strong)], lim)
    assert not v.holds
    assert any("NTM a: falls over" in r for r in v.reasons)
    assert any("EOG: leg force" in r for r in v.reasons)
    assert any("EOG: spring stroke" in r for r in v.reasons)


def test_cli_verify_exit_codes(tmp_path, capsys):
    """Exit 2 on a folder that is not a design result; --out never a result folder."""
    assert main(["verify", str(ROOT / "results" / "simulate_steady"), "--quick"]) == 2
    assert "not a design or Pareto result" in capsys.readouterr().err
    assert main(["verify", str(tmp_path), "--quick"]) == 2
    copy = tmp_path / "copy"
    shutil.copytree(SHIPPED, copy, ignore=shutil.ignore_patterns("*.png", "*.html"))
    from sailopt.problems.verification import Verdict
    from sailopt.studies.verification import VerificationReport, write_report

    rep = VerificationReport("design", [], [], [], [], [], 0.0, 0.0, Verdict(True, ()), True)
    with pytest.raises(Exception, match="result folder"):
        write_report(rep, copy)


def test_simulator_runs_without_compiler_flag():
    station = design_station(SHIPPED)
    sim = DesignSimulator(station.station_model(), station.control, compiled=False)
    assert sim.compiled is False


def test_run_and_check_fail_a_design_modelled_without_its_3d_margins(tmp_path, capsys):
    """A deliberately mis-modelled design: the shipped study solved without the design model's
    3-D margins (apparent incidence up to the stall angle, inside the stall blend, and no
    stability margin) works where the drag rises steeply with incidence, so the 3-D model
    does not reproduce it: ``sailopt run`` records it as not holding and exits 1, and
    ``sailopt check`` re-runs the verification and exits 1 naming the failed criterion."""
    import yaml

    from sailopt.cli import main

    study = yaml.safe_load((ROOT / "studies" / "seed_1kw_design.yaml").read_text())
    # the seeds' ring-wing model, whose stall blend at beta_M is what the margins keep clear of
    # (the fitted model stalls near 45 deg, far from the 10 deg tilt limit)
    study |= {"name": "no_margins", "n_sails": [2], "n_starts": 1, "verification": "steady",
              "aerodynamics": {"model": "ring_wing", "stall_model": "seed"},
              "model": dict(study.get("model", {}), verification_margin=0.0,
                            stall_onset_widths=0.0, stability_margin=0.0)}
    path = tmp_path / "no_margins.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    res = json.loads((out / "result.json").read_text())
    assert res["status"] == "does_not_hold_in_3d"
    assert not res["verification"]["holds"] and res["verification"]["reasons"]
    capsys.readouterr()
    assert main(["check", str(out)]) == 1
    text = capsys.readouterr().out
    assert "3-D verification: steady" in text
