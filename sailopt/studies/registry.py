"""Which function runs which study kind. Each runner takes the validated config and the study
file's folder (for relative paths) and returns a :class:`StudyOutcome`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .results import ResultBundle


@dataclass
class StudyOutcome:
    """What a study produced: the files to write, a short text summary for the terminal, and
    whether every check held (``ok`` False → exit code 1, the result is still written and says why)."""

    bundle: ResultBundle
    summary: str
    ok: bool
    failures: list[str] = field(default_factory=list)
    run_notes: dict = field(default_factory=dict)  # goes to result.json's varying "run" block


Runner = Callable[..., StudyOutcome]
_RUNNERS: dict[str, Runner] = {}


def register(kind: str):
    def deco(fn: Runner) -> Runner:
        _RUNNERS[kind] = fn
        return fn

    return deco


def runner_for(kind: str) -> Runner:
    from . import control, design, pareto, seed_reproduction, simulate, sizing  # noqa: F401  (register runners)

    return _RUNNERS[kind]


def study_dir(path: str | Path) -> Path:
    return Path(path).resolve().parent
