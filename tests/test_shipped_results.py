"""The committed results in results/ are still what the code produces (within a stated tolerance)
and still feasible: a reader opening them reads the current model, not a stale one."""

import json
import math
from pathlib import Path

import pytest

from sailopt.config.loader import load_study
from sailopt.studies.registry import runner_for
from sailopt.studies.results import to_json_text

ROOT = Path(__file__).resolve().parents[1]
REL_TOL = 1e-6  # numbers may differ in the last bits between machines/BLAS builds


def _close(a, b, where=""):
    if isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys differ"
        for k in a:
            _close(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=REL_TOL, abs_tol=1e-9), f"{where}: {a} != {b}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


@pytest.mark.parametrize("study_path", sorted((ROOT / "studies").glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_committed_result_is_reproduced_and_feasible(study_path):
    study = load_study(study_path)
    committed_path = ROOT / "results" / study.name / "result.json"
    assert committed_path.is_file(), f"no committed result for {study.name}"
    committed = json.loads(committed_path.read_text())
    assert committed["status"] in ("feasible", "reproduced")
    assert all(c["satisfied"] for c in committed["constraints"])
    fresh = runner_for(study.kind)(study, base_dir=study_path.parent, quiet=True).bundle.result
    fresh = json.loads(to_json_text(fresh))
    committed.pop("run", None)
    committed.pop("versions", None)
    fresh.pop("versions", None)
    _close(fresh, committed, study.name)
