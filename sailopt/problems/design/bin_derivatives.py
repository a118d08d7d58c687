"""The periodic design NLP's constraint Jacobian and Lagrangian Hessian, assembled from one
bin's derivatives by the chain rule (IPOPT's ``jac_g`` and ``hess_lag``).

Why: every bin's orbit has the same rows (:class:`~.periodic.OrbitModel`), a function of the
bin's own block of x and of a few values of the design (:data:`~.periodic.BIN_INPUTS`). CasADi's
automatic derivatives of the inlined graph colour all twelve bins together: the AEP row, which
reads every bin's power, made the Jacobian's forward colouring as wide as x (34 s of the 58 s
solver build), and the Hessian's colouring sweeps the whole graph once per colour. Here the
derivatives of one bin are built once, symbolically, and each bin's are that Function at the
bin's values, so the build is one bin's derivatives plus the design's.

With the rows split as g = [R₁(x); r(w₁) … r(w_n); R₃(x, P)] (design rows before the bins, the
bins' rows, design rows after, which read the bins' powers P_j = π(w_j)), w_j = (B_j x, in_j(x))
(the bin's block and inputs), and the Lagrangian L = λ_f f(x, P) + μᵀg (μ = λ_g / row scale):

    ∂r_j/∂x = ∂r/∂w · A_j,    A_j = ∂w_j/∂x = [B_j; ∂in_j/∂x]
    ∇²L = ∇²_xx Φ + Φ_xP P_x + P_xᵀ Φ_Px + P_xᵀ Φ_PP P_x
          + Σ_j (A_jᵀ ∇²_ww ψ_j A_j) + ∇²_xx (Σ_j γ_jᵀ in_j(x)),

with Φ(x, P) = λ_f f + μ₁ᵀR₁ + μ₃ᵀR₃, ψ_j(w) = μ_jᵀ r(w) + (∂Φ/∂P_j) π(w), γ_j = ∂ψ_j/∂in
(held fixed in the last term) and P_x = ∂P/∂x. Tested against CasADi's own derivatives of the
inlined NLP (``tests/unit/test_bin_derivatives.py``).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .periodic import BIN_INPUTS, ORBIT_OUTPUTS, OrbitModel, bin_inputs
from .rows import Rows
from .spec import DesignSpec, Site


def _split_rows(rows: Rows, split: int) -> tuple[list, list]:
    """The scalar row expressions of the families before and after index ``split``."""
    parts = []
    for lo, hi in ((0, split), (split, len(rows.names))):
        part = Rows()
        for i in range(lo, hi):
            part.names.append(rows.names[i])
            part.exprs.append(rows.exprs[i])
            part.lower.append(rows.lower[i])
            part.upper.append(rows.upper[i])
            part.units.append(rows.units[i])
            part.scales.append(rows.scales[i])
        parts.append(part.expanded().exprs if part.names else [])
    return parts[0], parts[1]


def periodic_derivatives(spec: DesignSpec, build_expressions, objective, x_scale, row_scale,
                         bin_slice) -> dict[str, ca.Function]:
    """IPOPT's ``jac_g`` ((x, p) ↦ (g, ∂g/∂x)) and ``hess_lag`` ((x, p, λ_f, λ_g) ↦ triu ∇²L)
    of the periodic design NLP, x scaled and g divided by ``row_scale`` as in
    :class:`~.nlp.DesignNLP`.

    ``build_expressions(spec, x, site, bins)`` builds the model with a replaced bin model,
    ``objective(outputs, x)`` the scaled objective, ``bin_slice(j)`` bin j's slice of x."""
    n_bins = len(spec.bin_speeds_m_s)
    n_x = len(x_scale)
    xs = ca.SX.sym("x", n_x)
    site, p = Site.symbols()
    scale = ca.DM(x_scale)
    x = xs * scale
    power = ca.SX.sym("P", n_bins)
    seen = {}

    def collect(spec, layout, x, design, terms, v_sails, site, rows):
        seen["split"] = len(rows.names)
        seen["inputs"] = ca.horzcat(*[ca.vertcat(*bin_inputs(design, terms, v, site,
                                                             spec.constants))
                                      for v in v_sails])
        return [power[j] for j in range(n_bins)], {key: [0.0] * n_bins for key in ORBIT_OUTPUTS}

    rows, outputs = build_expressions(spec, x, site, collect)
    before, after = _split_rows(rows, seen["split"])
    r1, r3 = ca.vertcat(*before), ca.vertcat(*after)
    f = objective(outputs, x)
    inputs = seen["inputs"]  # n_in × n_bins
    n_in = len(BIN_INPUTS)

    first = bin_slice(0)
    n_b = first.stop - first.start
    block_scale = ca.DM(np.asarray(x_scale)[first])
    orbit, _ = OrbitModel(spec).function(n_b)
    b, u = ca.SX.sym("block", n_b), ca.SX.sym("inputs", n_in)
    r_b, pi_b = orbit(b, u)
    n_r = r_b.numel()
    w = ca.vertcat(b, u)
    jac_bin = ca.Function("orbit_bin_jac", [b, u], [r_b, pi_b, ca.jacobian(r_b, w),
                                                    ca.jacobian(pi_b, w)])
    nu, sigma = ca.SX.sym("nu", n_r), ca.SX.sym("sigma")
    psi = ca.dot(nu, r_b) + sigma * pi_b
    hess_w, grad_w = ca.hessian(psi, w)
    hess_bin = ca.Function("orbit_bin_hess", [b, u, nu, sigma], [hess_w, grad_w[n_b:]])

    d_inputs = ca.jacobian(ca.vec(inputs), xs)  # (n_in·n_bins) × n_x, design columns only
    gamma = ca.SX.sym("gamma", n_in, n_bins)
    hess_inputs = ca.Function("inputs_hess", [xs, p, gamma],
                              [ca.hessian(ca.dot(ca.vec(gamma), ca.vec(inputs)), xs)[0]])

    def selector(j):
        """B_j: the scaled x's block of bin j as the physical block (n_b × n_x)."""
        sl = bin_slice(j)
        return ca.DM(ca.Sparsity.triplet(n_b, n_x, list(range(n_b)),
                                         list(range(sl.start, sl.stop))), block_scale.nonzeros())

    def bin_terms(j):
        """(r_j, π_j, ∂r_j/∂x, ∂π_j/∂x, A_j, block, inputs) at the symbols xs, p."""
        B = selector(j)
        block = ca.mtimes(B, xs)
        u_j = inputs[:, j]
        A = ca.vertcat(B, d_inputs[j * n_in:(j + 1) * n_in, :])
        r_j, pi_j, jr, jp = jac_bin(block, u_j)
        return r_j, pi_j, ca.mtimes(jr, A), ca.mtimes(jp, A), A, block, u_j

    terms = [bin_terms(j) for j in range(n_bins)]
    powers = ca.vertcat(*[t[1] for t in terms])
    P_x = ca.vertcat(*[t[3] for t in terms])
    post = ca.Function("rows_after_bins", [xs, p, power], [r3, f])
    r3_num, f_num = post(xs, p, powers)
    g = ca.vertcat(r1, *[t[0] for t in terms], r3_num)
    j_r3 = ca.jacobian(r3, xs) + ca.mtimes(ca.jacobian(r3, power), P_x)
    J = ca.vertcat(ca.jacobian(r1, xs), *[t[2] for t in terms],
                   ca.substitute(j_r3, power, powers))
    inv_scale = ca.DM(1.0 / np.asarray(row_scale, dtype=float))
    jac_g = ca.Function("nlp_jac_g", [xs, p], [g * inv_scale, ca.mtimes(ca.diag(inv_scale), J)],
                        ["x", "p"], ["g", "jac_g_x"])

    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.numel())
    mu = lam_g * inv_scale
    n1, n3 = r1.numel(), r3.numel()
    mu1, mu3 = mu[:n1], mu[mu.numel() - n3:]
    mu_bins = ca.reshape(mu[n1:n1 + n_r * n_bins], n_r, n_bins)
    phi = lam_f * f + ca.dot(mu1, r1) + ca.dot(mu3, r3)
    z = ca.vertcat(xs, power)
    h_phi, g_phi = ca.hessian(phi, z)
    h_phi = ca.substitute(h_phi, power, powers)
    sig = ca.substitute(g_phi[n_x:], power, powers)
    H = h_phi[:n_x, :n_x] + ca.mtimes(h_phi[:n_x, n_x:], P_x)
    H = H + ca.mtimes(P_x.T, h_phi[n_x:, :n_x]) + ca.mtimes(ca.mtimes(P_x.T, h_phi[n_x:, n_x:]),
                                                           P_x)
    gammas = []
    for j, (_, _, _, _, A, block, u_j) in enumerate(terms):
        h_w, g_in = hess_bin(block, u_j, mu_bins[:, j], sig[j])
        H = H + ca.mtimes(ca.mtimes(A.T, h_w), A)
        gammas.append(g_in)
    H = H + hess_inputs(xs, p, ca.horzcat(*gammas))
    hess_lag = ca.Function("nlp_hess_l", [xs, p, lam_f, lam_g], [ca.triu(H)],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
    return {"jac_g": jac_g, "hess_lag": hess_lag}
