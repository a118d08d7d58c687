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

_BIN_PREFIX = re.compile(r"^(?:s\d+_)?bin\d+_(?:[nk]\d+_)?")


def base_name(name: str) -> str:
    """The bounds key of a variable: the name without its bin, node or interval prefix."""
    return _BIN_PREFIX.sub("", name)


def bin_name(j: int, name: str, copy: int = 0) -> str:
    """The full name of bin ``j``'s variable ``name`` (of the scenario copy ``copy`` ≥ 1 of the
    bins: prefixed ``s{copy}_``)."""
    return f"bin{j}_{name}" if copy == 0 else f"s{copy}_bin{j}_{name}"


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
    n_copies : int
        Copies of the bins' blocks (default 1): copy 0 is the design's own schedule, copy
        c ≥ 1 that of the c-th extra aerodynamic scenario of a robust design NLP (names
        ``s{c}_bin{j}_…``, after every block of copy c − 1). Reads and edits by bin act on
        copy 0 unless told otherwise.
    """

    def __init__(self, design: Sequence[tuple[str, str, float]],
                 per_bin: Sequence[tuple[str, str, float]], n_bins: int, n_copies: int = 1):
        self.design_names = [n for n, _, _ in design]
        self.bin_variable_names = [n for n, _, _ in per_bin]
        self.n_bins = int(n_bins)
        self.n_copies = int(n_copies)
        blocks = range(self.n_bins * self.n_copies)
        self.names = list(self.design_names) + [
            bin_name(b % self.n_bins, n, b // self.n_bins) for b in blocks
            for n in self.bin_variable_names]
        self.units = [u for _, u, _ in design] + [u for _ in blocks for _, u, _ in per_bin]
        self.scales = np.array([s for _, _, s in design]
                               + [s for _ in blocks for _, _, s in per_bin])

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

    def bin_slice(self, j: int, copy: int = 0) -> slice:
        """Bin ``j``'s block of the vector (of copy ``copy``)."""
        m = len(self.bin_variable_names)
        b = copy * self.n_bins + j
        return slice(self.n_design + m * b, self.n_design + m * (b + 1))

    def bin_index(self, j: int, name: str, copy: int = 0) -> int:
        """Index of bin ``j``'s variable ``name`` (of copy ``copy``)."""
        return self._index[bin_name(j, name, copy)]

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

    def bin_value(self, x, j: int, name: str, copy: int = 0):
        """Bin ``j``'s variable ``name`` of ``x`` (of copy ``copy``)."""
        return x[self.bin_index(j, name, copy)]

    def bin_values(self, x, name: str, copy: int = 0) -> np.ndarray:
        """Every bin's variable ``name`` of a numeric ``x`` (of copy ``copy``)."""
        return np.array([float(x[self.bin_index(j, name, copy)]) for j in range(self.n_bins)])

    def copy_view(self, copy: int) -> _CopyView:
        """This layout with its bin reads acting on copy ``copy`` (what a power model's rows,
        written for the bins of copy 0, read for a scenario's copy)."""
        return _CopyView(self, copy)

    def with_copies_of_bins(self, x) -> np.ndarray:
        """A copy of ``x`` with every scenario copy's blocks set to copy 0's (a start)."""
        out = np.array(x, dtype=float)
        for c in range(1, self.n_copies):
            for j in range(self.n_bins):
                out[self.bin_slice(j, c)] = out[self.bin_slice(j)]
        return out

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


class _CopyView:
    """A :class:`VariableLayout` whose bin reads act on one scenario copy of the bins."""

    def __init__(self, layout: VariableLayout, copy: int):
        self._layout, self._copy = layout, int(copy)

    def __getattr__(self, name):
        return getattr(self._layout, name)

    def bin_value(self, x, j: int, name: str):
        return self._layout.bin_value(x, j, name, self._copy)

    def bin_block(self, x, j: int):
        return x[self._layout.bin_slice(j, self._copy)]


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
