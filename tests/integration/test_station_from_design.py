"""A design result is a station the simulator can run (issue 15, item 1): ``station:
{from_design: ...}`` in a simulate or control study carries every design quantity, read through
the certificate's strict readers, and the simulated station is the design's (round trip)."""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from sailopt.cli import main
from sailopt.config.loader import parse_study_dict, parse_study_text
from sailopt.errors import StudyInputError
from sailopt.physics.dynamics import controls_vector
from sailopt.physics.station import Design
from sailopt.problems.linearize import linearize
from sailopt.problems.simulation import static_equilibrium
from sailopt.studies.design import model_constants
from sailopt.studies.simulate import resolved_study, run_simulate, study_station

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "results" / "seed_1kw_design"
PARETO = ROOT / "results" / "pareto_aep_cost"
SHORT = "simulation: {duration_s: 4.0, step_s: 0.005, output_every: 5, tilt_limit_deg: 10.5}\n"


def _study(kind: str = "simulate", station: str = "{from_design: seed_1kw_design}",
           extra: str = ""):
    text = (f"name: s\nkind: {kind}\nstation: {station}\n"
            f"wind: {{kind: steady, mean_m_s: 5.0, direction_deg: 30.0}}\n{SHORT}{extra}")
    return parse_study_text(text, base_dir=ROOT / "results")


def _rest_tilt_mode(model, preloads_m):
    """Lowest eigenpair of the small-oscillation problem K v = ω² M v of the 12-state
    Newton–Euler model at its static equilibrium in still air, restricted to the wind-plane
    pair (y, −θ_x) that the platform's mirror planes decouple: (ω² rad²/s², pivot height m)."""
    x_eq = static_equilibrium(model, preloads_m)
    lin = linearize(model, x_eq, controls_vector(1.0, preloads_m))
    P = np.zeros((6, 2))
    P[1, 0], P[3, 1] = 1.0, -1.0
    K = 0.5 * (lin.stiffness + lin.stiffness.T)
    lam, vec = scipy.linalg.eigh(P.T @ K @ P, P.T @ lin.mass @ P)
    return float(lam[0]), float(-vec[0, 0] / vec[1, 0])


@pytest.mark.parametrize("kind", ["simulate", "control"])
def test_round_trip_mass_inertia_and_rest_tilt_mode(kind):
    """The station a simulate or control study runs has the design's moving mass, mass-centre
    height, inertia and rest tilt mode (period 2π/ω and pivot of result.json's kpis, to 1e-6):
    the constant-force support keeps home the equilibrium, the control study's base preload
    (free length lengthened by it) leaves the dynamics unchanged."""
    result = json.loads((SHIPPED / "result.json").read_text())
    kpis = result["kpis"]
    study = resolved_study(_study(kind), ROOT / "results")
    base = study.controller.base_preload_m if kind == "control" else 0.0
    station = study_station(study, free_length_extra_m=base)
    model = station.model
    design = Design.from_values(result["design"], constants=model_constants(
        parse_study_dict(result["study"])))
    assert model.mass.mass_kg == pytest.approx(kpis["moving_mass_kg"], rel=1e-9)
    assert model.mass.com_height_m == pytest.approx(kpis["mass_centre_height_m"], rel=1e-9)
    inertia = design.mass_properties().inertia_kg_m2
    assert np.diag(model.mass.inertia_com_kg_m2)[:2] == pytest.approx([inertia, inertia],
                                                                      rel=1e-12)
    omega2, pivot = _rest_tilt_mode(model, base)
    assert 2 * math.pi / math.sqrt(omega2) == pytest.approx(kpis["period_s"], rel=1e-6)
    assert pivot == pytest.approx(kpis["tilt_pivot_height_m"], rel=1e-6)
    x_eq = static_equilibrium(model, base)
    assert np.allclose(x_eq[:3], model.geometry.home_position_m, atol=1e-9)
    # the design's control: per-bin windage and preload, the actuator's rate limit
    c = station.control
    sched = result["design"]["schedule"]
    assert list(c.windage_max) == [b["windage"] for b in sched]
    assert list(c.preload_m) == [b["preload_m"] for b in sched]
    assert c.windage_rate_max_per_s == result["study"]["limits"]["windage_rate_max_per_s"]
    assert model.legs[0].friction_N == result["study"]["model"]["friction_N"]
    assert station.leg_length_min_m == result["design"]["leg_length_closed_m"]["value"]
    # per leg, the preload s_j g_i/|g|: its norm is the bin's s_j
    lc = station.leg_preloads_m(study, 5.0)
    assert np.linalg.norm(lc) == pytest.approx(sched[8]["preload_m"], rel=1e-12)


