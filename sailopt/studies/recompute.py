"""What ``sailopt check`` compares: a result folder read strictly, and every leaf of its
result.json and every cell of its CSV tables against a freshly recomputed bundle.

The rule is "recompute, never trust": a recorded figure is certified only when the certificate
has computed it again and found it equal within :data:`REL_TOL` (relative) or :data:`ABS_TOL`
(absolute). Exact equality would be wrong: two CPUs (or BLAS builds) round the last digits of a
long computation differently (measured: the 14th significant digit). Strings, booleans, nulls,
the set of keys and the lengths of lists must be equal exactly."""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import StudyInputError
from .ownership import MARKER_NAME
from .results import TEXT_COLUMNS, ResultBundle, csv_text, to_json_text

REL_TOL = 1e-6
ABS_TOL = 1e-9
MAX_LISTED = 12  # failing leaves listed one per line; the rest are counted in one line


@dataclass(frozen=True)
class Check:
    name: str
    value: float
    limit: float | None
    unit: str
    ok: bool
    note: str = ""


class _NonFinite:
    """What a NaN or infinity literal in result.json reads as: never a number."""

    def __init__(self, text: str):
        self.text = text


def read_json_strict(path: Path, what: str):
    """The JSON of ``path`` with NaN/Infinity literals read as :class:`_NonFinite` (never as
    numbers). A file that is not regular JSON is an input error (exit 2)."""
    if path.is_symlink() or not path.is_file():
        raise StudyInputError(f"{what} is not a regular file", str(path.parent))
    try:
        return json.loads(path.read_text(encoding="utf-8"), parse_constant=_NonFinite)
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise StudyInputError(f"{what} is not JSON ({type(exc).__name__})",
                              str(path.parent)) from None


def non_finite_paths(obj, where: str = "") -> list[str]:
    """Paths of every NaN/Infinity literal in a strictly read JSON value."""
    if isinstance(obj, _NonFinite):
        return [where or "(top)"]
    if isinstance(obj, dict):
        return [p for k, v in obj.items() for p in non_finite_paths(v, _join(where, k))]
    if isinstance(obj, list):
        return [p for i, v in enumerate(obj) for p in non_finite_paths(v, f"{where}[{i}]")]
    return []


def read_result_folder(result_dir: str | Path) -> tuple[Path, dict]:
    """The folder and its result.json (a mapping), or an input error naming why this is not a
    sailopt result (exit 2)."""
    d = Path(result_dir)
    if d.is_symlink() or not d.is_dir():
        raise StudyInputError("not a folder (sailopt check takes a result folder)", str(d))
    if not (d / MARKER_NAME).is_file():
        raise StudyInputError(f"not a result folder written by sailopt (no {MARKER_NAME} "
                              "marker)", str(d))
    if not (d / "result.json").exists():
        raise StudyInputError("no result.json in this folder", str(d))
    result = read_json_strict(d / "result.json", "result.json")
    if not isinstance(result, dict):
        raise StudyInputError("result.json does not hold a mapping", str(d))
    return d, result


def _join(where: str, key) -> str:
    return f"{where}.{key}" if where else str(key)


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= max(ABS_TOL, REL_TOL * max(abs(a), abs(b)))


def _number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def tree_differences(fresh, stored, where: str = "") -> list[str]:
    """Every leaf where ``stored`` (read from result.json) differs from ``fresh`` (the
    recomputed value after its JSON round trip): "path: recorded X, recomputed Y"."""
    if isinstance(stored, _NonFinite):
        return [f"{where}: recorded {stored.text}, a non-finite number"]
    if _number(fresh) and _number(stored):
        if isinstance(fresh, int) and isinstance(stored, int):
            return [] if fresh == stored else [f"{where}: recorded {stored}, recomputed {fresh}"]
        if math.isfinite(float(stored)) and _close(float(fresh), float(stored)):
            return []
        return [f"{where}: recorded {stored!r:.20}, recomputed {fresh!r:.20}"]
    if isinstance(fresh, dict) and isinstance(stored, dict):
        out = [f"{_join(where, k)}: recorded, but not a figure this result has"
               for k in sorted(set(stored) - set(fresh))]
        out += [f"{_join(where, k)}: missing" for k in sorted(set(fresh) - set(stored))]
        for k in sorted(set(fresh) & set(stored)):
            out += tree_differences(fresh[k], stored[k], _join(where, k))
        return out
    if isinstance(fresh, list) and isinstance(stored, list):
        if len(fresh) != len(stored):
            return [f"{where}: {len(stored)} entries recorded, {len(fresh)} recomputed"]
        return [p for i, (a, b) in enumerate(zip(fresh, stored, strict=True))
                for p in tree_differences(a, b, f"{where}[{i}]")]
    if type(fresh) is type(stored) and fresh == stored:
        return []
    return [f"{where}: recorded {_short(stored)}, recomputed {_short(fresh)}"]


