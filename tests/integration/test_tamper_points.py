"""Property-based tampering of a Pareto result's stored points (issue 16, items 2 and 5), on a
small front written by the current code (tests/pareto_small.py; ``verification: none``, so no
3-D run: each tamper below fails before it).

What each property proves:
- any single numeric edit of a point file (any leaf: the point's figures, its x and
  multipliers, its iteration count, its key's study) breaks its SHA-256, so ``sailopt check``
  exits 1 naming the file and ``--resume`` stops trusting the chain at that point (the reader
  both use returns nothing for it); end to end, a drawn edit fails ``check`` and a resume
  recomputes the point and its successors, giving the untampered front;
- the hash is not a secret: a point re-sealed after the edit passes it, and must then fail the
  re-evaluation. Every figure (AEP, cost, peak force, design values, per-bin power, planform
  area), every component of x, and ε fail it. The multipliers are certified within their own
  tolerance and up to their non-uniqueness (test_tamper.py tests the determined ones); the
  iteration count is a record of the search that no check can recompute (named in README
  "The certificate");
- ``--resume`` does not trust a re-sealed point either: it re-evaluates every stored point as
  ``check`` does and recomputes one that fails, saying so in one line."""

import json
import math
import shutil

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sailopt.cli import main
from sailopt.config.loader import parse_study_dict
from sailopt.studies.points import sealed_text, unsealed
from sailopt.studies.stored_points import PointChecker, sealed_points
from tests.pareto_small import small_pareto_study

N_POINTS = 4
POINT = "pareto-n2-001.json"  # a warm-started point in the middle of the chain


@pytest.fixture(scope="module")
def front(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("front")
    study = small_pareto_study(tmp, n_points=N_POINTS)
    out = tmp / "front"
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 0
    return study, out


@pytest.fixture(scope="module")
def checker(front):
    _, out = front
    result = json.loads((out / "result.json").read_text())
    return PointChecker(parse_study_dict(result["study"], "test"), 2)


def _leaves(obj, path=()):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _leaves(v, (*path, i))
    elif isinstance(obj, int | float) and not isinstance(obj, bool):
        yield path


def _set(obj, path, fn):
    for k in path[:-1]:
        obj = obj[k]
    obj[path[-1]] = fn(obj[path[-1]])


def _tampered(x, factor):
    """x scaled by ``factor``; a value whose scaling would stay within the comparison's absolute
    tolerance (1e-9) is shifted by factor - 1 instead (below the tolerance a tamper cannot be
    told from rounding: that is what the tolerance means)."""
    return x * factor if abs(x * (factor - 1.0)) > 1e-8 else x + (factor - 1.0)


_factor = st.one_of(st.floats(0.5, 1 - 1e-3), st.floats(1 + 1e-3, 2.0))


def _record(out):
    return json.loads((out / "points" / POINT).read_text())


@settings(max_examples=200, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), factor=_factor, nan=st.booleans())
def test_any_single_numeric_edit_of_a_point_file_breaks_its_hash(front, data, factor, nan):
    _, out = front
    rec = _record(out)
    paths = [p for p in _leaves(rec)]
    path = data.draw(st.sampled_from(paths))
    _set(rec, path, lambda x: math.nan if nan else _tampered(x, factor))
    assert unsealed(json.dumps(rec)) is None, path


@settings(max_examples=6, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), factor=_factor)
def test_an_edited_point_file_fails_check_end_to_end(front, tmp_path_factory, data, factor):
    """The whole command: exit 1 with the file named (the front is not rebuilt from a chain
    with a bad point, so no 3-D run is reached)."""
    _, out = front
    d = tmp_path_factory.mktemp("t") / "front"
    shutil.copytree(out, d)
    name = data.draw(st.sampled_from(sorted(p.name for p in (d / "points").glob("pareto-*"))))
    rec = json.loads((d / "points" / name).read_text())
    path = data.draw(st.sampled_from([p for p in _leaves(rec["point"])]))
    _set(rec["point"], path, lambda x: _tampered(x, factor))
    (d / "points" / name).write_text(json.dumps(rec))
    assert main(["check", str(d)]) == 1
    records, checks = sealed_points(d / "points")
    assert name not in records and any(name in c.name and not c.ok for c in checks)


