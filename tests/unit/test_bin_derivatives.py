"""The periodic NLP's chain-rule Jacobian and Hessian (problems/design/bin_derivatives.py)
against CasADi's automatic derivatives of the same NLP inlined: the chain rule
∂r(w(x))/∂x = ∂r/∂w · ∂w/∂x and ∇²ψ(w(x)) = Aᵀ∇²ψ A + Σ γ_k ∇²w_k must reproduce them to
rounding at any point and any multipliers (not only at an optimum)."""

import math

import casadi as ca
import numpy as np
import pytest

from sailopt.problems import design as dn
from sailopt.problems.design import nlp as nl
from sailopt.problems.design.bin_derivatives import periodic_derivatives


@pytest.fixture(scope="module")
def small_periodic_nlp():
    spec = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(3.0, 5.0, 7.0),
                         tilt_limit_rad=math.radians(10), n_alpha=3, power_model="periodic",
                         n_intervals=4, degree=2)
    return nl.DesignNLP(spec)


@pytest.mark.parametrize("seed", [0, 1])
def test_chain_rule_derivatives_equal_casadi_ad(small_periodic_nlp, seed):
    nlp = small_periodic_nlp
    d = periodic_derivatives(nlp.spec, nl.build_expressions, nlp.objective, nlp.x_scale,
                             nlp.row_scale, nlp.layout.bin_slice)
    x, p, g, f = nlp.nlp["x"], nlp.nlp["p"], nlp.nlp["g"], nlp.nlp["f"]
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.numel())
    ref = ca.Function("ref", [x, p, lam_f, lam_g],
                      [g, ca.jacobian(g, x),
                       ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), x)[0])])
    rng = np.random.default_rng(seed)
    xv = rng.uniform(0.5, 1.5, x.numel())
    pv = dn.Site(1.225, 3.5, 0.0, 42.0, 1.35, 0.5).vector()
    lf, lg = 0.7, rng.normal(size=g.numel())
    g_ref, j_ref, h_ref = (np.asarray(ca.densify(v)) for v in ref(xv, pv, lf, lg))
    g_new, j_new = (np.asarray(ca.densify(v)) for v in d["jac_g"](xv, pv))
    h_new = np.asarray(ca.densify(d["hess_lag"](xv, pv, lf, lg)))
    np.testing.assert_allclose(g_new, g_ref, rtol=0, atol=1e-12 * np.abs(g_ref).max())
    np.testing.assert_allclose(j_new, j_ref, rtol=0, atol=1e-11 * np.abs(j_ref).max())
    np.testing.assert_allclose(h_new, h_ref, rtol=0, atol=1e-11 * np.abs(h_ref).max())
    assert np.abs(h_ref).max() > 0 and np.abs(j_ref).max() > 0


def test_solver_uses_the_chain_rule_derivatives(small_periodic_nlp):
    """IPOPT's Jacobian and Hessian in the periodic solver are the chain-rule Functions (the
    same instruction count; CasADi's own Jacobian of this NLP has other instructions)."""
    nlp = small_periodic_nlp
    solver = nlp.solver(True)
    d = periodic_derivatives(nlp.spec, nl.build_expressions, nlp.objective, nlp.x_scale,
                             nlp.row_scale, nlp.layout.bin_slice)
    for name, key in (("nlp_jac_g", "jac_g"), ("nlp_hess_l", "hess_lag")):
        assert solver.get_function(name).n_instructions() == d[key].n_instructions()
    x = nlp.nlp["x"]
    own = ca.Function("own", [x, nlp.nlp["p"]], [ca.jacobian(nlp.nlp["g"], x)])
    assert own.n_instructions() != d["jac_g"].n_instructions()