def test_pareto_point_is_its_stored_design():
    """``point: K`` takes the K-th point of a Pareto front: the station's design values are
    that point's stored design (its sealed point file)."""
    front = json.loads((PARETO / "result.json").read_text())["front"]
    study = resolved_study(_study(station="{from_design: pareto_aep_cost, point: 3}"),
                           ROOT / "results")
    values = study.station.design.model_dump()
    for path in sorted((PARETO / "points").glob("pareto-n2-*.json")):
        point = json.loads(path.read_text())["point"]
        if point["epsilon"] == front[3]["epsilon"]:
            break
    for name, value in point["design"].items():
        assert values[name] == pytest.approx(value, rel=1e-15), name
    assert "point 3" in study.station.source


def _copy(tmp_path: Path, src: Path = SHIPPED) -> Path:
    out = tmp_path / "designs" / src.name
    shutil.copytree(src, out, ignore=shutil.ignore_patterns("*.png", "*.html"))
    return out


def _run_cli(tmp_path: Path, station: str, capsys) -> tuple[int, str]:
    study = tmp_path / "designs" / "s.yaml"
    study.parent.mkdir(exist_ok=True)
    study.write_text(f"name: s\nkind: simulate\nstation: {station}\n{SHORT}")
    code = main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"])
    return code, capsys.readouterr().err


def test_unchecked_results_are_refused_with_exit_2(tmp_path, capsys):
    """A folder that fails the certificate's reading (no sailopt marker, a non-finite number, a
    Pareto point whose SHA-256 does not match) or a point that is not on the front: exit 2, one
    line naming station.from_design and the problem, no traceback."""
    d = _copy(tmp_path)
    (d / ".sailopt-result").unlink()
    code, err = _run_cli(tmp_path, "{from_design: seed_1kw_design}", capsys)
    assert code == 2 and "station.from_design" in err and "marker" in err
    assert "Traceback" not in err
    shutil.rmtree(d)
    d = _copy(tmp_path)
    text = (d / "result.json").read_text()
    (d / "result.json").write_text(text.replace('"moving_mass_kg": 4', '"moving_mass_kg": NaN, '
                                                '"x": 4', 1))
    code, err = _run_cli(tmp_path, "{from_design: seed_1kw_design}", capsys)
    assert code == 2 and "not a finite number" in err
    p = _copy(tmp_path, PARETO)
    first = sorted((p / "points").glob("pareto-n2-*.json"))[0]
    data = json.loads(first.read_text())
    data["point"]["aep_J"] *= 1.5
    first.write_text(json.dumps(data))
    code, err = _run_cli(tmp_path, "{from_design: pareto_aep_cost, point: 0}", capsys)
    assert code == 2 and "SHA-256" in err
    code, err = _run_cli(tmp_path, "{from_design: pareto_aep_cost, point: 99}", capsys)
    assert code == 2 and "not on the front" in err
    code, err = _run_cli(tmp_path, "{from_design: no_such_result}", capsys)
    assert code == 2 and "station.from_design" in err


@pytest.mark.parametrize("extra, message", [
    ("platform: {a_m: 1.0}\n", "station replaces platform"),
    ("legs: {preload_m: 0.1}\n", "station replaces legs"),
    ("control: {windage_law: constant}\n", "control.windage_law"),
])
def test_sections_the_station_replaces_are_refused(extra, message):
    with pytest.raises(StudyInputError, match=message):
        _study(extra=extra)


@pytest.mark.parametrize("station, message", [
    ("{from_design: x, windage_rate_max_per_s: 1.0}", "leave out windage_rate_max_per_s"),
    ("{point: 2}", "point is a Pareto point of from_design"),
    ("{design: {outer_diameter_m: 8.0}}", "station.design"),
    ("{}", "give from_design or the station's design"),
])
def test_station_fields_are_validated_by_name(station, message):
    with pytest.raises(StudyInputError, match=message):
        _study(station=station)


def test_control_schedule_of_a_design_station_is_the_design_s():
    with pytest.raises(StudyInputError, match="controller.rated_speed_m_s"):
        _study("control", extra="controller: {rated_speed_m_s: 9.0}\n")


