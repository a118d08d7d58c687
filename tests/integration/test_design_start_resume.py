"""A design study's starts stored as Dask points are re-checked on ``--resume``: their SHA-256 is
a checksum, not a signature, so a start edited and re-sealed with a fresh hash must not be
reused: the model evaluated at its stored x decides (issue 16, "a tampered point is recomputed,
never trusted")."""

import json

import yaml

from sailopt.cli import main
from sailopt.studies.points import read_sealed, sealed_text
from tests.integration.test_design import _study


def test_a_resealed_start_is_computed_again(tmp_path, capsys):
    """A stored start whose objective and AEP were raised ×1.5 and re-sealed: ``--resume`` says
    so in one line naming it, solves it again, and the result equals the untampered run's; a
    second ``--resume`` reuses both genuine starts silently."""
    path = tmp_path / "multi.yaml"
    path.write_text(yaml.safe_dump(_study(n_starts=2, n_sails=[1])))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    before = json.loads((out / "result.json").read_text())
    files = sorted((out / "points").glob("design-start-*.json"))
    assert len(files) == 2
    record = read_sealed(files[1])
    res = record["result"]
    res["objective_value"] *= 1.5
    res["outputs"]["aep_J"] = res["outputs"]["aep_J"] * 1.5
    files[1].write_text(sealed_text(record))
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out), "--quiet", "--workers", "1",
                 "--resume"]) == 0
    err = capsys.readouterr().err
    assert err.count("does not match the model at its design: computed again") == 1
    after = json.loads((out / "result.json").read_text())
    assert main(["run", str(path), "--out", str(out), "--quiet", "--workers", "1",
                 "--resume"]) == 0
    assert "computed again" not in capsys.readouterr().err  # genuine starts are reused
    for r in (before, after):
        r.pop("run")
    assert after == before
