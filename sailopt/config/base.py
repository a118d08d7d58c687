"""Base model and error formatting for study configs.

Every config class forbids unknown keys, is immutable, and rejects NaN/inf and strings where numbers
are expected.  :func:`format_validation_error` turns pydantic's errors into one line per problem that
names the field path, the value given and what is allowed (FLORIS-style ``from_dict`` messages).
"""

from __future__ import annotations

import math
import unicodedata
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

Finite = Annotated[float, Field(allow_inf_nan=False)]
# Upper limits keep absurd magnitudes (1e300) out: they would overflow squares and cubes in the
# physics and mean nothing for a small wind station.
Positive = Annotated[float, Field(gt=0, le=1e12, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, le=1e12, allow_inf_nan=False)]
Length = Annotated[float, Field(gt=0, le=1000, allow_inf_nan=False)]
"""A length in m: positive and at most 1 km."""
Fraction = Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)]
Name = Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,79}$")]


class Strict(BaseModel):
    """Base of every config section: strict types, unknown keys rejected, frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True,
                              use_attribute_docstrings=True)


def _allowed_keys(model: type[BaseModel] | None, loc: tuple) -> list[str] | None:
    """Walk ``model`` along ``loc`` (skipping list indices) and list the keys allowed there."""
    current: Any = model
    for part in loc[:-1]:
        if isinstance(part, int) or current is None:
            continue
        fields = getattr(current, "model_fields", None)
        if not fields or part not in fields:
            return None
        current = _model_of(fields[part].annotation)
    fields = getattr(current, "model_fields", None)
    return sorted(fields) if fields else None


def _model_of(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()) or ():
        found = _model_of(arg)
        if found is not None:
            return found
    return None


SHOWN_CHARACTERS = 40
"""Longest piece of a user's value (or of a file) that an error message repeats."""


def sanitised(text: Any, limit: int = SHOWN_CHARACTERS) -> str:
    """``text`` safe to print inside a one-line message: control, format and other invisible
    characters (terminal escapes, bidirectional overrides, line separators) removed and at most
    ``limit`` characters kept (a cut is marked with ``…``)."""
    clean = "".join(ch for ch in str(text)
                    if ch == " " or unicodedata.category(ch)[0] not in "CZ")
    return clean if len(clean) <= limit else clean[: limit - 1] + "…"


def _path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + sanitised(part)
    return out or "(top level)"


def shown_value(value: Any) -> str:
    """A given value as error messages show it: its repr, sanitised and capped."""
    return sanitised(repr(value))


def format_validation_error(err: ValidationError, model: type[BaseModel] | None) -> list[str]:
    """One readable line per problem: ``path: what is wrong (got X; allowed Y)``."""
    lines = []
    for e in err.errors(include_url=False):
        loc = tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith("function-")))
        path = _path(loc)
        kind = e["type"]
        given = e.get("input")
        if kind == "extra_forbidden":
            allowed = _allowed_keys(model, loc)
            hint = f"; allowed keys here: {', '.join(allowed)}" if allowed else ""
            lines.append(f"{path}: unknown key{hint}")
        elif kind == "missing":
            lines.append(f"{path}: missing required key")
        elif kind == "finite_number" or (
            isinstance(given, float) and (math.isnan(given) or math.isinf(given))
        ):
            lines.append(f"{path}: got {shown_value(given)}; must be a finite number")
        else:
            msg = e["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, "):]
            lines.append(f"{path}: {msg} (got {shown_value(given)})")
    return lines