def test_stored_study_re_runs_without_the_design_folder(tmp_path):
    """The result stores the station it read (station.source names it), so the stored study
    re-runs from result.json alone (as ``sailopt check`` does) to the same figures; the
    windage obeys the actuator's rate limit |u̇| ≤ r, and the energy balance
    ∫P_aero = ΔE + ∫(P_PTO + P_friction) − ∫P_preload closes."""
    out = run_simulate(_study(), base_dir=ROOT / "results")
    stored = json.loads(json.dumps(out.bundle.result["study"]))
    assert stored["station"]["from_design"] is None
    assert stored["station"]["source"].startswith("seed_1kw_design (design; result.json SHA-256")
    again = run_simulate(parse_study_dict(stored, "result.json study"), base_dir=tmp_path)
    assert again.bundle.result["kpis"] == out.bundle.result["kpis"]
    header, rows = out.bundle.tables["timeseries"][:2]
    table = np.asarray(rows)
    u = table[:, header.index("windage")]
    t = table[:, header.index("time_s")]
    rate = out.bundle.result["design"]["windage_rate_max"]["value"]
    assert rate == 0.5
    assert np.max(np.abs(np.diff(u) / np.diff(t))) <= rate * (1 + 1e-9)
    assert np.ptp(u) > 0.1  # the sail opened and vented within the run
    (bal,) = [c for c in out.bundle.result["constraints"]
              if c["name"].startswith("energy balance")]
    assert bal["satisfied"] and bal["value"] < 1e-6


def test_cli_run_and_check_of_a_station_study(tmp_path):
    """``sailopt run`` on a study with station.from_design writes a result that ``sailopt
    check`` certifies (it re-runs the stored station, not the design folder)."""
    d = _copy(tmp_path)
    study = d.parent / "s.yaml"
    study.write_text(f"name: s\nkind: simulate\nstation: {{from_design: {d.name}}}\n{SHORT}")
    out = tmp_path / "out"
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 0
    shutil.rmtree(d)  # the check needs only the result
    assert main(["check", str(out)]) == 0


def test_validate_reads_the_design_result(tmp_path, capsys):
    """``sailopt validate`` reads the station's result folder as ``run`` would: a folder
    without sailopt's marker is exit 2 before anything runs."""
    d = _copy(tmp_path)
    study = d.parent / "s.yaml"
    study.write_text(f"name: s\nkind: simulate\nstation: {{from_design: {d.name}}}\n{SHORT}")
    assert main(["validate", str(study)]) == 0
    (d / ".sailopt-result").unlink()
    assert main(["validate", str(study)]) == 2
    assert "station.from_design" in capsys.readouterr().err


@pytest.fixture(scope="module")
def periodic_design(tmp_path_factory) -> Path:
    """A small periodic design result written by the current code (seconds, where the shipped
    periodic study takes minutes)."""
    from tests.periodic_small import small_periodic_result

    return small_periodic_result(tmp_path_factory.mktemp("periodic"), "periodic_small_station")


def test_periodic_design_carries_its_windage_law(periodic_design):
    """A periodic design's station carries each bin's windage-law ceiling u_j as result.json
    stores it, and the law's phase frequency is the rest tilt mode's, as in the NLP; the
    windage the law commanded on each stored orbit never exceeds u_j."""
    d = periodic_design
    result = json.loads((d / "result.json").read_text())
    text = (f"name: s\nkind: simulate\nstation: {{from_design: {d.name}}}\n"
            f"wind: {{kind: steady, mean_m_s: 5.0, direction_deg: 30.0}}\n{SHORT}")
    study = resolved_study(parse_study_text(text, base_dir=d.parent), d.parent)
    sch = study.station.schedule
    assert sch.windage_max == [b["windage_max"] for b in result["design"]["schedule"]]
    assert sch.windage_max == [o["windage_max"] for o in result["orbits"]]
    assert all(max(o["windage"]) <= o["windage_max"] + 1e-12 for o in result["orbits"])
    mode = Design.from_values(result["design"], constants=model_constants(
        parse_study_dict(result["study"]))).tilt_terms([0.0]).mode
    assert sch.swing_frequency_rad_s == pytest.approx(math.sqrt(mode.eigenvalue_rad2_s2),
                                                      rel=1e-12)
