"""Legs are numbered as the seeds number them, 3–8, in every CSV (issue 17): sizing poses,
design poses, simulate and control time series; a freshly run simulate study still passes
``sailopt check`` (the certificate compares the CSVs cell by cell, header included). The
design study's progress (issue 17, item 5) is checked on the same small design run."""

import csv
import re
from pathlib import Path

import yaml

from sailopt.api import run
from sailopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
SEEDS = [str(n) for n in range(3, 9)]


def _header(path: Path) -> list[str]:
    with path.open(encoding="utf-8") as fh:
        return next(csv.reader(fh))


def _legs(header: list[str], pattern: str) -> list[str]:
    return [m[1] for c in header if (m := re.fullmatch(pattern, c))]


def test_sizing_poses_number_legs_3_to_8():
    header = _header(ROOT / "results" / "seed_1kw_sizing" / "poses.csv")
    assert _legs(header, r"L(\w+)_m") == SEEDS and _legs(header, r"f(\w+)_N") == SEEDS


def test_simulate_timeseries_numbers_legs_3_to_8_and_passes_check(tmp_path):
    study = yaml.safe_load((ROOT / "studies" / "simulate_steady.yaml").read_text())
    study["name"] = "simulate_legs"
    study["simulation"]["duration_s"] = 4.0
    path = tmp_path / "simulate_legs.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    header = _header(out / "timeseries.csv")
    for name, unit in (("preloads", "_m"), ("leg_lengths", "_m"), ("leg_rates", "_m_s"),
                       ("leg_forces", "_N")):
        assert _legs(header, name + r"_(\d+)" + unit) == SEEDS, name
    assert main(["check", str(out)]) == 0


def test_design_poses_number_legs_3_to_8_and_the_stages_show_progress(tmp_path, capsys):
    study = {"name": "tiny_legs", "kind": "design", "n_wind_directions": 3, "n_sails": [1],
             "n_starts": 2, "bins": {"first_m_s": 2.0, "last_m_s": 8.0, "width_m_s": 2.0},
             "verification": "none"}
    result = run(study, out=tmp_path / "out", quiet=False)
    assert result.ok
    assert _legs(_header(tmp_path / "out" / "legs_at_poses.csv"), r"L(\w+)_m") == SEEDS
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("  design: 1 sail(s)")]
    # each start: a line as it begins, its stages live, then its result on a line of its own
    begun = [ln for ln in lines if ln.endswith(" …")]
    ended = [ln for ln in lines if "iterations (" in ln]
    assert [ln.removesuffix(" …") for ln in begun] == [
        ln.split(": Solve_Succeeded")[0] for ln in ended] == [
        "  design: 1 sail(s), quasi_static model, start 1 of 2",
        "  design: 1 sail(s), quasi_static model, start 2 of 2"]
    assert "      cold start: " in err
    # quiet: nothing on stderr
    run(study, out=tmp_path / "quiet", quiet=True)
    assert "design:" not in capsys.readouterr().err
