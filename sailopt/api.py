"""sailopt's Python API: load a study, run it, or set up and solve its design problem in a notebook.

>>> import sailopt
>>> study = sailopt.load_study("studies/seed_1kw_design.yaml")
>>> problem = sailopt.DesignProblem.from_study(study)
>>> solution = problem.solve()
>>> solution.kpis["aep_kWh"]            # a float that knows its unit (``.unit``)
>>> solution.design.platform()          # the station as physics objects
>>> result = sailopt.run(study, out="results/my_design")   # what ``sailopt run`` does

Every number carries its unit: :class:`Quantity` is a ``float`` with a ``unit``;
:class:`Constraint` and :class:`Sensitivity` name theirs. The command line (:mod:`sailopt.cli`)
is a thin caller of :func:`run`.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .config.loader import load_study as _load_study_file
from .config.loader import parse_study_dict
from .config.studies import DesignStudy, ParetoStudy, StudyCommon
from .errors import StudyInputError
from .physics.dynamics import StationModel
from .physics.station import Design, ModelConstants, TiltTerms
from .problems import design as dn
from .problems.design import Site
from .studies.verification import VerificationReport, design_station

__all__ = ["Constraint", "Design", "DesignProblem", "DesignSolution", "ModelConstants",
           "Quantity", "Result", "Sensitivity", "Site", "StationModel", "TiltTerms",
           "VerificationReport", "check_execution_options", "design_station", "load_study",
           "run", "unit_of", "verify"]

# the unit of a figure from its name's suffix (sailopt's naming rule: units are part of names)
_SUFFIX_UNITS = (("_rad2_s2", "rad²/s²"), ("_Nm_rad", "N·m/rad"), ("_N_s_m", "N·s/m"),
                 ("_kg_m2", "kg·m²"), ("_kg_m3", "kg/m³"), ("_m_rad", "m/rad"),
                 ("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_N_m", "N/m"), ("_kWh", "kWh"),
                 ("_m2", "m²"), ("_deg", "deg"), ("_rad", "rad"), ("_kg", "kg"), ("_J", "J"),
                 ("_W", "W"), ("_N", "N"), ("_m", "m"), ("_s", "s"))
_UNITS_BY_NAME = {"cost_proxy": "cost units", "chosen_cost": "cost units"}


def unit_of(name: str) -> str:
    """The unit a sailopt figure's name states ("-" when it states none).

    Parameters
    ----------
    name : str
        A figure's name (its suffix states the unit, e.g. ``_kWh``, ``_N_m``).

    Returns
    -------
    str
        The unit.
    """
    if name in _UNITS_BY_NAME:
        return _UNITS_BY_NAME[name]
    return next((unit for suffix, unit in _SUFFIX_UNITS if name.endswith(suffix)), "-")


class Quantity(float):
    """A number with its unit: a ``float`` (arithmetic, formatting and comparisons as usual)
    with ``unit`` (str) and ``name``; ``repr`` shows the unit.

    Parameters
    ----------
    value : float
        The value in ``unit``.
    unit : str
        Its unit ("-" for a pure number).
    name : str, optional
        What it is.
    """

    unit: str
    name: str

    def __new__(cls, value: float, unit: str, name: str = ""):
        q = super().__new__(cls, value)
        q.unit, q.name = unit, name
        return q

    def __repr__(self) -> str:
        return f"{float(self)!r} {self.unit}"

    def __reduce__(self):
        return (Quantity, (float(self), self.unit, self.name))


def _with_units(values: Mapping[str, Any]) -> dict[str, Any]:
    """Floats (and lists of floats) as :class:`Quantity` with the unit their name states;
    counts, flags, text and records as they are."""
    out: dict[str, Any] = {}
    for name, v in values.items():
        unit = unit_of(name)
        if isinstance(v, bool | int) or v is None:  # counts and flags stay what they are
            out[name] = v
        elif isinstance(v, float):
            out[name] = Quantity(v, unit, name)
        elif isinstance(v, list) and v and all(isinstance(x, float) for x in v):
            out[name] = [Quantity(float(x), unit, name) for x in v]
        else:
            out[name] = v
    return out


@dataclass(frozen=True)
class Constraint:
    """One checked limit and whether it holds within its tolerance.

    Parameters
    ----------
    name : str
        The limit's name.
    value : float
        Its value, in ``unit``.
    lower, upper : float or None
        The bounds in ``unit``; None where unbounded.
    unit : str
        The unit.
    satisfied : bool
        Whether it holds within its tolerance.
    """

    name: str
    value: float
    lower: float | None
    upper: float | None
    unit: str
    satisfied: bool

    @classmethod
    def from_record(cls, c: Mapping) -> Constraint:
        """From a result.json constraint record.

        Parameters
        ----------
        c : Mapping
            The record (``name``, ``value``, ``lower``, ``upper``, ``unit``, ``satisfied``).

        Returns
        -------
        Constraint
            The constraint.
        """
        return cls(c["name"], c["value"], c.get("lower"), c.get("upper"), c.get("unit", "-"),
                   bool(c["satisfied"]))


@dataclass(frozen=True)
class Sensitivity:
    """d(objective)/d(limit) of an active constraint family, from the solver's multipliers.

    By the envelope theorem.

    Parameters
    ----------
    constraint : str
        The constraint family.
    d_objective_d_limit : float
        The derivative, in ``unit``.
    unit : str
        Objective unit per limit unit.
    """

    constraint: str
    d_objective_d_limit: float
    unit: str


@dataclass
class Result:
    """What a study run produced (:func:`run`).

    Parameters
    ----------
    study : StudyCommon
        The validated study.
    status : str
        "feasible" / "reproduced" when every check holds, else "infeasible" or
        "not_converged".
    ok : bool
        Every check held (the command line's exit code 0).
    failures : list of str
        What did not hold.
    summary : str
        The terminal summary.
    kpis : dict
        Key figures, numbers as :class:`Quantity` with the unit their names state.
    design : Design or dict or None
        Design studies: the :class:`Design`; other kinds: their design record (values with units
        as result.json stores them).
    constraints : list of Constraint
        The checked limits.
    sensitivities : list of Sensitivity
        d(objective)/d(limit) of the active families.
    record : dict
        The whole result.json content.
    tables : dict
        Name → (header, rows) of the CSV tables.
    path : Path or None
        The result folder, when it was written.
    """

    study: StudyCommon
    status: str
    ok: bool
    failures: list[str]
    summary: str
    kpis: dict[str, Any]
    design: Any
    constraints: list[Constraint]
    sensitivities: list[Sensitivity]
    record: dict
    tables: dict = field(default_factory=dict)
    path: Path | None = None


def load_study(study: str | Path | Mapping | StudyCommon) -> StudyCommon:
    """A validated study.

    Parameters
    ----------
    study : str, Path, Mapping or StudyCommon
        A YAML study file, the study as a mapping (as the YAML would give it), or an already
        validated study (returned as it is).

    Returns
    -------
    StudyCommon
        The typed study (its ``kind`` picks the class).

    Raises
    ------
    StudyInputError
        Naming the field, the value given and what is allowed.
    """
    if isinstance(study, StudyCommon):
        return study
    if isinstance(study, Mapping):
        return parse_study_dict(dict(study), "<study>")
    return _load_study_file(study)


def _result_of(study, outcome, path: Path | None) -> Result:
    from .studies.design import model_constants

    rec = outcome.bundle.result
    design: Any = rec.get("design")
    if study.kind == "design" and isinstance(design, Mapping):
        design = Design.from_values(design, constants=model_constants(study))
    return Result(
        study=study, status=str(rec.get("status")), ok=outcome.ok,
        failures=list(outcome.failures), summary=outcome.summary,
        kpis=_with_units(rec.get("kpis", {})), design=design,
        constraints=[Constraint.from_record(c) for c in rec.get("constraints", [])],
        sensitivities=[Sensitivity(s["constraint"], s["d_objective_d_limit"], s["unit"])
                       for s in rec.get("sensitivities", [])],
        record=rec, tables=dict(outcome.bundle.tables), path=path)


def check_execution_options(workers: int | None, scheduler: str | None) -> None:
    """Refuse a worker count below 1 and workers given together with a scheduler.

    Parameters
    ----------
    workers : int, optional
        Local Dask workers asked for.
    scheduler : str, optional
        Dask scheduler address asked for.

    Raises
    ------
    StudyInputError
        Naming the option.
    """
    if workers is not None and workers < 1:
        raise StudyInputError(f"--workers: must be at least 1, got {workers}")
    if workers is not None and scheduler:
        raise StudyInputError("--workers and --scheduler: give one of them, not both")


def _report_tables(bundle) -> dict:
    """The bundle's certified tables and its search log (``log/<name>`` keys): the report shows
    the starts' basins from the log, saying it is not certified."""
    return bundle.tables | {f"log/{name}": table for name, table in bundle.log.items()}


def run(study: str | Path | Mapping | StudyCommon, out: str | Path | None = None, *,
        study_path: str | Path | None = None, quiet: bool = True, resume: bool = False,
        workers: int | None = None, scheduler: str | None = None,
        out_option: str = "out") -> Result:
    """Run a study: its runner, then (with ``out``) its reports and the result folder written
    atomically (a folder sailopt did not write is refused; one writer per folder).

    Parameters
    ----------
    study : str, Path, Mapping or StudyCommon
        What :func:`load_study` takes.
    out : str or Path, optional
        The result folder; None runs without writing anything.
    study_path : str or Path, optional
        The study file, when ``study`` is not one: relative paths in it start from its folder,
        and a result folder may not contain it.
    quiet : bool
        No progress output.
    resume : bool
        Reuse the stored points of an earlier run in ``out``.
    workers : int, optional
        Run a multi-point study's points on a local Dask cluster of this many workers.
    scheduler : str, optional
        Or on an existing Dask scheduler at this address.
    out_option : str
        How ``out`` is named in error messages (the command line passes "--out").

    Returns
    -------
    Result
        ``ok`` False (the command line's exit 1) when a check failed; the result is still
        written and says why.
    """
    from .studies.ownership import OutputLock, check_output_folder
    from .studies.points import Execution
    from .studies.registry import runner_for, study_dir
    from .studies.results import run_info, write_bundle

    check_execution_options(workers, scheduler)
    if study_path is None and isinstance(study, str | Path):
        study_path = study
    study = load_study(study)
    base_dir = study_dir(study_path) if study_path is not None else None
    runner = runner_for(study.kind)
    if out is None:
        ex = Execution(workers=workers, scheduler=scheduler, quiet=quiet)
        outcome = runner(study, base_dir=base_dir, quiet=quiet, execution=ex)
        return _result_of(study, outcome, None)
    # an unusable or foreign output folder is refused before the study runs, not after
    target = check_output_folder(out, option=out_option, study_path=study_path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StudyInputError(f"cannot use {str(target)!r} ({exc.strerror})", out_option) \
            from None
    with OutputLock(target):
        ex = Execution(out_dir=target, resume=resume, workers=workers, scheduler=scheduler,
                       quiet=quiet)
        t0 = time.perf_counter()
        outcome = runner(study, base_dir=base_dir, quiet=quiet, execution=ex)
        outcome.bundle.result["run"] = run_info(time.perf_counter() - t0) | outcome.run_notes
        from .reports.document import report_files

        outcome.bundle.files.update(report_files(outcome.bundle.result,
                                                 _report_tables(outcome.bundle)))
        written = write_bundle(target, outcome.bundle)
        if study.kind in ("design", "pareto") and outcome.bundle.result.get("status") == "feasible" \
                and study.verification != "none":
            # a design is done when it holds in the consistent 3-D model: the written result is
            # run there (its own control), and the record, report and status say how it held
            _verify_in_3d(outcome, written, quiet, ex)
            outcome.bundle.files.update(report_files(outcome.bundle.result,
                                                     _report_tables(outcome.bundle)))
            written = write_bundle(target, outcome.bundle)
    return _result_of(study, outcome, written)


def _verify_in_3d(outcome, result_dir: Path, quiet: bool, execution) -> None:
    from .studies.points import Execution
    from .studies.verification import (
        TABLE_HEADER,
        summary_lines,
        verification_record,
        verify,
    )

    quick = outcome.bundle.result["study"]["verification"] == "steady"
    if not quiet:  # the runs' count follows as run_points' bar
        sys.stderr.write("  3-D verification: a settled steady run per bin"
                         + ("" if quick else ", the NTM and EOG runs") + "\n")
        sys.stderr.flush()
    report = verify(result_dir, quick=quick,
                    execution=Execution(workers=execution.workers, scheduler=execution.scheduler,
                                        quiet=quiet))
    rec = outcome.bundle.result
    rec["verification"] = verification_record(report)
    outcome.bundle.tables["verification_bins"] = (TABLE_HEADER, report.table_rows())
    outcome.summary = "\n".join([outcome.summary, *summary_lines(report)])
    if not report.holds:
        rec["status"] = "does_not_hold_in_3d"
        outcome.ok = False
        outcome.failures.extend(f"3-D verification: {r}" for r in report.verdict.reasons)


@dataclass
class DesignSolution:
    """A solved design problem (:meth:`DesignProblem.solve`).

    Parameters
    ----------
    ok : bool
        IPOPT converged (status "optimal").
    status : str
        "optimal", "infeasible" or "not_converged".
    return_status : str
        IPOPT's own status.
    design : Design
        The design found (SI).
    kpis : dict
        Key figures as :class:`Quantity`: ``aep_J``, ``aep_kWh``, ``cost_proxy`` (cost units),
        ``peak_leg_force_N``, ``power_per_bin_W``, ``moving_mass_kg``, ``period_s``,
        ``mass_centre_height_m``, ``tilt_pivot_height_m``, ``rest_tilt_frequency_rad_s``,
        ``planform_area_total_m2``, ``breakdown_angle_deg``.
    constraints : list of Constraint
        Every row family at its worst row.
    sensitivities : list of Sensitivity
        Of the active families, largest first.
    by_n_sails : dict
        n_sails → that count's solve (:class:`sailopt.problems.design.DesignSolution`).
    raw : sailopt.problems.design.DesignSolution
        The kept solve itself (variables by name, rows, outputs, stages, starts).
    """

    ok: bool
    status: str
    return_status: str
    design: Design
    kpis: dict[str, Any]
    constraints: list[Constraint]
    sensitivities: list[Sensitivity]
    by_n_sails: dict[int, dn.DesignSolution]
    raw: dn.DesignSolution


class DesignProblem:
    """The design NLP of a ``design`` (or ``pareto``) study, ready to solve.

    Parameters
    ----------
    study : DesignStudy or ParetoStudy
        The validated study (:func:`load_study`).

    Attributes
    ----------
    study : DesignStudy or ParetoStudy
        The study.
    specs : list of sailopt.problems.design.DesignSpec
        One NLP structure per allowed sail count.
    site : Site
        The site parameter (ρ kg/m³, wind distribution, survival wind m/s, load factor,
        actuator rate 1/s).
    limits : dict
        Limit name → value (SI).
    bounds : dict
        Variable name → (lower, upper) (SI).
    start : dict
        The start design, design-value name → value (SI).
    constants : ModelConstants
        The model's numbers that are not design variables.
    """

    def __init__(self, study: DesignStudy | ParetoStudy):
        from .studies.design import model_constants, problem_inputs

        if study.kind not in ("design", "pareto"):
            raise StudyInputError(f"kind: a design problem needs a 'design' or 'pareto' study, "
                                  f"got {study.kind!r}")
        self.study = study
        self.specs, self.site, self.limits, self.bounds, self.start = problem_inputs(study)
        self.constants = model_constants(study)

    @classmethod
    def from_study(cls, study: str | Path | Mapping | StudyCommon) -> DesignProblem:
        """The problem of a study.

        Parameters
        ----------
        study : str, Path, Mapping or StudyCommon
            What :func:`load_study` takes: a design or Pareto study.

        Returns
        -------
        DesignProblem
            The problem, built (not solved).
        """
        return cls(load_study(study))

    def solve(self, n_starts: int | None = None) -> DesignSolution:
        """Solve for every allowed sail count from ``n_starts`` start designs each and keep the
        best converged end, as ``sailopt run`` does.

        Parameters
        ----------
        n_starts : int, optional
            Start designs per sail count (default: the study's ``n_starts``), drawn as the
            study's ``start_sampling`` says (seeded by its ``start_seed``).

        Returns
        -------
        DesignSolution
            The best converged solve, or, when none converged, the least violated one
            (``ok`` False).
        """
        from .studies import design_orbits as do
        from .studies.design import solution_constraints, solution_kpis

        n = self.study.n_starts if n_starts is None else n_starts
        best, sols = dn.best_over_sail_counts(self.specs, self.site, self.limits, self.bounds,
                                              self.start, n_starts=n,
                                              start_sampling=self.study.start_sampling,
                                              seed=self.study.start_seed)
        shown = best or min(sols, key=lambda s: sum(e for _, e in s.violations()))
        spec = self.specs[[s.n_sails for s in sols].index(shown.n_sails)]
        return DesignSolution(
            ok=shown.ok, status=shown.status, return_status=shown.return_status,
            design=shown.design(self.constants),
            kpis=_with_units(solution_kpis(shown, spec)),
            constraints=[Constraint.from_record(c) for c in solution_constraints(shown, spec)],
            sensitivities=[Sensitivity(s["constraint"], s["d_objective_d_limit"], s["unit"])
                           for s in do.folded_sensitivities(shown.sensitivities)],
            by_n_sails={s.n_sails: s for s in sols}, raw=shown)

    def __repr__(self) -> str:
        counts = ", ".join(str(s.n_sails) for s in self.specs)
        return (f"DesignProblem({self.study.name!r}, {self.specs[0].power_model}, n_sails "
                f"{counts}, {self.specs[0].n_bins} wind bins)")


def verify(result_dir: str | Path, *, quick: bool = False, point: int | None = None,
           workers: int | None = None, **options) -> VerificationReport:
    """Verify a design or Pareto result in the consistent 3-D model (= ``sailopt verify``).

    Per bin a settled steady run with the design's own control, and unless ``quick`` the IEC NTM
    and EOG runs. Writes nothing.

    Parameters
    ----------
    result_dir : str or Path
        The design or Pareto result folder.
    quick : bool, optional
        Steady runs only.
    point : int, optional
        A Pareto point's index (default the chosen design).
    workers : int, optional
        Run on a local Dask cluster of this many workers.
    **options
        Go to :func:`sailopt.studies.verification.verify`.

    Returns
    -------
    VerificationReport
        ``.holds``, ``.verdict.reasons``, ``.to_dict()``.
    """
    from .studies.points import Execution
    from .studies.verification import verify as _verify

    return _verify(result_dir, quick=quick, point=point,
                   execution=Execution(quiet=True, workers=workers), **options)
