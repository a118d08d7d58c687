"""control_log.csv numbers the preload commands by the platform's legs, the seeds' 3–8, as every
other per-leg CSV does (issue 17), and a freshly run small control study passes ``sailopt
check`` with that header (the certificate re-runs it and compares the CSVs cell by cell)."""

import csv
import re
from pathlib import Path

import yaml

from sailopt.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_control_log_numbers_preload_commands_3_to_8_and_passes_check(tmp_path):
    study = yaml.safe_load((ROOT / "studies" / "control_turbulent.yaml").read_text())
    study["name"] = "control_legs"
    study["simulation"]["duration_s"] = 2.0
    study["sweep"] = {"wind_speeds_m_s": [], "duration_s": 2.0}
    path = tmp_path / "control_legs.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    with (out / "control_log.csv").open(encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    legs = [m[1] for c in header if (m := re.fullmatch(r"preload_cmd_(\w+)_m", c))]
    assert legs == [str(n) for n in range(3, 9)]
    assert main(["check", str(out)]) == 0
