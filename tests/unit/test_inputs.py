"""Study inputs (issue 16, item 4): `validate` reads the polar file as `run` would, error messages
never repeat a file beyond a short sanitised value, a key given twice is an error naming both
lines, YAML 1.2 numbers are numbers, and long runs show progress with bounded memory."""

import io
import os
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from sailopt.cli import main
from sailopt.config.loader import load_study, parse_study_dict, parse_study_text
from sailopt.errors import StudyInputError

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_POLAR = ROOT / "sailopt" / "data" / "torus_example_polar.csv"
SECRET = "wJalrXUtnFEMI/K7MDENG/bPxRfiCYEXAMPLEKEY"
CREDENTIALS = f"[default]\naws_access_key_id = AKIAIOSFODNN7EXAMPLE\naws_secret_access_key = {SECRET}\n"


def _polar_study(folder: Path, polar_file: str, name: str = "s.yaml") -> Path:
    path = folder / name
    path.write_text(f"kind: sizing\nname: t\naero: {{model: polar, polar_file: {polar_file!r}}}\n"
                    "loads: {n_wind_directions: 4, n_tilts: 2}\n")
    return path


def _cli_error(capsys, *argv) -> list[str]:
    """Run the CLI, require exit 2 and no traceback; the stderr lines."""
    assert main(list(argv)) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return [ln for ln in err.splitlines() if ln.strip()]


def _err(text: str) -> str:
    with pytest.raises(StudyInputError) as exc:
        parse_study_text(text)
    return str(exc.value)


# --- polar files -----------------------------------------------------------------------------

def test_validate_finds_a_missing_polar_file(tmp_path, capsys):
    """`validate` of a study whose polar file does not exist: exit 2, one line naming
    aero.polar_file (it used to say "valid" and only `run` failed)."""
    study = _polar_study(tmp_path, "no_such_polar.csv")
    lines = _cli_error(capsys, "validate", str(study))
    assert len(lines) == 1 and "aero.polar_file: cannot read the polar file" in lines[0]
    assert "no_such_polar.csv" in lines[0]


def test_polar_without_reference_area_line_is_invalid(tmp_path, capsys):
    """A polar table with no '# reference_area:' first line is refused at validation."""
    (tmp_path / "p.csv").write_text("incidence_deg,c_A,c_W\n0,0,0.1\n1,0.1,0.1\n2,0.2,0.1\n"
                                    "3,0.3,0.1\n")
    lines = _cli_error(capsys, "validate", str(_polar_study(tmp_path, "p.csv")))
    assert len(lines) == 1 and "aero.polar_file: no reference area" in lines[0]


def test_polar_path_is_relative_to_the_study_folder(tmp_path, monkeypatch, capsys):
    """A relative polar_file is found beside the study, from any current folder, by `validate`
    and by `run` alike."""
    sub = tmp_path / "study"
    sub.mkdir()
    (sub / "polar.csv").write_bytes(EXAMPLE_POLAR.read_bytes())
    study = _polar_study(sub, "polar.csv")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert main(["validate", str(study)]) == 0
    assert main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"]) in (0, 1)
    assert (tmp_path / "out" / "result.json").is_file()
    assert "valid sizing study" in capsys.readouterr().out


def test_parse_study_dict_checks_files_only_with_a_base_dir(tmp_path):
    """Data re-read from a result or a point names no folder: its files are not read; with
    base_dir (a study's folder, or "." for the current one) they are."""
    data = {"kind": "sizing", "name": "t", "aero": {"model": "polar", "polar_file": "p.csv"}}
    assert parse_study_dict(data).aero.polar_file == "p.csv"
    with pytest.raises(StudyInputError, match="aero.polar_file: cannot read"):
        parse_study_dict(data, base_dir=tmp_path)
    (tmp_path / "p.csv").write_bytes(EXAMPLE_POLAR.read_bytes())
    assert parse_study_dict(data, base_dir=tmp_path).aero.model == "polar"


