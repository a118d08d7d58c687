"""Load a study file safely: bounded size, strict UTF-8, a YAML safe loader (no Python tags) that
refuses a key given twice and reads YAML 1.2 numbers, a node budget against alias bombs, then typed
validation, including the files the study names (its polar file). Every failure is a
:class:`StudyInputError`, one line per problem, that names the field and never repeats more of a
file than a short, sanitised value."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..errors import StudyInputError
from .base import format_validation_error, sanitised, shown_value
from .station import POLAR_BASE_DIR
from .studies import STUDY_KINDS, StudyCommon

MAX_STUDY_BYTES = 1_000_000
MAX_NODES = 200_000

# YAML 1.2 (core schema) floats that PyYAML's YAML 1.1 rules leave as text: an exponent without a
# dot or without a sign (1e9, 1.0e9, -2E-3). Integers stay integers.
YAML12_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")


class StudyLoader(yaml.SafeLoader):
    """PyYAML's safe loader plus: a key given twice in one mapping (at any level) is recorded
    with both line numbers in :attr:`duplicates`, and YAML 1.2 exponent floats are floats."""

    def __init__(self, stream):
        super().__init__(stream)
        self.duplicates: list[str] = []
        self._paths: dict[int, str] = {}

    def compose_document(self):
        node = super().compose_document()
        self._label(node)
        return node

    def _label(self, root) -> None:
        """Field path of every mapping node (first path reached; aliased nodes once)."""
        stack = [(root, "")]
        while stack:
            node, path = stack.pop()
            if id(node) in self._paths:
                continue
            self._paths[id(node)] = path
            if isinstance(node, yaml.MappingNode):
                for key_node, value_node in node.value:
                    name = key_node.value if isinstance(key_node, yaml.ScalarNode) else "?"
                    stack.append((value_node, f"{path}.{name}" if path else str(name)))
            elif isinstance(node, yaml.SequenceNode):
                stack.extend((item, f"{path}[{i}]") for i, item in enumerate(node.value))

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen: dict[Any, int] = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge" or not isinstance(
                        key_node, yaml.ScalarNode):
                    continue  # merged keys may be overridden; collection keys are refused later
                key = self.construct_object(key_node, deep=True)
                line = key_node.start_mark.line + 1
                try:
                    first = seen.get(key)
                    if first is None:
                        seen[key] = line
                        continue
                except TypeError:  # an unhashable key: the base constructor refuses it
                    continue
                parent = self._paths.get(id(node), "")
                where = f"{parent}.{sanitised(key)}" if parent else sanitised(key)
                self.duplicates.append(f"{where}: key given twice, at line {first} and at line "
                                       f"{line}; give it once")
        return super().construct_mapping(node, deep=deep)


StudyLoader.add_implicit_resolver("tag:yaml.org,2002:float", YAML12_EXPONENT_FLOAT,
                                  list("-+0123456789."))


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


def load_yaml(text: str, source: str = "<study>") -> Any:
    """The YAML text as Python data, through :class:`StudyLoader`; duplicate keys and YAML errors
    are a :class:`StudyInputError`."""
    loader = None
    try:
        loader = StudyLoader(text)  # the reader checks the characters here already
        data = loader.get_single_data()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or (str(exc).splitlines() or [""])[0]
        raise StudyInputError(f"not valid YAML{where}: {sanitised(problem, 80)}", source) \
            from None
    except RecursionError:
        raise StudyInputError("YAML nesting is too deep", source) from None
    finally:
        if loader is not None:
            loader.dispose()
    if loader.duplicates:
        raise StudyInputError(loader.duplicates, source)
    return data


def parse_study_text(text: str, source: str = "<study>",
                     base_dir: str | Path | None = None) -> StudyCommon:
    """Validate the YAML text of a study and return its typed config; ``base_dir`` as in
    :func:`parse_study_dict`."""
    return parse_study_dict(load_yaml(text, source), source, base_dir)


def parse_study_dict(data: Any, source: str = "<study>",
                     base_dir: str | Path | None = None) -> StudyCommon:
    """Validate study data (a mapping) and return its typed config. With ``base_dir`` (the folder
    that relative paths in the study start from, ``"."`` for the current folder), the files the
    study names are read and checked too, as ``run`` would read them; without it only the data
    is checked (a study re-read from a result or a point, whose files belong to its run)."""
    if not isinstance(data, dict):
        raise StudyInputError(
            f"the study must be a mapping of keys to values, got {type(data).__name__}", source
        )
    _count_nodes(data, [MAX_NODES])
    bad_keys = [k for k in data if not isinstance(k, str)]
    if bad_keys:
        raise StudyInputError(f"top-level keys must be text, got {shown_value(bad_keys[0])}",
                              source)
    kind = data.get("kind")
    allowed = ", ".join(sorted(STUDY_KINDS))
    if kind is None:
        raise StudyInputError(f"kind: missing required key; allowed kinds: {allowed}", source)
    if not isinstance(kind, str) or kind not in STUDY_KINDS:
        raise StudyInputError(f"kind: {shown_value(kind)} is not a study kind; allowed: {allowed}",
                              source)
    model = STUDY_KINDS[kind]
    context = None if base_dir is None else {POLAR_BASE_DIR: Path(base_dir)}
    try:
        return model.model_validate(data, context=context)
    except ValidationError as exc:
        raise StudyInputError(format_validation_error(exc, model), source) from None
    except RecursionError:
        raise StudyInputError("study nesting is too deep", source) from None


def load_study(path: str | Path) -> StudyCommon:
    """Read and validate a study file, and the files it names (relative to its folder)."""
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
    return parse_study_text(text, source, base_dir=p.resolve().parent)