def test_resume_recomputes_an_edited_point_and_its_successors(front, tmp_path, capsys):
    study, out = front
    d = tmp_path / "front"
    shutil.copytree(out, d)
    genuine = json.loads((d / "result.json").read_text())
    rec = json.loads((d / "points" / POINT).read_text())
    rec["point"]["aep_J"] *= 1.5
    rec["point"]["x"][0] *= 1.01
    (d / "points" / POINT).write_text(json.dumps(rec))
    assert main(["run", str(study), "--out", str(d), "--quiet", "--resume"]) == 0
    r = json.loads((d / "result.json").read_text())
    assert r["run"]["pareto_points_reused"] == 1  # trusted up to the edited point only
    genuine.pop("run"), r.pop("run")
    assert r == genuine
    records, checks = sealed_points(d / "points")
    assert len(records) == N_POINTS and all(c.ok for c in checks)


def test_resume_recomputes_a_resealed_edited_point(front, tmp_path, capsys):
    """The hash is a checksum, not a signature: a point whose AEP and cost were edited and then
    re-sealed with a fresh SHA-256 passes it, so ``--resume`` re-evaluates every stored point as
    ``check`` does, says in one line that this one fails, and recomputes it (and the chain
    after it): the result equals the untampered one."""
    study, out = front
    d = tmp_path / "front"
    shutil.copytree(out, d)
    genuine = json.loads((d / "result.json").read_text())
    rec = json.loads((d / "points" / POINT).read_text())
    rec.pop("sha256")
    rec["point"]["aep_J"] *= 1.5
    rec["point"]["cost"] = 1234.0
    (d / "points" / POINT).write_text(sealed_text(rec))
    assert unsealed((d / "points" / POINT).read_text()) is not None  # the hash holds
    capsys.readouterr()
    assert main(["run", str(study), "--out", str(d), "--quiet", "--resume"]) == 0
    err = capsys.readouterr().err
    said = [ln for ln in err.splitlines() if "pareto --resume:" in ln]
    assert len(said) == 1 and f"points/{POINT}: the stored point fails its re-evaluation" \
        in said[0] and "recomputed" in said[0], err
    r = json.loads((d / "result.json").read_text())
    assert r["run"]["pareto_points_reused"] == 1  # the point before it, re-evaluated, reused
    genuine.pop("run"), r.pop("run")
    assert r == genuine
    assert json.loads((d / "points" / POINT).read_text())["point"]["cost"] != 1234.0
    records, checks = sealed_points(d / "points")
    assert len(records) == N_POINTS and all(c.ok for c in checks)


def test_a_distributed_resume_recomputes_a_chain_with_a_resealed_edit(front):
    """With ``--workers``/``--scheduler`` a sail count's chain is one stored point: ``--resume``
    re-evaluates its points too and recomputes the whole chain when one fails (one line)."""
    from sailopt.studies.pareto import _chain_accepted

    _, out = front
    result = json.loads((out / "result.json").read_text())
    study = parse_study_dict(result["study"], "test")
    chain = {"points": [json.loads(p.read_text())["point"]
                        for p in sorted((out / "points").glob("pareto-n2-*.json"))]}
    said: list[str] = []
    accept = _chain_accepted(study, [2], None, said.append)
    assert accept(0, chain) and not said
    chain["points"][1]["cost"] = 1234.0
    assert not accept(0, chain)
    assert len(said) == 1 and "the chain of 2 sails recomputed" in said[0], said


def test_the_genuine_point_passes_the_point_checks(front, checker):
    _, out = front
    _, checks, n_diff = checker.check(1, _record(out)["point"])
    assert n_diff == 0 and all(c.ok for c in checks), [c.name for c in checks]


_RESEALED = ("aep_J", "cost", "peak_leg_force_N", "design", "bins", "planform_area_m2", "x",
             "epsilon")


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), factor=_factor)
def test_a_resealed_edit_of_any_figure_x_or_epsilon_fails_the_re_evaluation(front, checker,
                                                                           data, factor):
    _, out = front
    rec = _record(out)
    rec.pop("sha256")
    paths = [p for p in _leaves(rec["point"]) if p[0] in _RESEALED]
    path = data.draw(st.sampled_from(paths))
    _set(rec["point"], path, lambda x: _tampered(x, factor))
    resealed = unsealed(sealed_text(rec))
    assert resealed is not None  # the hash alone does not catch it
    _, checks, n_diff = checker.check(1, resealed["point"])
    assert n_diff > 0 and not all(c.ok for c in checks), path
