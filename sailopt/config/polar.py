"""The study's polar file (``aero.model: polar``), read by the one parser sailopt has for it,
:meth:`sailopt.physics.polar_table.PolarTable.from_csv`, both when a study is validated and when it runs.

A relative ``polar_file`` is relative to the study file's folder. A polar file is not a study, so
an error about it never repeats its contents: the parser's message is kept without the pieces of
the file it quotes (cells, header names, lines), leaving the line number and what is wrong."""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import StudyInputError
from ..physics import aero, polar_table
from .base import sanitised, shown_value

POLAR_FIELD = "aero.polar_file"
_MAX_PROBLEM_CHARACTERS = 160

# quoted pieces that are sailopt's own words, not the file's, and survive the clean-up
_OWN_QUOTES = ("'# reference_area: planform|frontal|seed'", str(aero.REFERENCE_AREA_KINDS))
# what ``ascii()`` / ``repr()`` of a piece of the file looks like, with the parser's cut mark
_QUOTED = r"""(?:'(?:[^'\\]|\\.)*'|"(?:[^"\\]|\\.)*")…?"""


class PolarFileProblem(ValueError):
    """The polar file is unusable; the message says where and why, without the file's text."""


def polar_path(polar_file: str, base_dir: str | Path | None) -> Path:
    """Where ``polar_file`` is: as given if absolute, else below ``base_dir`` (the study file's
    folder; the current folder when None)."""
    path = Path(polar_file)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    return path


def clean_problem(message: str) -> str:
    """The parser's ``message`` without the file contents it quotes, in one capped line."""
    text = str(message)
    for i, own in enumerate(_OWN_QUOTES):
        text = text.replace(own, f"\x00{i}\x00")
    text = re.sub(r":\s*" + _QUOTED + r"\s*$", "", text)  # "...: <the offending line>"
    text = re.sub(r"\s*" + _QUOTED + r"(?:\s*,\s*" + _QUOTED + r")*", "", text)
    text = re.sub(r",?\s*got array\(.*$", "", text, flags=re.S)  # a whole column's values
    for i, own in enumerate(_OWN_QUOTES):
        text = text.replace(f"\x00{i}\x00", own)
    text = text.replace("unexpected column(s)", "unexpected column(s) (not shown)")
    if text.startswith("no reference area"):  # the study has no reference_area_kind to pass
        text = "no reference area: line 1 must be '# reference_area: planform|frontal|seed'"
    return sanitised(text, _MAX_PROBLEM_CHARACTERS)


def load_polar(polar_file: str, base_dir: str | Path | None) -> polar_table.PolarTable:
    """The polar table of ``polar_file`` (see :func:`polar_path`); an unusable file raises
    :class:`PolarFileProblem` with a message that names no content of the file."""
    path = polar_path(polar_file, base_dir)
    try:
        return polar_table.PolarTable.from_csv(path)
    except StudyInputError as exc:
        raise PolarFileProblem(clean_problem(exc.problems[0])) from None
    except OSError as exc:  # e.g. a file that may be listed but not opened
        reason = exc.strerror or type(exc).__name__
        raise PolarFileProblem(f"cannot read the polar file ({sanitised(reason)})") from None
    except ValueError as exc:  # e.g. a NUL character in the path
        raise PolarFileProblem(f"unusable polar file ({clean_problem(str(exc))})") from None


def polar_input_error(problem: PolarFileProblem, polar_file: str,
                      field: str = POLAR_FIELD) -> StudyInputError:
    """``problem`` as the one-line study input error of ``field`` (exit code 2)."""
    return StudyInputError(f"{field}: {problem} (got {shown_value(polar_file)})")
