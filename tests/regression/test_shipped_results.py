"""The committed results in results/ are still what the code produces (within a stated tolerance)
and still feasible: a reader opening them reads the current model, not a stale one."""

import json
import math
from pathlib import Path

import pytest

from sailopt.config.loader import load_study
from sailopt.studies.registry import runner_for
from sailopt.studies.results import to_json_text

ROOT = Path(__file__).resolve().parents[2]
REL_TOL = 1e-6  # numbers may differ in the last bits between machines/BLAS builds
ABS_TOL = 1e-9
"""Absolute slack (SI units of each figure) of every shipped study. No study needs more: the
periodic study's resting 1 m/s orbit, whose period, windage and preload were flat directions
(they moved by 2 % between runs), is set to a canonical rest after the solve
(:func:`sailopt.problems.design.solution.settle_resting_orbits`), the cylinder lengths likewise
(:func:`~sailopt.problems.design.solution.settle_cylinder_lengths`)."""
MACHINE_DEPENDENT = {"iterations", "total_iterations", "stages", "starts", "wall_time_s"}
"""Records of the search, not figures of the answer: IPOPT's iteration counts and the ends of
the starts that are not kept depend on rounding (another CPU's libm took a quasi-static stage
61 instead of 67 iterations and one periodic start to 79.4 instead of 88.2 kWh, with the kept
design the same)."""


def _close(a, b, where="", abs_tol=1e-9):
    if isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys differ"
        for k in a:
            if k not in MACHINE_DEPENDENT:
                _close(a[k], b[k], f"{where}.{k}", abs_tol)
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{where}[{i}]", abs_tol)
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=REL_TOL, abs_tol=abs_tol), f"{where}: {a} != {b}"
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
    # the 3-D verification block is recorded by `sailopt run` after the study's runner; the
    # certificate (`sailopt check`, which CI runs on every committed result) re-runs it and
    # compares it, so it is not re-run here a second time
    if study.kind in ("design", "pareto"):
        assert committed["verification"]["holds"], f"{study.name} does not hold in 3-D"
        committed.pop("verification")
    fresh.pop("versions", None)
    _close(fresh, committed, study.name, ABS_TOL)
