"""Measured polars of the torus sail: a table of c_A(θ), c_W(θ) read from a CSV file.

:class:`PolarTable` interpolates a shipped or user-given polar (incidence in degrees, lift and
drag coefficients, with the reference area it was measured on); :func:`polar_csv_text` and
:func:`example_polar` give the shipped example. The limits on a polar file (size, rows, spacing,
ranges) are the ``POLAR_*`` constants.
"""

from __future__ import annotations

import math
import os
import re
import stat
from importlib import resources

import casadi as ca
import numpy as np

from sailopt import backend as bk
from sailopt.errors import StudyInputError
from sailopt.physics.aero import (
    REFERENCE_AREA_KINDS,
    AeroModel,
    check_incidence,
    check_reference_area_kind,
)

# --- tabulated polars -------------------------------------------------------------------------

POLAR_COLUMNS = ("incidence_deg", "c_A", "c_W")
POLAR_MAX_BYTES = 1_000_000
POLAR_MIN_ROWS = 4
POLAR_MAX_ROWS = 10_000
POLAR_MAX_ABS_INCIDENCE_DEG = 180.0
POLAR_MIN_SPACING_DEG = 1e-6  # closer nodes make the spline fit ill-conditioned
POLAR_MAX_ABS_COEFFICIENT = 100.0  # force coefficients are O(1); larger is a units/typo error
EXAMPLE_POLAR_FILE = "torus_example_polar.csv"

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_REFERENCE_LINE = re.compile(r"#\s*reference_area\s*:\s*(\S*)\s*")


def _shown(text: str) -> str:
    """A piece of a (possibly hostile) file, safe to print: escaped, at most 40 characters."""
    return ascii(text[:40]) + ("…" if len(text) > 40 else "")


