"""Which function runs which study kind: an explicit table. Each runner takes the validated config
and the study file's folder (for relative paths) and returns a :class:`~.outcome.StudyOutcome`.
The registry imports the study modules; no study module imports the registry."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from .control import run_control
from .design import run_design
from .outcome import StudyOutcome
from .pareto import run_pareto
from .seed_reproduction import run_seed_reproduction
from .simulate import run_simulate
from .sizing import run_sizing

Runner = Callable[..., StudyOutcome]
RUNNERS: dict[str, Runner] = {
    "sizing": run_sizing,
    "seed_reproduction": run_seed_reproduction,
    "simulate": run_simulate,
    "control": run_control,
    "design": run_design,
    "pareto": run_pareto,
}


def runner_for(kind: str) -> Runner:
    return RUNNERS[kind]


def study_dir(path: str | Path) -> Path:
    return Path(path).resolve().parent
