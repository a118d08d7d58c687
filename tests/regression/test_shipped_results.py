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


IPOPT_SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}
"""IPOPT's two converged ends: which of them a solve reports is a record of its last
iterations (a polish reached 1e-11 on one CPU and stopped at the acceptable level on another,
the design the same), so the test compares that it converged, not the word."""


def _converged(status):
    return "converged" if status in IPOPT_SUCCESS else status


def _scale_of(values) -> float:
    """The largest magnitude among the numbers of a list (0 when it has none)."""
    nums = [abs(v) for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    return max(nums, default=0.0)


def _close(a, b, where="", abs_tol=ABS_TOL):
    """a equals b: strings, ints and keys exactly, floats to REL_TOL of their own magnitude or
    of the magnitude of what they belong to. A float in a list of numbers (an orbit's tilt at
    its nodes, the power per bin) is compared to REL_TOL of the list's largest entry, an entry
    of a list of records (the schedule per bin) to REL_TOL of that field's largest value over
    the records, and a constraint row's value or margin to REL_TOL of max(1, |bounds|) in its
    unit: a figure near zero (an orbit's node at its turning point, a collocation residual, a
    margin of 2e-4 /s to a 0.5 /s rate limit) is as well determined as its vector's scale, not
    to its own last digits (measured: another derivative code moved such a margin by 1.4e-7
    /s and a 3 m/s node's tilt by 7e-9 rad, with the design the same to 2.4e-6)."""
    if isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys differ"
        row_tol = abs_tol
        if "unit" in b and ("lower" in b or "upper" in b):  # a constraint row
            row_tol = max(abs_tol, REL_TOL * max(1.0, _scale_of([b.get("lower"),
                                                                b.get("upper")])))
        for k in a:
            if k not in MACHINE_DEPENDENT:
                _close(a[k], b[k], f"{where}.{k}", row_tol)
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: lengths differ"
        if all(isinstance(r, dict) for r in b) and b:
            keys = set().union(*b)
            field_tol = {k: max(abs_tol, REL_TOL * _scale_of([r.get(k) for r in b]))
                         for k in keys}
            for i, (x, y) in enumerate(zip(a, b, strict=True)):
                assert set(x) == set(y), f"{where}[{i}]: keys differ"
                row_tol = abs_tol
                if "unit" in y and ("lower" in y or "upper" in y):
                    row_tol = max(abs_tol, REL_TOL * max(1.0, _scale_of([y.get("lower"),
                                                                        y.get("upper")])))
                for k in x:
                    if k not in MACHINE_DEPENDENT:
                        _close(x[k], y[k], f"{where}[{i}].{k}", max(row_tol, field_tol[k]))
            return
        list_tol = max(abs_tol, REL_TOL * _scale_of(b))
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{where}[{i}]", list_tol)
    elif where.endswith(("solver.status", "return_status")):
        assert _converged(a) == _converged(b), f"{where}: {a!r} != {b!r}"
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
    bundle = runner_for(study.kind)(study, base_dir=study_path.parent, quiet=True).bundle
    if "starts" in bundle.log:
        # issue 18's target, on the shipped starts: no start of a shipped design study fails
        # (the periodic study's third start did, before its design-free stage's trust box)
        header, rows = bundle.log["starts"]
        failed = [r for r in rows if r[header.index("objective")] is None]
        assert not failed, f"{study.name}: failed starts {failed}"
    fresh = json.loads(to_json_text(bundle.result))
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
