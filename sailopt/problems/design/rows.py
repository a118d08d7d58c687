"""The design NLP's constraint rows: named families, each with its bounds, unit and scale.

A bound is a number or the name of a limit (:data:`~.spec.LIMITS`) that the solve looks up in
the study's limits, so one graph serves every limit value (a Pareto sweep changes a limit, not
the graph)."""

from __future__ import annotations

import numpy as np

from .spec import LIMITS

FORCE_ROW_N = 1e4
WORK_ROW_J = 100.0


class Rows:
    """Row families as they are added; :meth:`expanded` gives one entry per scalar row."""

    def __init__(self):
        self.names, self.exprs, self.lower, self.upper, self.units, self.scales = ([] for _ in
                                                                                   range(6))

    def add(self, name, expr, lower, upper, unit, scale, per_node: int | None = None,
            node_word: str = "node", sides=(" (upper side)", " (lower side)")):
        """One named row family; a vector expression becomes one row per entry, named by
        side (2 entries, ``sides``), by node (``per_node`` blocks of all nodes stacked one
        side after the other; ``node_word`` names the index) or by index. ``lower``/``upper``:
        a number or a limit's name; ``unit`` the row's unit, ``scale`` what IPOPT divides it by."""
        n = expr.numel() if hasattr(expr, "numel") else 1
        if per_node:
            m = n // per_node
            labels = sides if per_node == 2 else tuple(f" [{i}]" for i in range(per_node))
            name = [f"{name}, {node_word} {i % m}{labels[i // m]}" for i in range(n)]
        elif n == 2:
            name = [name + sides[0], name + sides[1]]
        elif n > 2:
            name = [f"{name} [{i}]" for i in range(n)]
        self.names.append(name)
        self.exprs.append(expr)
        self.lower.append(lower)
        self.upper.append(upper)
        self.units.append(unit)
        self.scales.append(float(scale))

    def expanded(self) -> Rows:
        """The same rows with every family split into its scalar rows."""
        out = Rows()
        for nm, e, a, b, un, sc in zip(self.names, self.exprs, self.lower, self.upper,
                                       self.units, self.scales, strict=True):
            parts = [e[i] for i in range(e.numel())] if e.numel() > 1 else [e]
            labels = nm if isinstance(nm, list) else [nm]
            for label, part in zip(labels, parts, strict=True):
                out.names.append(label)
                out.exprs.append(part)
                out.lower.append(a)
                out.upper.append(b)
                out.units.append(un)
                out.scales.append(sc)
        return out


def resolve_bounds(bounds: list, limits: dict) -> np.ndarray:
    """Each bound as a float, limit names looked up in ``limits``."""
    def resolve(v):
        if isinstance(v, str):
            if v not in limits:
                raise ValueError(f"limits must give {v!r}; allowed keys: {LIMITS}")
            return float(limits[v])
        return float(v)

    return np.array([resolve(v) for v in bounds])
