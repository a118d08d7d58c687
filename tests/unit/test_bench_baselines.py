"""The baselines of issue 18's benchmarks (sailopt/bench): the exact 2-D hypervolume on
analytic staircases, SLSQP given CasADi's exact gradients reaching IPOPT's optimum on a small
design NLP, and the NSGA-II benchmark skipping cleanly, before any model is built, when pymoo
(the optional ``bench`` extra) is missing."""

import math
import sys
from dataclasses import replace

import numpy as np
import pytest

from sailopt.bench import BENCHMARKS
from sailopt.bench import pareto_nsga as pn
from sailopt.bench.design import slsqp


def test_hypervolume_of_a_staircase():
    # (1,3), (2,2), (3,1) against (4,4): strips of 3, 2 and 1
    stair = np.array([[1.0, 3.0], [2.0, 2.0], [3.0, 1.0]])
    assert pn.hypervolume_2d(stair, [4.0, 4.0]) == pytest.approx(6.0, abs=1e-15)
    # the order of the points, a dominated point, a duplicate, a point on or beyond the
    # reference and a non-finite one add nothing
    extra = np.array([[2.5, 2.5], [2.0, 2.0], [4.0, 0.5], [0.5, 4.0], [5.0, 5.0],
                      [np.nan, 0.0]])
    assert pn.hypervolume_2d(np.vstack([stair[::-1], extra]), [4.0, 4.0]) == pytest.approx(6.0)
    assert pn.hypervolume_2d(np.empty((0, 2)), [4.0, 4.0]) == 0.0
    assert pn.hypervolume_2d([[1.0, 1.0]], [3.0, 2.0]) == pytest.approx(2.0)


def test_hypervolume_of_a_regular_staircase():
    # points (k/n, 1 - (k+1)/n), k = 0..n-1, reference (1, 1): the union of the rectangles
    # [k/n, 1] x [1 - (k+1)/n, 1] is the triangle above f1 + f2 = 1 (area 1/2) plus n
    # steps of (1/n)^2 / 2: 1/2 + 1/(2n)
    n = 200
    f1 = np.arange(n) / n
    pts = np.column_stack([f1, 1.0 - (np.arange(n) + 1.0) / n])
    assert pn.hypervolume_2d(pts, [1.0, 1.0]) == pytest.approx(0.5 + 0.5 / n, rel=1e-12)


def test_hypervolume_agrees_with_pymoo_where_installed():
    hv = pytest.importorskip("pymoo.indicators.hv")
    rng = np.random.default_rng(3)
    pts, ref = rng.random((60, 2)), np.array([1.1, 1.2])
    assert pn.hypervolume_2d(pts, ref) == pytest.approx(float(hv.HV(ref_point=ref)(pts)),
                                                        rel=1e-12)


@pytest.fixture(scope="module")
def small_design():
    """The shipped quasi-static study's inputs on one sail and six wind bins."""
    from sailopt.bench import _shipped
    from sailopt.problems import design as dn
    from sailopt.studies.design import problem_inputs

    specs, site, limits, bounds, start = problem_inputs(_shipped("seed_1kw_design"))
    spec = replace(min(specs, key=lambda s: s.n_sails), bin_speeds_m_s=(3.0, 4.0, 5.0, 6.0, 7.0, 8.0))
    nlp = dn.DesignNLP(spec)
    x0 = dn.initial_guess(nlp, start, site, bounds, limits)
    return nlp, site, limits, bounds, x0


def test_exact_gradient_slsqp_reaches_ipopts_optimum(small_design):
    """From IPOPT's optimum moved by up to 1 % in every variable, SLSQP on CasADi's exact
    gradient and Jacobian returns to it within 1e-6 in a few iterations (SLSQP stops on the
    objective's change, not on the KKT conditions: from the cold start it ends within a few
    1e-6, measured 2.5e-6 here, so the cold start is the benchmark's, not this test's)."""
    nlp, site, limits, bounds, _ = small_design
    ipopt = nlp.solve(site, limits, bounds, small_design[4])
    assert ipopt.ok
    moved = ipopt.x * (1.0 + 0.01 * np.sin(np.arange(len(ipopt.x))))
    exact = slsqp(nlp, site, limits, bounds, moved, gradients="exact")
    assert exact["success"] and exact["gradients"] == "exact"
    assert exact["iterations"] < 50
    assert exact["max_constraint_violation_scaled"] < 1e-8
    assert exact["objective"] == pytest.approx(ipopt.objective_value, rel=1e-6)


def test_slsqp_rejects_an_unknown_gradient_kind(small_design):
    nlp, site, limits, bounds, x0 = small_design
    with pytest.raises(ValueError, match="gradients"):
        slsqp(nlp, site, limits, bounds, x0, gradients="complex_step")


def test_nsga2_benchmark_skips_cleanly_without_pymoo(monkeypatch):
    monkeypatch.setitem(sys.modules, "pymoo", None)  # `import pymoo` raises ImportError
    assert not pn.pymoo_available()

    def no_model(*_a, **_k):
        raise AssertionError("a model was built although pymoo is missing")

    monkeypatch.setattr(pn, "epsilon_front", no_model)
    monkeypatch.setattr("sailopt.bench._shipped", no_model)
    for quick in (True, False):
        res = BENCHMARKS["pareto_nsga2_vs_epsilon"](quick)
        assert res == {"status": "skipped",
                       "reason": "pymoo not installed (pip install sailopt[bench])"}
    res = pn.bench_nsga2_vs_epsilon(study=None)
    assert res["status"] == "skipped"
    assert math.isclose(pn.hypervolume_2d([[0.0, 0.0]], [1.0, 1.0]), 1.0)
