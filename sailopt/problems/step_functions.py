"""One integration step of ẋ = rhs(x, in(t), in') as a CasADi Function: classical RK4
(:func:`rk4_step_function`) or CasADi's CVODES (:func:`cvodes_step_function`), the inputs linear
in time over the step; :func:`call_buffered` evaluates a Function in place on numpy buffers.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


def call_buffered(fn: ca.Function, args: list[np.ndarray], results: list[np.ndarray]) -> None:
    """Evaluate ``fn`` reading ``args`` and writing ``results`` in place.

    Column-major numpy views, through a CasADi FunctionBuffer: no DM is built or converted.

    Parameters
    ----------
    fn : casadi.Function
        The function.
    args : list of numpy.ndarray
        Its inputs (column-major contiguous).
    results : list of numpy.ndarray
        Its outputs, written in place (column-major contiguous views).
    """
    flat_args = [np.ravel(a, order="F") for a in args]
    flat_res = [np.ravel(r, order="F") for r in results]
    for r, f in zip(results, flat_res, strict=True):
        if not np.shares_memory(r, f):
            raise RuntimeError("result views must be column-major contiguous")
    buf, evaluate = fn.buffer()
    for i, a in enumerate(flat_args):
        buf.set_arg(i, memoryview(a))
    for i, r in enumerate(flat_res):
        buf.set_res(i, memoryview(r))
    evaluate()


def rk4_step_function(rhs, n_state: int, n_input: int) -> ca.Function:
    """CasADi Function (x, [in_k; in_k+1], dt) → x_k+1: one classical RK4 step.

    Of ẋ = rhs(x, in(t), in') with the inputs linear in time over the step (in' their constant
    rate).

    Parameters
    ----------
    rhs : callable
        ``rhs(x, inputs, input_rates)`` building SX expressions.
    n_state, n_input : int
        Sizes of x and of the inputs.

    Returns
    -------
    casadi.Function
        The step (dt in s).
    """
    x = ca.SX.sym("x", n_state)
    ends = ca.SX.sym("inputs", 2 * n_input)
    dt = ca.SX.sym("dt")
    start, end = ends[:n_input], ends[n_input:]
    rate = (end - start) / dt

    def f(state, fraction):
        return rhs(state, (1.0 - fraction) * start + fraction * end, rate)

    k1 = f(x, 0.0)
    k2 = f(x + 0.5 * dt * k1, 0.5)
    k3 = f(x + 0.5 * dt * k2, 0.5)
    k4 = f(x + dt * k3, 1.0)
    return ca.Function("rk4_step", [x, ends, dt], [x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)],
                       {"cse": True})


def cvodes_step_function(rhs, n_state: int, n_input: int, reltol: float = 1e-10,
                         abstol: float = 1e-12) -> ca.Function:
    """As :func:`rk4_step_function`, integrated by CasADi's ``integrator('cvodes')``.

    BDF, adaptive, in the normalised step time τ = (t − t_k)/dt ∈ [0, 1].

    Parameters
    ----------
    rhs : callable
        ``rhs(x, inputs, input_rates)`` building SX expressions.
    n_state, n_input : int
        Sizes of x and of the inputs.
    reltol, abstol : float, optional
        CVODES tolerances.

    Returns
    -------
    casadi.Function
        The step (dt in s).
    """
    x = ca.SX.sym("x", n_state)
    par = ca.SX.sym("par", 2 * n_input + 1)
    tau = ca.SX.sym("tau")
    start, end, dt = par[:n_input], par[n_input:2 * n_input], par[2 * n_input]
    ode = dt * rhs(x, (1.0 - tau) * start + tau * end, (end - start) / dt)
    integ = ca.integrator("cvodes_step", "cvodes", {"x": x, "p": par, "t": tau, "ode": ode},
                          0.0, 1.0, {"abstol": abstol, "reltol": reltol})
    x_mx = ca.MX.sym("x", n_state)
    ends_mx = ca.MX.sym("inputs", 2 * n_input)
    dt_mx = ca.MX.sym("dt")
    xf = integ(x0=x_mx, p=ca.vertcat(ends_mx, dt_mx))["xf"]
    return ca.Function("cvodes_step", [x_mx, ends_mx, dt_mx], [xf])