def _short(x) -> str:
    text = repr(x)
    return text if len(text) <= 40 else text[:37] + "..."


def json_form(obj):
    """``obj`` as result.json would hold it (sorted, numpy types gone, non-finite → null)."""
    return json.loads(to_json_text(obj))


def parse_csv(text: str) -> tuple[list[str], list[list]]:
    """(header, rows) of a CSV text, numbers as floats (as :func:`.results.load_tables`)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return [], []
    header = rows[0]
    body = []
    for r in rows[1:]:
        cells = []
        for i, v in enumerate(r):
            if i < len(header) and header[i] in TEXT_COLUMNS:
                cells.append(v)
                continue
            try:
                cells.append(float(v))
            except ValueError:
                cells.append(v)
        body.append(cells)
    return header, body


def table_differences(name: str, fresh: tuple[list[str], list[list]], path: Path) -> list[str]:
    """Every cell of ``path`` (a stored CSV) that differs from the recomputed table."""
    if path.is_symlink() or not path.is_file():
        return ["missing"]
    try:
        stored = parse_csv(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        return [f"unreadable ({type(exc).__name__})"]
    want = parse_csv(csv_text(*fresh))
    if stored[0] != want[0]:
        return [f"header {_short(stored[0])}, recomputed {_short(want[0])}"]
    if len(stored[1]) != len(want[1]):
        return [f"{len(stored[1])} rows recorded, {len(want[1])} recomputed"]
    out = []
    for i, (a, b) in enumerate(zip(want[1], stored[1], strict=True)):
        for h, x, y in zip(want[0], a, b, strict=False):
            bad = (not (_number(x) and _number(y) and math.isfinite(y) and _close(x, y))
                   if _number(x) or _number(y) else x != y)
            if bad or len(a) != len(b):
                out.append(f"row {i + 1}, {h}: recorded {_short(y)}, "
                           f"recomputed {_short(x)}")
    return out


def differences_checks(what: str, diffs: list[str], n_compared: int, unit: str) -> list[Check]:
    """One check per differing leaf (the first :data:`MAX_LISTED`, the rest counted) and one
    that counts what was compared."""
    out = [Check(f"{what}: {d}", 0.0, None, "-", False) for d in diffs[:MAX_LISTED]]
    if len(diffs) > MAX_LISTED:
        out.append(Check(f"{what}: {len(diffs) - MAX_LISTED} more differences", 0.0, None, "-",
                         False))
    out.append(Check(f"{what} reproduced ({n_compared} {unit})", float(len(diffs)), 0.0,
                     "differences", not diffs))
    return out


def count_leaves(obj) -> int:
    if isinstance(obj, dict):
        return sum(count_leaves(v) for v in obj.values())
    if isinstance(obj, list):
        return sum(count_leaves(v) for v in obj)
    return 1


def compare_bundle(fresh: ResultBundle, result: dict, result_dir: Path | None,
                   skip: tuple[str, ...] = ("run", "versions"),
                   skip_tables: tuple[str, ...] = ()) -> list[Check]:
    """Every leaf of ``result`` (stored) against ``fresh.result`` (both without the top-level
    keys in ``skip``), and every cell of every table of ``fresh`` against its stored CSV in
    ``result_dir`` (None: tables not compared)."""
    want = {k: v for k, v in json_form(fresh.result).items() if k not in skip}
    have = {k: v for k, v in result.items() if k not in skip}
    checks = differences_checks("result.json", tree_differences(want, have),
                                count_leaves(want), "values")
    if result_dir is not None:
        for name, table in sorted(fresh.tables.items()):
            if name in skip_tables:
                continue
            diffs = table_differences(name, table, result_dir / f"{name}.csv")
            checks += differences_checks(f"{name}.csv", diffs,
                                         len(table[1]) * len(table[0]), "cells")
    return checks


def file_set_checks(result_dir: Path, expected: set[str]) -> list[Check]:
    """The folder's files must be exactly ``expected`` (``points/`` may be there, and is
    checked on its own): a missing or an extra file fails, named."""
    present = {p.name for p in result_dir.iterdir()}
    out = []
    for name in sorted(expected - present):
        out.append(Check(f"file {name}: missing", 0.0, None, "-", False))
    for name in sorted(present - expected - {"points"}):
        out.append(Check(f"file {name}: not a file this result writes", 0.0, None, "-", False))
    for name in sorted(present & expected - {"points"}):
        p = result_dir / name
        if p.is_symlink() or not p.is_file():
            out.append(Check(f"file {name}: not a regular file", 0.0, None, "-", False))
    out.append(Check(f"files of the result ({len(expected)} expected)", float(len(out)), 0.0,
                     "differences", not out))
    return out