class PolarTable:
    """Lift/drag coefficients tabulated against incidence, interpolated by cubic B-splines
    (CasADi ``interpolant(..., 'bspline', ...)``: C², exact at the nodes, differentiable by IPOPT).

    Build it from arrays, or from a CSV with :meth:`from_csv`.  On floats, incidences outside the
    table raise ValueError; CasADi's B-spline returns 0 there, so an NLP must bound the incidence
    to :attr:`incidence_range_rad`."""

    def __init__(self, incidence_rad, c_lift, c_drag, reference_area_kind: str,
                 source: str = "arrays"):
        self.reference_area_kind = check_reference_area_kind(reference_area_kind)
        self.source = str(source)
        theta = np.asarray(incidence_rad, dtype=float)
        lift = np.asarray(c_lift, dtype=float)
        drag = np.asarray(c_drag, dtype=float)
        if theta.ndim != 1 or lift.shape != theta.shape or drag.shape != theta.shape:
            raise ValueError(
                f"incidence_rad, c_lift, c_drag must be 1-D of equal length, got shapes "
                f"{theta.shape}, {lift.shape}, {drag.shape}"
            )
        if not POLAR_MIN_ROWS <= theta.size <= POLAR_MAX_ROWS:
            raise ValueError(f"a polar needs {POLAR_MIN_ROWS} to {POLAR_MAX_ROWS} incidences, "
                             f"got {theta.size}")
        for name, arr in (("incidence_rad", theta), ("c_lift", lift), ("c_drag", drag)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite, got {arr!r}")
        if np.any(np.diff(theta) < math.radians(POLAR_MIN_SPACING_DEG)):
            raise ValueError(f"incidence_rad must increase by at least {POLAR_MIN_SPACING_DEG}° "
                             f"per row, got {theta!r}")
        if np.any(np.abs(theta) > math.radians(POLAR_MAX_ABS_INCIDENCE_DEG)):
            raise ValueError(f"incidence_rad must lie within ±π, got {theta!r}")
        if np.any(np.abs(lift) > POLAR_MAX_ABS_COEFFICIENT) or np.any(
                np.abs(drag) > POLAR_MAX_ABS_COEFFICIENT):
            raise ValueError(f"|c_lift|, |c_drag| must be <= {POLAR_MAX_ABS_COEFFICIENT}")
        if np.any(drag < 0.0):
            raise ValueError(f"c_drag must be >= 0, got {drag!r}")
        self.incidence_rad = theta.copy()
        self.c_lift = lift.copy()
        self.c_drag = drag.copy()
        for arr in (self.incidence_rad, self.c_lift, self.c_drag):
            arr.flags.writeable = False
        grid = [self.incidence_rad.tolist()]
        self.lift_function = ca.interpolant("c_lift", "bspline", grid, self.c_lift.tolist())
        self.drag_function = ca.interpolant("c_drag", "bspline", grid, self.c_drag.tolist())

    @property
    def incidence_range_rad(self) -> tuple[float, float]:
        return float(self.incidence_rad[0]), float(self.incidence_rad[-1])

    def coefficients(self, incidence_rad):
        """(c_lift, c_drag) at ``incidence_rad`` (rad) on the ``reference_area_kind`` area."""
        if bk.is_symbolic(incidence_rad):
            shape = incidence_rad.shape
            row = ca.reshape(incidence_rad, 1, incidence_rad.numel())
            return (ca.reshape(self.lift_function(row), *shape),
                    ca.reshape(self.drag_function(row), *shape))
        low, high = self.incidence_range_rad
        check_incidence(incidence_rad, low, high)
        theta = np.asarray(incidence_rad, dtype=float)
        row = ca.DM(theta.reshape(1, -1))
        lift = np.asarray(self.lift_function(row)).reshape(theta.shape)
        drag = np.asarray(self.drag_function(row)).reshape(theta.shape)
        if theta.ndim == 0:
            return float(lift), float(drag)
        return lift, drag

    @classmethod
    def from_csv(cls, path, reference_area_kind: str | None = None) -> PolarTable:
        """Load ``incidence_deg,c_A,c_W`` rows (degrees; coefficients on the stated area).

        The reference area is stated on line 1 as ``# reference_area: planform|frontal|seed`` or by
        ``reference_area_kind`` (both: they must agree).  Other ``#`` lines and blank lines are
        ignored.  Rejected with :class:`~sailopt.errors.StudyInputError` (a ValueError) naming the
        file and line: files over 1 MB, non-UTF-8 or binary bytes, a missing/extra/duplicated
        column, a field that is not a plain decimal number, non-finite values, incidences not
        strictly increasing or beyond ±180°, negative drag, |c| > 100, fewer than 4 or more than
        10 000 rows."""
        name = os.fspath(path)
        text = _read_polar_text(name)
        stated, rows = _parse_polar(text, name)
        if reference_area_kind is not None:
            if reference_area_kind not in REFERENCE_AREA_KINDS:
                raise ValueError(f"reference_area_kind must be one of {REFERENCE_AREA_KINDS}, "
                                 f"got {reference_area_kind!r}")
            if stated is not None and stated != reference_area_kind:
                raise StudyInputError(f"line 1 states reference_area {stated!r} but "
                                      f"reference_area_kind={reference_area_kind!r} was given",
                                      source=name)
        kind = stated or reference_area_kind
        if kind is None:
            raise StudyInputError("no reference area: state '# reference_area: planform|frontal|"
                                  "seed' on line 1 or pass reference_area_kind", source=name)
        table = np.array(rows, dtype=float)
        try:
            return cls(np.radians(table[:, 0]), table[:, 1], table[:, 2], kind, source=name)
        except ValueError as exc:
            raise StudyInputError(str(exc), source=name) from None


def _read_polar_text(name: str) -> str:
    try:
        info = os.stat(name)
    except OSError as exc:
        raise StudyInputError(f"cannot read the polar file ({exc.strerror})", source=name) from None
    if not stat.S_ISREG(info.st_mode):
        raise StudyInputError("the polar file is not a regular file", source=name)
    if info.st_size > POLAR_MAX_BYTES:
        raise StudyInputError(f"file is {info.st_size} bytes, more than {POLAR_MAX_BYTES}",
                              source=name)
    with open(name, "rb") as handle:
        data = handle.read(POLAR_MAX_BYTES + 1)
    if len(data) > POLAR_MAX_BYTES:
        raise StudyInputError(f"file is more than {POLAR_MAX_BYTES} bytes", source=name)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise StudyInputError(f"line {line}: not UTF-8 text (byte {exc.start})",
                              source=name) from None
    for number, line in enumerate(text.split("\n"), start=1):
        bad = [ch for ch in line.rstrip("\r") if ord(ch) < 32 and ch != "\t" or ord(ch) == 127]
        if bad:
            raise StudyInputError(f"line {number}: control character {ascii(bad[0])} "
                                  "(binary content?)", source=name)
    return text


def _parse_polar(text: str, name: str) -> tuple[str | None, list[tuple[float, float, float]]]:
    """The line-1 reference statement (or None) and the numeric rows, strictly checked."""
    stated = None
    header: list[str] | None = None
    rows: list[tuple[float, float, float]] = []
    for number, raw in enumerate(text.split("\n"), start=1):
        line = raw.rstrip("\r").strip()
        where = f"line {number}"
        if line.startswith("#"):
            match = _REFERENCE_LINE.fullmatch(line)
            if number == 1 and match:
                stated = match.group(1)
                if stated not in REFERENCE_AREA_KINDS:
                    raise StudyInputError(f"{where}: reference_area {_shown(stated)} is not one of "
                                          f"{REFERENCE_AREA_KINDS}", source=name)
            elif "reference_area" in line:
                raise StudyInputError(f"{where}: the reference area must be stated on line 1 as "
                                      "'# reference_area: planform|frontal|seed'", source=name)
            continue
        if not line:
            continue
        fields = [f.strip() for f in line.split(",")]
        if header is None:
            header = _check_header(fields, where, name)
            continue
        if len(fields) != len(header):
            raise StudyInputError(f"{where}: expected {len(header)} fields, got {len(fields)}: "
                                  f"{_shown(line)}", source=name)
        values = dict(zip(header, (_parse_number(f, col, where, name)
                                   for f, col in zip(fields, header, strict=True)), strict=True))
        row = (values["incidence_deg"], values["c_A"], values["c_W"])
        _check_row(row, rows, where, name)
        rows.append(row)
        if len(rows) > POLAR_MAX_ROWS:
            raise StudyInputError(f"{where}: more than {POLAR_MAX_ROWS} rows", source=name)
    if header is None:
        raise StudyInputError(f"no header line {','.join(POLAR_COLUMNS)}", source=name)
    if len(rows) < POLAR_MIN_ROWS:
        raise StudyInputError(f"{len(rows)} data rows, at least {POLAR_MIN_ROWS} needed",
                              source=name)
    return stated, rows


def _check_header(fields: list[str], where: str, name: str) -> list[str]:
    missing = [c for c in POLAR_COLUMNS if c not in fields]
    extra = [f for f in fields if f not in POLAR_COLUMNS]
    if missing or extra or len(fields) != len(POLAR_COLUMNS):
        detail = "; ".join(filter(None, [
            f"missing column(s) {', '.join(missing)}" if missing else "",
            f"unexpected column(s) {', '.join(_shown(e) for e in extra)}" if extra else "",
            "duplicated column" if not (missing or extra) else "",
        ]))
        raise StudyInputError(f"{where}: header must be {','.join(POLAR_COLUMNS)}: {detail}",
                              source=name)
    return fields


def _parse_number(field: str, column: str, where: str, name: str) -> float:
    if not _NUMBER.fullmatch(field):
        raise StudyInputError(f"{where}: {column} {_shown(field)} is not a decimal number",
                              source=name)
    value = float(field)
    if not math.isfinite(value):
        raise StudyInputError(f"{where}: {column} {_shown(field)} is not finite", source=name)
    return value


def _check_row(row, previous, where: str, name: str) -> None:
    incidence_deg, c_lift, c_drag = row
    if abs(incidence_deg) > POLAR_MAX_ABS_INCIDENCE_DEG:
        raise StudyInputError(f"{where}: incidence_deg {incidence_deg!r} beyond ±180", source=name)
    if previous and incidence_deg < previous[-1][0] + POLAR_MIN_SPACING_DEG:
        raise StudyInputError(f"{where}: incidence_deg {incidence_deg!r} does not increase "
                              f"(previous {previous[-1][0]!r}, spacing >= "
                              f"{POLAR_MIN_SPACING_DEG}° needed)", source=name)
    if max(abs(c_lift), abs(c_drag)) > POLAR_MAX_ABS_COEFFICIENT:
        raise StudyInputError(f"{where}: |c_A| or |c_W| above {POLAR_MAX_ABS_COEFFICIENT}",
                              source=name)
    if c_drag < 0.0:
        raise StudyInputError(f"{where}: c_W {c_drag!r} is negative", source=name)


def polar_csv_text(model: AeroModel, incidence_deg, note: str = "") -> str:
    """A polar CSV (the :meth:`PolarTable.from_csv` format) sampling ``model`` at ``incidence_deg``
    (degrees); values are written with round-trip precision."""
    kind = check_reference_area_kind(model.reference_area_kind)
    degrees = np.asarray(incidence_deg, dtype=float)
    lift, drag = model.coefficients(np.radians(degrees))
    lines = [f"# reference_area: {kind}"]
    lines += [f"# {part}" for part in note.splitlines() if part.strip()]
    lines.append(",".join(POLAR_COLUMNS))
    lines += [f"{float(a)!r},{float(cl)!r},{float(cd)!r}" for a, cl, cd in
              zip(degrees, np.ravel(lift), np.ravel(drag), strict=True)]
    return "\n".join(lines) + "\n"


def example_polar() -> PolarTable:
    """The shipped ``sailopt/data/torus_example_polar.csv``: :class:`RingWingAero` defaults
    sampled every degree over ±30°, to show the format (not measured data)."""
    resource = resources.files("sailopt").joinpath("data", EXAMPLE_POLAR_FILE)
    with resources.as_file(resource) as path:
        return PolarTable.from_csv(path)
