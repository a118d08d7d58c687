"""One place where numpy and CasADi meet.

Every physics function in :mod:`sailopt.physics` is written once against this module, so the same
code evaluates on floats / numpy arrays (simulation post-processing, certificates, the CLI) and on
CasADi ``SX``/``MX`` symbols (NLPs, exact derivatives).  The rule: a function returns a CasADi
expression as soon as any argument is symbolic, and plain numpy otherwise.

Smooth helpers (``smooth_abs``, ``smooth_max``, ``sigmoid`` ...) exist because IPOPT needs
twice-differentiable models; each takes an explicit smoothing width with a unit.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

_SYMBOLIC = (ca.SX, ca.MX)


def is_symbolic(*args: Any) -> bool:
    """True if any argument is a CasADi SX or MX expression (DM counts as numeric)."""
    return any(isinstance(a, _SYMBOLIC) for a in args)


def _pick(*args: Any):
    return ca if is_symbolic(*args) else np


def sin(x):
    return _pick(x).sin(x)


def cos(x):
    return _pick(x).cos(x)


def tan(x):
    return _pick(x).tan(x)


def arctan(x):
    return ca.atan(x) if is_symbolic(x) else np.arctan(x)


def arctan2(y, x):
    return ca.atan2(y, x) if is_symbolic(y, x) else np.arctan2(y, x)


def arccos(x):
    return ca.acos(x) if is_symbolic(x) else np.arccos(x)


def arcsin(x):
    return ca.asin(x) if is_symbolic(x) else np.arcsin(x)


def sqrt(x):
    return _pick(x).sqrt(x)


def exp(x):
    return _pick(x).exp(x)


def log(x):
    return _pick(x).log(x)


def tanh(x):
    return _pick(x).tanh(x)


def power(x, p):
    return x**p if is_symbolic(x, p) else np.power(x, p)


def fabs(x):
    return ca.fabs(x) if is_symbolic(x) else np.abs(x)


def if_else(cond, a, b):
    """Element-wise choice; not differentiable across the switch (use the smooth helpers in NLPs)."""
    if is_symbolic(cond, a, b):
        return ca.if_else(cond, a, b)
    return np.where(cond, a, b)


def vertcat(*xs):
    """Stack scalars/column vectors into a column: CasADi column or 1-D numpy array."""
    if is_symbolic(*xs):
        return ca.vertcat(*xs)
    return np.concatenate([np.atleast_1d(np.asarray(x, dtype=float)).ravel() for x in xs])


def horzcat(*cols):
    """Columns side by side: CasADi matrix or 2-D numpy array with the inputs as columns."""
    if is_symbolic(*cols):
        return ca.horzcat(*cols)
    return np.column_stack([np.asarray(c, dtype=float).ravel() for c in cols])


def matmul(a, b):
    if is_symbolic(a, b):
        return ca.mtimes(a, b)
    return np.asarray(a) @ np.asarray(b)


def dot(a, b):
    if is_symbolic(a, b):
        return ca.dot(a, b)
    return float(np.dot(np.ravel(a), np.ravel(b)))


def cross(a, b):
    if is_symbolic(a, b):
        return ca.cross(a, b)
    return np.cross(np.ravel(a), np.ravel(b))


def norm2(v):
    if is_symbolic(v):
        return ca.norm_2(v)
    return float(np.linalg.norm(np.ravel(v)))


def sum1(x):
    """Sum of all entries."""
    if is_symbolic(x):
        return ca.sum1(ca.vec(x))
    return np.sum(x)


def zeros(n: int, m: int = 1, like=None):
    """A zero matrix of the same kind as ``like`` (symbolic if ``like`` is symbolic)."""
    if like is not None and is_symbolic(like):
        return type(like).zeros(n, m) if isinstance(like, ca.MX) else ca.SX.zeros(n, m)
    return np.zeros((n, m)) if m > 1 else np.zeros(n)


def to_float(x) -> float:
    """A numeric scalar (float, numpy scalar, 1x1 DM) as a Python float."""
    if isinstance(x, ca.DM):
        return float(x.full().ravel()[0])
    return float(np.asarray(x).ravel()[0]) if np.ndim(x) else float(x)


def to_numpy(x) -> np.ndarray:
    """A numeric result (DM or array) as a numpy array (DM columns become 1-D)."""
    if isinstance(x, ca.DM):
        a = x.full()
        return a.ravel() if a.shape[1] == 1 else a
    return np.asarray(x, dtype=float)


# --- smooth approximations for optimisation -------------------------------------------------


def smooth_abs(x, eps):
    """|x| smoothed: sqrt(x² + eps²) − eps; exact at 0, error ≤ eps; ``eps`` in the units of x."""
    return sqrt(x * x + eps * eps) - eps


def sigmoid(x, width):
    """Logistic step 1 / (1 + exp(−x/width)); 0.5 at x = 0, ``width`` in the units of x."""
    return 0.5 * (1.0 + tanh(0.5 * x / width))


def smooth_max(a, b, width):
    """max(a, b) smoothed by softplus of the difference; error ≤ width·ln 2 (width in units of a)."""
    d = (a - b) / width
    # log(1 + exp(d)) written to stay finite for large |d| on floats and symbols alike
    return b + width * softplus(d)


def smooth_min(a, b, width):
    """min(a, b) smoothed; the mirror of :func:`smooth_max`."""
    return -smooth_max(-a, -b, width)


def softplus(d):
    """softplus(d) = ln(1 + e^d), evaluated without overflow."""
    if is_symbolic(d):
        return ca.if_else(d > 30, d, ca.log1p(ca.exp(ca.fmin(d, 30))))
    d = np.asarray(d, dtype=float)
    return np.logaddexp(0.0, d)


def smooth_sign(x, width):
    """sign(x) smoothed as tanh(x/width): the smooth Coulomb-friction shape (width in units of x)."""
    return tanh(x / width)
