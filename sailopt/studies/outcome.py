"""What a study runner returns. Its own module so that the study modules import it without
importing the registry, which imports them (no import circle)."""

from __future__ import annotations

from dataclasses import dataclass, field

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