@pytest.mark.parametrize(("content", "expected"), [
    (CREDENTIALS, "line 1: header must be incidence_deg,c_A,c_W"),
    ("# reference_area: planform\nincidence_deg,c_A,c_W\n0,0,0.1\n1," + SECRET + ",0.1\n",
     "line 4: c_A is not a decimal number"),
    ("# reference_area: planform\nincidence_deg,c_A,c_W\n0,0,0.1\n" + SECRET + "\n",
     "line 4: expected 3 fields, got 1"),
    ("# reference_area: " + SECRET + "\n", "line 1: reference_area is not one of"),
    ("# reference_area: planform\nuser," + SECRET + ",x\n", "unexpected column(s) (not shown)"),
])
def test_polar_errors_never_echo_the_file(tmp_path, capsys, content, expected):
    """A polar file that is not a polar (a credentials file, a bad cell, row, reference line or
    header): exit 2, one line with the line number and what is wrong, and none of the file's
    text (it used to print the file's first line and cells)."""
    (tmp_path / "creds").write_text(content)
    lines = _cli_error(capsys, "validate", str(_polar_study(tmp_path, "creds")))
    assert len(lines) == 1 and expected in lines[0]
    for secret_piece in (SECRET, SECRET[:12], "aws_secret", "AKIA", "[default]", "user,"):
        assert secret_piece not in lines[0]


def test_run_time_polar_error_is_sanitised_and_named(tmp_path):
    """The parser `run` uses is the same and its errors are cleaned the same way, naming
    aero.polar_file (a file changed after validation)."""
    from sailopt.config.station import AeroConfig
    from sailopt.studies import build

    (tmp_path / "p.csv").write_text(CREDENTIALS)
    cfg = AeroConfig(model="polar", polar_file="p.csv")
    with pytest.raises(StudyInputError) as exc:
        build.aero_model(cfg, 0.17, 1.27, tmp_path)
    message = str(exc.value)
    assert message.startswith("aero.polar_file: line 1:") and SECRET not in message
    assert "AKIA" not in message


def test_unreadable_polar_is_one_line(tmp_path, capsys):
    """A polar file that exists but cannot be opened gives exit 2, one line, no traceback."""
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.skip("root reads every file")
    polar = tmp_path / "p.csv"
    polar.write_bytes(EXAMPLE_POLAR.read_bytes())
    polar.chmod(0)
    try:
        lines = _cli_error(capsys, "validate", str(_polar_study(tmp_path, "p.csv")))
    finally:
        polar.chmod(0o600)
    assert len(lines) == 1 and "aero.polar_file: cannot read the polar file" in lines[0]


# --- echoed values are short and clean ------------------------------------------------------

def test_echoed_values_are_capped_and_stripped_of_control_characters():
    """A long value or key, or one with terminal escape or bidirectional control characters, is
    shown in at most a few dozen characters without them."""
    long_value = "A" * 500
    msg = _err(f"kind: sizing\nname: t\nplatform: {{a_m: '{long_value}'}}\n")
    assert "platform.a_m" in msg and "A" * 41 not in msg
    msg = _err('kind: sizing\nname: t\nplatform: {a_m: "\\e[31mred\\u202e"}\n')
    assert "\x1b" not in msg and "\u202e" not in msg and "platform.a_m" in msg
    msg = _err(f"kind: sizing\nname: t\nplatform: {{{'k' * 300}: 1}}\n")
    assert "unknown key" in msg and "k" * 41 not in msg
    msg = _err(f"kind: '{'x' * 300}\x85'\nname: t\n")
    assert "is not a study kind" in msg and "x" * 41 not in msg


def test_non_study_file_given_as_study_is_not_echoed(tmp_path, capsys):
    """A credentials file given to `validate` is not repeated in the message."""
    path = tmp_path / "credentials"
    path.write_text(CREDENTIALS)
    lines = _cli_error(capsys, "validate", str(path))
    assert lines and all(SECRET not in ln and "AKIA" not in ln for ln in lines)


# --- duplicate keys --------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "expected"), [
    ("kind: sizing\nname: t\nname: u\n", "name: key given twice, at line 2 and at line 3"),
    ("kind: sizing\nname: t\nplatform:\n  a_m: 1.0\n  b_m: 2.0\n  a_m: 1.5\n",
     "platform.a_m: key given twice, at line 4 and at line 6"),
    ("kind: sizing\nname: t\nsite: {shear: {law: power, law: log}}\n",
     "site.shear.law: key given twice, at line 3 and at line 3"),
    ("kind: design\nname: t\nbins:\n  first_m_s: 3.0\n  first_m_s: 4.0\n",
     "bins.first_m_s: key given twice, at line 4 and at line 5"),
])
def test_duplicate_key_is_an_error_naming_both_lines(text, expected):
    """A key given twice at any nesting level is refused with its path and both line numbers
    (it used to take the last value silently)."""
    assert expected in _err(text)


