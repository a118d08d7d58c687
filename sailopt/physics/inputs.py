"""Argument checks shared by the physics modules: numbers are validated, CasADi symbols pass.

Every physics function takes floats/numpy and CasADi SX/MX alike; a symbol carries no value, so
the checks below skip it (the NLP's bounds hold symbols in range). Each family keeps the error
messages of the module it came from:

* vectors of the 12-state model (:mod:`sailopt.physics.dynamics`): :func:`checked_vector`,
  :func:`common_kind`;
* scalars of the seeds' models (:mod:`sailopt.physics.seed000`, :mod:`~sailopt.physics.seed001`):
  :func:`finite_scalar`, :func:`positive_scalar`, :func:`nonnegative_scalar`,
  :func:`check_positive_scalar`, :func:`check_choice`;
* the sail's arrays (:mod:`sailopt.physics.sail`, :mod:`~sailopt.physics.aero`):
  :func:`finite_values`, :func:`check_positive`, :func:`check_fraction`;
* the wind's values (:mod:`sailopt.physics.wind`, :mod:`~sailopt.physics.iec_wind`):
  :func:`numeric_or_none`, :func:`check_entries`, :func:`require_positive`,
  :func:`require_nonnegative`, :func:`require_finite`, :func:`column_if_symbolic`,
  :func:`elementwise_min`, :func:`lookup`;
* the platform's poses and per-leg values (:mod:`sailopt.physics.platform` and its siblings):
  :func:`positive_number`, :func:`finite_vector`, :func:`per_leg_values`, :func:`as_casadi`,
  :func:`require_numeric`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca
import numpy as np

from sailopt.backend import is_symbolic, to_numpy

# --- vectors of the 12-state model ------------------------------------------------------------


def checked_vector(name: str, v, n: int):
    """A vector of ``n`` entries: a CasADi column for a symbol, else a finite numpy array.

    Parameters
    ----------
    name : str
        Its name in the error message.
    v : array_like, casadi.DM or SX/MX
        The vector.
    n : int
        Number of entries it must have.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Shape (n,) (numpy) or n×1 (CasADi).
    """
    if is_symbolic(v):
        if v.numel() != n:
            raise ValueError(f"{name} must have {n} entries, got shape {v.shape}")
        return ca.reshape(v, n, 1)
    arr = np.asarray(v.full() if isinstance(v, ca.DM) else v, dtype=float).ravel()
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite vector of {n} entries, got {v!r}")
    return arr


def common_kind(*vectors):
    """All numeric if none is symbolic, else every one of the symbolic kind (SX or MX).

    Parameters
    ----------
    *vectors : numpy.ndarray or casadi.SX/MX
        The vectors (MX wins over SX).

    Returns
    -------
    tuple
        The vectors, unchanged when all are numeric.
    """
    kinds = [type(v) for v in vectors if is_symbolic(v)]
    if not kinds:
        return vectors
    kind = ca.MX if ca.MX in kinds else ca.SX
    return tuple(v if isinstance(v, kind) else kind(ca.DM(v)) for v in vectors)


# --- scalars of the seeds' models -------------------------------------------------------------


def finite_scalar(name, value) -> float:
    """A finite scalar (a number, a one-entry array or DM) as a float.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like or casadi.DM
        The value.

    Returns
    -------
    float
        The value.
    """
    arr = np.asarray(value.full() if isinstance(value, ca.DM) else value, dtype=float)
    if arr.size != 1 or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite scalar, got {value!r}")
    return float(arr.ravel()[0])


def positive_scalar(name, value) -> float:
    """A finite scalar > 0 as a float (:func:`finite_scalar`).

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like or casadi.DM
        The value.

    Returns
    -------
    float
        The value.
    """
    x = finite_scalar(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return x


def nonnegative_scalar(name, value) -> float:
    """A finite scalar ≥ 0 as a float (:func:`finite_scalar`).

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like or casadi.DM
        The value.

    Returns
    -------
    float
        The value.
    """
    x = finite_scalar(name, value)
    if x < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return x


def check_positive_scalar(name, value) -> None:
    """Raise ValueError unless a numeric ``value`` is a finite scalar > 0 (symbols pass).

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        The value.
    """
    if not is_symbolic(value) and finite_scalar(name, value) <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")


def check_choice(name, value, allowed) -> None:
    """Raise ValueError unless ``value`` is one of ``allowed``.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : object
        The choice.
    allowed : tuple
        The allowed choices.
    """
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")


# --- the sail's arrays ------------------------------------------------------------------------


def finite_values(name, value):
    """``value`` as a float array whose every entry is finite.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float or array_like
        The value(s).

    Returns
    -------
    numpy.ndarray
        The values.
    """
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return arr


def check_positive(name, value):
    """Raise ValueError unless every entry of a numeric ``value`` is finite and > 0.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like or SX/MX
        The value(s); a symbol passes.
    """
    if is_symbolic(value):
        return
    if np.any(finite_values(name, value) <= 0.0):
        raise ValueError(f"{name} must be > 0, got {value!r}")


def check_fraction(name, value, *, open_low=True, open_high=True):
    """Raise ValueError unless every entry of a numeric ``value`` lies in (0, 1) or its closure.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like or SX/MX
        The value(s) (-); a symbol passes.
    open_low, open_high : bool, optional
        Exclude 0 (resp. 1); default both.
    """
    if is_symbolic(value):
        return
    arr = finite_values(name, value)
    low_bad = arr <= 0.0 if open_low else arr < 0.0
    high_bad = arr >= 1.0 if open_high else arr > 1.0
    if np.any(low_bad | high_bad):
        low, high = "(0" if open_low else "[0", "1)" if open_high else "1]"
        raise ValueError(f"{name} must lie in {low}, {high}, got {value!r}")


# --- the wind's values ------------------------------------------------------------------------


def numeric_or_none(x):
    """``x`` as a numpy array, or None for a CasADi symbol.

    Parameters
    ----------
    x : float, array_like, casadi.DM or SX/MX
        The value.

    Returns
    -------
    numpy.ndarray or None
        The value, None when symbolic.
    """
    return None if is_symbolic(x) else to_numpy(x) if isinstance(x, ca.DM) else np.asarray(x)


def check_entries(name: str, value, ok: Callable[[np.ndarray], np.ndarray], allowed: str) -> None:
    """Raise ValueError unless ``ok`` holds for every entry of a numeric ``value``.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        The value(s); a symbol passes.
    ok : callable
        Entry-wise test on the numpy array.
    allowed : str
        What the entries must be, for the message.
    """
    arr = numeric_or_none(value)
    if arr is None:
        return  # symbols are checked by the NLP's bounds, not here
    if arr.dtype.kind not in "biuf" or not np.all(np.isfinite(arr)) or not np.all(ok(arr)):
        raise ValueError(f"{name} must be {allowed}; got {value!r}")


def require_positive(name: str, value) -> None:
    """Raise ValueError unless every entry of a numeric ``value`` is finite and > 0.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        The value(s); a symbol passes.
    """
    check_entries(name, value, lambda a: a > 0, "finite and > 0")


def require_nonnegative(name: str, value) -> None:
    """Raise ValueError unless every entry of a numeric ``value`` is finite and ≥ 0.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        The value(s); a symbol passes.
    """
    check_entries(name, value, lambda a: a >= 0, "finite and >= 0")


def require_finite(name: str, value) -> None:
    """Raise ValueError unless every entry of a numeric ``value`` is a finite real.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        The value(s); a symbol passes.
    """
    check_entries(name, value, lambda a: np.ones_like(a, dtype=bool), "finite real")


def column_if_symbolic(x, *others):
    """A numpy array ``x`` as a CasADi DM column when it meets symbols, so shapes stay columns.

    Parameters
    ----------
    x : float, array_like or SX/MX
        The value.
    *others : object
        The values it is combined with.

    Returns
    -------
    object
        ``x``, or a DM column when ``x`` is a numeric array and an other is symbolic.
    """
    if is_symbolic(*others) and not is_symbolic(x) and np.ndim(x) > 0:
        return ca.DM(np.asarray(x, dtype=float).ravel())
    return x


def elementwise_min(a, b):
    """min(a, b) entry by entry, numpy or CasADi.

    Parameters
    ----------
    a, b : float, array_like or SX/MX
        The values.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The smaller of each pair.
    """
    return ca.fmin(a, b) if is_symbolic(a, b) else np.minimum(a, b)


def lookup(table, key, what: str):
    """``table[key]``, or ValueError naming the keys.

    Parameters
    ----------
    table : Mapping
        The table.
    key : object
        The key.
    what : str
        What the key names, for the message.

    Returns
    -------
    object
        The entry.
    """
    if key not in table:
        raise ValueError(f"{what} must be one of {sorted(table)}; got {key!r}")
    return table[key]


# --- the platform's poses and per-leg values --------------------------------------------------


def positive_number(name: str, value) -> float:
    """A finite number > 0 as a float.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float
        The value.

    Returns
    -------
    float
        The value.
    """
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def finite_vector(name: str, v, n: int) -> np.ndarray:
    """A numeric vector of ``n`` finite entries as a 1-D numpy array.

    Parameters
    ----------
    name : str
        Its name in the error message.
    v : array_like or casadi.DM
        The vector.
    n : int
        Number of entries it must have.

    Returns
    -------
    numpy.ndarray
        Shape (n,).
    """
    arr = np.asarray(v.full() if isinstance(v, ca.DM) else v, dtype=float).ravel()
    if arr.shape != (n,) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite vector of {n} entries, got {v!r}")
    return arr


def per_leg_values(name: str, value):
    """A scalar or 6 per-leg values: numpy (6,) or a CasADi 6×1 column.

    Parameters
    ----------
    name : str
        Its name in the error message.
    value : float, array_like, casadi.DM or SX/MX
        A scalar (applied to every leg) or 6 values.

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        The 6 values.
    """
    if is_symbolic(value):
        if value.numel() == 1:
            return ca.repmat(value, 6, 1)
        if value.numel() != 6:
            raise ValueError(f"{name} must be a scalar or have 6 entries, got {value.shape}")
        return ca.reshape(value, 6, 1)
    arr = np.asarray(value.full() if isinstance(value, ca.DM) else value, dtype=float).ravel()
    if arr.size == 1:
        arr = np.full(6, arr[0])
    if arr.shape != (6,) or not np.isfinite(arr).all():
        raise ValueError(f"{name} must be a finite scalar or 6 values, got {value!r}")
    return arr


def as_casadi(x):
    """``x`` unchanged when symbolic, else as a CasADi DM.

    Parameters
    ----------
    x : float, array_like or SX/MX
        The value.

    Returns
    -------
    casadi.DM or casadi.SX/MX
        The value for CasADi arithmetic.
    """
    return x if is_symbolic(x) else ca.DM(np.asarray(x, dtype=float))


def require_numeric(name: str, *args) -> None:
    """Raise ValueError when any argument is a CasADi symbol (a numpy-only function).

    Parameters
    ----------
    name : str
        The function's name, for the message.
    *args : object
        Its pose arguments.
    """
    if is_symbolic(*args):
        raise ValueError(f"{name} is numpy-only (SVD / branching); got a symbolic pose")
