"""Load a study file safely: bounded size, strict UTF-8, YAML safe loader (no Python tags), a node
budget against alias bombs, then typed validation. Every failure is a :class:`StudyInputError`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..errors import StudyInputError
from .base import format_validation_error
from .studies import STUDY_KINDS, StudyCommon

MAX_STUDY_BYTES = 1_000_000
MAX_NODES = 200_000


def _count_nodes(obj: Any, budget: list[int]) -> None:
    budget[0] -= 1
    if budget[0] < 0:
        raise StudyInputError(f"study is too large or too deeply aliased (over {MAX_NODES} values)")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _count_nodes(k, budget)
            _count_nodes(v, budget)
    elif isinstance(obj, list):
        for v in obj:
            _count_nodes(v, budget)


def parse_study_text(text: str, source: str = "<study>") -> StudyCommon:
    """Validate the YAML text of a study and return its typed config."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise StudyInputError(f"not valid YAML{where}: {problem}", source) from None
    except RecursionError:
        raise StudyInputError("YAML nesting is too deep", source) from None
    return parse_study_dict(data, source)


def parse_study_dict(data: Any, source: str = "<study>") -> StudyCommon:
    if not isinstance(data, dict):
        raise StudyInputError(
            f"the study must be a mapping of keys to values, got {type(data).__name__}", source
        )
    _count_nodes(data, [MAX_NODES])
    bad_keys = [k for k in data if not isinstance(k, str)]
    if bad_keys:
        raise StudyInputError(f"top-level keys must be text, got {bad_keys[0]!r}", source)
    kind = data.get("kind")
    allowed = ", ".join(sorted(STUDY_KINDS))
    if kind is None:
        raise StudyInputError(f"kind: missing required key; allowed kinds: {allowed}", source)
    if not isinstance(kind, str) or kind not in STUDY_KINDS:
        raise StudyInputError(f"kind: {kind!r} is not a study kind; allowed: {allowed}", source)
    model = STUDY_KINDS[kind]
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise StudyInputError(format_validation_error(exc, model), source) from None
    except RecursionError:
        raise StudyInputError("study nesting is too deep", source) from None


def load_study(path: str | Path) -> StudyCommon:
    """Read and validate a study file."""
    p = Path(path)
    source = str(path)
    if not p.is_file():
        raise StudyInputError("no such study file", source)
    size = p.stat().st_size
    if size > MAX_STUDY_BYTES:
        raise StudyInputError(f"file is {size} bytes; a study may be at most {MAX_STUDY_BYTES}",
                              source)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise StudyInputError(f"cannot read the file ({exc.strerror})", source) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise StudyInputError(f"not UTF-8 text (bad byte at offset {exc.start})", source) from None
    return parse_study_text(text, source)