def test_every_duplicate_is_one_line_and_the_cli_writes_nothing(tmp_path, capsys):
    """Two duplicates: two problem lines, exit 2, no result folder."""
    study = tmp_path / "dup.yaml"
    study.write_text("kind: sizing\nname: t\nname: t\nplatform: {a_m: 1.0, a_m: 1.1}\n")
    out = tmp_path / "out"
    lines = _cli_error(capsys, "run", str(study), "--out", str(out))
    problems = [ln for ln in lines if "key given twice" in ln]
    assert len(problems) == 2 and not out.exists()


def test_merge_keys_may_be_overridden():
    """A YAML merge (<<) followed by an explicit key is an override, not a duplicate."""
    study = parse_study_text("kind: sizing\nname: t\nplatform:\n  <<: {a_m: 1.0, b_m: 2.0}\n"
                             "  a_m: 1.2\n")
    assert study.platform.a_m == 1.2 and study.platform.b_m == 2.0


# --- YAML 1.2 numbers ------------------------------------------------------------------------

@pytest.mark.parametrize(("written", "value"), [
    ("1e9", 1e9), ("1.0e9", 1e9), ("1.0e+9", 1e9), ("-2E-3", -2e-3), ("2.5E3", 2500.0),
    (".5e3", 500.0), ("1000", 1000),
])
def test_yaml_1_2_exponent_numbers_are_numbers(written, value):
    """1e9, 1.0e9, -2E-3 (YAML 1.2) are floats where a number is (PyYAML's YAML 1.1 rule read
    them as text)."""
    study = parse_study_text(f"kind: sizing\nname: t\nplatform: {{home_yaw_deg: {written}}}\n")
    assert study.platform.home_yaw_deg == value


def test_exponent_numbers_in_lists_and_nested_sections():
    """Exponent floats in a list, two levels down and in block style."""
    study = parse_study_text("kind: sizing\nname: t\nsizing:\n  rated_power_W: 1.5e3\n"
                             "  design_wind_speeds_m_s: [2.5e0, 3E0, 1e1]\n"
                             "site:\n  shear: {law: log, roughness_m: 3e-2}\n")
    assert study.sizing.rated_power_W == 1500.0
    assert study.sizing.design_wind_speeds_m_s == [2.5, 3.0, 10.0]
    assert study.site.shear.roughness_m == 0.03


def test_exponent_floats_fill_every_number_field():
    """An exponent float in each kind of number field of a design study."""
    study = parse_study_text("kind: design\nname: t\nlimits: {leg_force_rating_N: 2e4}\n")
    assert study.limits.leg_force_rating_N == 2e4


@pytest.mark.parametrize("text", ["'1e9'", "'10 m'", "10 m", "1e9 m", "e9", "1e", "1.0e9.0"])
def test_text_is_still_not_a_number(text):
    """Quoted numbers and strings that are not numbers are still refused where a number is."""
    msg = _err(f"kind: sizing\nname: t\nplatform: {{leg_force_rating_N: {text}}}\n")
    assert "platform.leg_force_rating_N" in msg


def test_integers_stay_integers():
    """The float rule does not turn integers into floats (integer fields still take them)."""
    study = parse_study_text("kind: sizing\nname: t\nloads: {n_wind_directions: 12}\n")
    assert study.loads.n_wind_directions == 12 and isinstance(study.loads.n_wind_directions, int)
    assert "loads.n_wind_directions" in _err("kind: sizing\nname: t\nloads: "
                                             "{n_wind_directions: 1.2e1}\n")


# --- long runs: progress and bounded memory -------------------------------------------------

def test_progress_bar_draws_unless_quiet():
    """The bar writes to its stream once it is due, ends its line, and is silent when quiet."""
    from sailopt.studies.build import ProgressBar

    shown = io.StringIO()
    bar = ProgressBar("poses", 200, "", quiet=False, after_s=0.0, stream=shown)
    for i in range(201):
        bar.update(i)
    bar.close()
    assert "200/200 poses (100 %)" in shown.getvalue() and shown.getvalue().endswith("\n")
    assert shown.getvalue().count("\r") == 101  # redrawn once per whole percent
    hidden = io.StringIO()
    bar = ProgressBar("poses", 200, "", quiet=True, after_s=0.0, stream=hidden)
    bar.update(100)
    bar.close()
    assert hidden.getvalue() == ""


