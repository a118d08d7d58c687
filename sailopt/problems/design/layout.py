"""The design NLP's decision vector by name: :class:`VariableLayout` maps each name to its index
(the design values, then one block per wind bin), and the periodic model's bin block (period,
preload, windage ceiling, node states) by part (:func:`bin_parts`).

Numeric edits return a new array (:meth:`VariableLayout.with_values`, …): a solution is never
changed in place."""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import cached_property

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.physics.tilt import TILT_STATE_NAMES, TILT_STATE_SCALE

_BIN_PREFIX = re.compile(r"^bin\d+_(?:[nk]\d+_)?")


def base_name(name: str) -> str:
    """The bounds key of a variable: the name without its bin, node or interval prefix."""
    return _BIN_PREFIX.sub("", name)


def bin_name(j: int, name: str) -> str:
    """The full name of bin ``j``'s variable ``name``."""
    return f"bin{j}_{name}"


class VariableLayout:
    """Names, units and scales of the decision vector: ``design`` (name, unit, scale) first,
    then ``n_bins`` blocks of ``per_bin`` (name, unit, scale), bin j's names prefixed
    ``bin{j}_``.

    Parameters
    ----------
    design : sequence of (str, str, float)
        The design values: name, unit, scale (the nominal value the NLP divides by).
    per_bin : sequence of (str, str, float)
        One bin's variables.
    n_bins : int
        Number of wind bins.
    """

    def __init__(self, design: Sequence[tuple[str, str, float]],
                 per_bin: Sequence[tuple[str, str, float]], n_bins: int):
        self.design_names = [n for n, _, _ in design]
        self.bin_variable_names = [n for n, _, _ in per_bin]
        self.n_bins = int(n_bins)
        self.names = list(self.design_names) + [bin_name(j, n) for j in range(self.n_bins)
                                                for n in self.bin_variable_names]
        self.units = [u for _, u, _ in design] + [u for _ in range(self.n_bins)
                                                  for _, u, _ in per_bin]
        self.scales = np.array([s for _, _, s in design]
                               + [s for _ in range(self.n_bins) for _, _, s in per_bin])

    def __len__(self) -> int:
        return len(self.names)

    @cached_property
    def _index(self) -> dict[str, int]:
        return {n: i for i, n in enumerate(self.names)}

    @property
    def n_design(self) -> int:
        return len(self.design_names)

    def index(self, name: str) -> int:
        """Index of a variable by its full name."""
        return self._index[name]

    def bin_slice(self, j: int) -> slice:
        """Bin ``j``'s block of the vector."""
        m = len(self.bin_variable_names)
        return slice(self.n_design + m * j, self.n_design + m * (j + 1))

    def bin_index(self, j: int, name: str) -> int:
        """Index of bin ``j``'s variable ``name``."""
        return self._index[bin_name(j, name)]

    # --- reads (numbers or CasADi) -------------------------------------------------------------

    def value(self, x, name: str):
        """The variable ``name`` of ``x``."""
        return x[self.index(name)]

    def design_part(self, x):
        """The design values of ``x`` (:class:`~sailopt.physics.station.Design` field order)."""
        return x[:self.n_design]

    def bin_block(self, x, j: int):
        """Bin ``j``'s block of ``x``."""
        return x[self.bin_slice(j)]

    def bin_value(self, x, j: int, name: str):
        """Bin ``j``'s variable ``name`` of ``x``."""
        return x[self.bin_index(j, name)]

    def bin_values(self, x, name: str) -> np.ndarray:
        """Every bin's variable ``name`` of a numeric ``x``."""
        return np.array([float(x[self.bin_index(j, name)]) for j in range(self.n_bins)])

    # --- edits of numeric vectors: each returns a new array -------------------------------

    def with_values(self, x, values: dict[str, float]) -> np.ndarray:
        """A copy of ``x`` with the named variables set."""
        out = np.array(x, dtype=float)
        for name, v in values.items():
            out[self.index(name)] = v
        return out

    def with_bin_values(self, x, name: str, values) -> np.ndarray:
        """A copy of ``x`` with every bin's variable ``name`` set to ``values`` (one per bin)."""
        out = np.array(x, dtype=float)
        for j, v in enumerate(np.asarray(values, dtype=float).ravel()):
            out[self.bin_index(j, name)] = v
        return out

    def with_bin_block(self, x, j: int, block) -> np.ndarray:
        """A copy of ``x`` with bin ``j``'s block replaced."""
        out = np.array(x, dtype=float)
        out[self.bin_slice(j)] = block
        return out


# --- the periodic model's bin block ---------------------------------------------------------


def periodic_bin_variables(n_intervals: int, degree: int) -> list[tuple[str, str, float]]:
    """(name, unit, scale) of one bin's variables: period, preload, the windage law's ceiling
    u_j (:func:`sailopt.physics.tilt.phase_locked_windage`), then the node states (node-major:
    φ then φ̇ of node 0, ...)."""
    rows = [("period_s", "s", 1.0), ("preload_m", "m", 0.05), ("windage", "-", 1.0)]
    n_nodes = n_intervals * (degree + 1)
    for i in range(n_nodes):
        rows += [(f"n{i}_{name}", unit, sc) for name, unit, sc in
                 zip(TILT_STATE_NAMES, ("rad", "rad/s"), TILT_STATE_SCALE, strict=True)]
    return rows


PERIODIC_STATE_START = 3
"""Index of the first node state in a periodic bin block (after T, s and u)."""


def bin_parts(w, n_intervals: int, degree: int):
    """(T, s, u, Z 2×n_nodes) of one periodic bin block (numpy or CasADi), in the order of
    :func:`periodic_bin_variables`."""
    n = n_intervals * (degree + 1)
    z0 = PERIODIC_STATE_START
    if bk.is_symbolic(w):
        return w[0], w[1], w[2], ca.reshape(w[z0:z0 + 2 * n], 2, n)
    w = np.asarray(w, dtype=float)
    return float(w[0]), float(w[1]), float(w[2]), w[z0:z0 + 2 * n].reshape(n, 2).T
