"""A small periodic design result written by the current code into a tmp folder, for tests that
need one and should not wait for the shipped periodic study (minutes).

The NLP's result is written as ``sailopt run`` writes it, without the 3-D verification that
``run`` adds after the solve: the tests using it read the design NLP's own record (orbits,
sensitivities)."""

from pathlib import Path

import yaml

from sailopt.config.loader import load_study
from sailopt.studies.registry import runner_for
from sailopt.studies.results import write_bundle


def small_periodic_result(base: Path, name: str) -> Path:
    """Solve ``SMALL_STUDY`` of tests/integration/test_design_periodic.py (two sails, bins 6, 8
    and 10 m/s, six wind directions; ≈ 15 s on one core) named ``name``, and write its result
    folder ``base / name``.

    Parameters
    ----------
    base : Path
        Folder (a tmp folder) to hold the study file and the result folder.
    name : str
        Study name, also the result folder's name.

    Returns
    -------
    Path
        The result folder, with sailopt's marker and result.json.
    """
    from tests.integration.test_design_periodic import SMALL_STUDY

    path = base / f"{name}.yaml"
    path.write_text(yaml.safe_dump(dict(SMALL_STUDY, name=name)))
    outcome = runner_for("design")(load_study(path), base_dir=base, quiet=True)
    assert outcome.bundle.result["status"] == "feasible", outcome.summary
    return write_bundle(base / name, outcome.bundle)