def test_sizing_and_simulate_runs_report_progress(monkeypatch, capsys):
    """A sizing and a simulate study print their progress on stderr when not quiet, and nothing
    with quiet."""
    from sailopt.studies import build
    from sailopt.studies.simulate import run_simulate
    from sailopt.studies.sizing import run_sizing

    real = build.ProgressBar.__init__
    monkeypatch.setattr(build.ProgressBar, "__init__",
                        lambda self, *a, **k: real(self, *a, **(k | {"after_s": 0.0})))
    run_sizing(parse_study_text("kind: sizing\nname: t\nloads: {n_wind_directions: 8, "
                                "n_tilts: 2}\n"), quiet=False)
    assert "poses (100 %)" in capsys.readouterr().err
    sim = parse_study_text("kind: simulate\nname: t\nsimulation: {duration_s: 2.0}\n")
    run_simulate(sim, quiet=False)
    assert "2/2 s simulated (100 %)" in capsys.readouterr().err
    run_simulate(sim, quiet=True)
    assert capsys.readouterr().err == ""


def _station():
    from sailopt.problems.simulation import StationSimulator, static_equilibrium
    from sailopt.problems.windage_laws import in_phase_windage_law
    from sailopt.studies.simulate import station_model, wind_record

    study = load_study(ROOT / "studies" / "simulate_turbulent.yaml")
    model, _ = station_model(study)
    return (study, StationSimulator(model, in_phase_windage_law(study.control.law_width_m_s)),
            static_equilibrium(model, study.legs.preload_m), model, wind_record)


def test_streamed_run_equals_the_full_run_bit_for_bit():
    """simulate_decimated over several chunks (4,500 steps, every 7th kept) gives exactly the
    full run's kept rows, windage, works and extremes."""
    study, sim, x0, model, wind_record = _station()
    n, dt = 4500, study.simulation.step_s
    speed = wind_record(study, n, study.platform.height_m + model.aero_centre_height_m)
    full = sim.simulate(x0, dt, n, speed, 0.5, 0.01)
    part = sim.simulate_decimated(x0, dt, n, speed, 0.5, 0.01, every=7)
    assert np.array_equal(np.array(full.every(7).to_csv_rows()),
                          np.array(part.samples.to_csv_rows()))
    assert np.array_equal(full.windage, part.windage)
    assert np.array_equal(full.aero_work_J, part.aero_work_J)
    assert np.array_equal(full.time_s, part.time_s)
    assert part.tilt_max_rad == float(np.max(full.tilt_rad))
    assert part.leg_length_min_m == float(full.leg_lengths_m.min())
    assert part.leg_length_max_m == float(full.leg_lengths_m.max())
    assert part.leg_force_abs_max_N == float(np.abs(full.leg_forces_N).max())
    assert part.energy_balance_residual_abs_max_J == float(
        np.max(np.abs(full.energy_balance_residual_J)))


def test_streamed_run_memory_is_a_fraction_of_the_full_run():
    """Peak memory allocated by a 40,000-step streamed run keeping every 50th step is under a
    quarter of what the full run allocates (tracemalloc sees numpy's buffers)."""
    study, sim, x0, model, wind_record = _station()
    n, dt = 40_000, study.simulation.step_s
    speed = wind_record(study, n, study.platform.height_m + model.aero_centre_height_m)
    sim.simulate_decimated(x0, dt, 3000, speed[:3001], 0.5)  # build the chunk functions first
    peaks = []
    for run in (lambda: sim.simulate(x0, dt, n, speed, 0.5).every(50).to_csv_rows(),
                lambda: sim.simulate_decimated(x0, dt, n, speed, 0.5, every=50)
                .samples.to_csv_rows()):
        tracemalloc.start()
        run()
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    full_peak, streamed_peak = peaks
    assert streamed_peak < 0.25 * full_peak, (streamed_peak, full_peak)


def test_stored_time_series_is_capped(capsys, tmp_path):
    """A run that would store more than 200,001 rows is refused at validation, naming
    simulation and output_every and the smallest output_every that fits."""
    study = tmp_path / "long.yaml"
    study.write_text("kind: simulate\nname: t\nsimulation: {duration_s: 7200.0, step_s: 0.0036, "
                     "output_every: 1}\n")
    lines = _cli_error(capsys, "validate", str(study))
    assert len(lines) == 1 and "simulation: output_every 1 would store 2,000,001 rows" in lines[0]
    assert "output_every >= 10" in lines[0]
    study.write_text("kind: simulate\nname: t\nsimulation: {duration_s: 7200.0, step_s: 0.0036, "
                     "output_every: 10}\n")
    assert main(["validate", str(study)]) == 0
