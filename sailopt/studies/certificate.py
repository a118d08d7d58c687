"""``sailopt check RESULT_DIR``: recompute, never trust. Every figure of result.json and every
CSV cell is recomputed and compared (:mod:`.recompute`): the cheap deterministic kinds (sizing,
seed_reproduction, simulate, control) are re-run from the stored study; a design result is
rebuilt from its stored design values (:mod:`.design_rebuild`) and a Pareto result from its
stored points (:mod:`.stored_points`), every figure recomputed by the code ``sailopt run`` uses,
and each optimum re-solved to show it is a KKT point of the current model. On top, independent
checks: the design re-evaluated with plain numpy on a denser grid, the 6-DOF model at rest,
periodic orbits re-simulated, every hardware limit with its margin, the physics audit.
The folder's own shape (exactly the files the result writes, the search log, the provenance) is
checked by :mod:`.certificate_files`.
Exit 0 only if every check holds; 1 if any fails (a figure that cannot be recomputed fails);
2 if the folder is not a result."""

from __future__ import annotations

import math
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from ..config.loader import parse_study_dict
from ..errors import SailoptError
from ..physics.platform import (
    SingularPoseError,
    condition_number,
    leg_forces_N,
    leg_lengths_m,
    tilt_pose,
)
from ..physics.station import Design
from . import build
from .certificate_files import failed, file_set_checks, log_checks, provenance_checks, report_files
from .ownership import MARKER_NAME
from .recompute import (
    REL_TOL,
    Check,
    compare_bundle,
    json_form,
    non_finite_paths,
    read_result_folder,
    table_differences,
    tree_differences,
)
from .results import LOG_FOLDER

KINDS = ("sizing", "seed_reproduction", "simulate", "control", "design", "pareto")
RERUN_KINDS = ("sizing", "seed_reproduction", "simulate", "control")
"""Kinds whose run is deterministic and takes seconds: the certificate runs them again."""


def _limit(name, value, upper=None, lower=None, unit="", note="", rel_tol=1e-6) -> Check:
    """A limit check with the solvers' relative tolerance (a binding limit is met, not broken)."""
    ok = math.isfinite(value) and (upper is None or value <= upper + rel_tol * max(1, abs(upper))
                                   ) and (lower is None
                                          or value >= lower - rel_tol * max(1, abs(lower)))
    return Check(name, float(value), upper if upper is not None else lower, unit, bool(ok), note)


def _reproduced(name, fresh, recorded, unit="", tol=REL_TOL) -> Check:
    err = abs(fresh - recorded) / max(abs(recorded), 1e-12)
    return Check(f"{name} reproduced", err, tol, "relative", bool(err <= tol),
                 f"recorded {recorded:.6g} {unit}, recomputed {fresh:.6g} {unit}")


def _number(record: dict, name: str, where: str) -> float:
    value = record.get(name) if isinstance(record, dict) else None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{where}.{name} is not a finite number")
    return float(value)


@dataclass(frozen=True)
class SizedSails:
    """One design wind speed's sails of a sizing result (an entry of ``design.sails_by_speed``),
    read once by name and typed, so the checks below use attributes, never string keys."""

    wind_speed_m_s: float
    n_sails: int
    outer_diameter_m: float
    inner_diameter_m: float
    section_height_m: float
    seed_area_m2: float

    @classmethod
    def from_record(cls, record: dict, where: str) -> SizedSails:
        """The entry ``record`` (``where`` names it in an error); a missing or non-finite field
        raises ValueError (the certificate's one failing line)."""
        values = {f.name: _number(record, f.name, where) for f in fields(cls)}
        if values["n_sails"] != int(values["n_sails"]) or values["n_sails"] < 1:
            raise ValueError(f"{where}.n_sails is not a positive integer")
        return cls(**(values | {"n_sails": int(values["n_sails"])}))


@dataclass(frozen=True)
class FrontEntry:
    """One point of a Pareto result's ``front`` as result.json records it (a failed point has
    no figures: its AEP, cost and peak force are None)."""

    epsilon: float
    n_sails: int
    label: str
    status: str
    return_status: str
    aep_J: float | None
    cost: float | None
    peak_leg_force_N: float | None

    @classmethod
    def from_record(cls, record: dict) -> FrontEntry:
        """The entry ``record``; a missing field raises KeyError, named by the certificate."""
        return cls(**{f.name: record[f.name] for f in fields(cls)})

    @property
    def ok(self) -> bool:
        return self.status == "optimal"


def _check_sizing(result: dict, study) -> list[Check]:
    """Dense re-check: twice the wind directions and tilts of the study, every case's loads."""
    from .sizing import reference_area_m2, wrench

    geom = build.platform_geometry(study.platform)
    pf, wb = study.platform, study.working_body
    proportions = build.sail_proportions(study.sail)
    model = build.aero_model(study.aero, proportions.breakdown_angle_rad,
                             proportions.aspect_ratio, None)
    rho = build.air_density_kg_m3(study.site)
    beta = max(math.radians(study.loads.tilt_deg), proportions.breakdown_angle_rad)
    n_a, n_t = 2 * study.loads.n_wind_directions, 2 * study.loads.n_tilts
    aero_h = wb.aero_centre_height_m or wb.mast_length_m
    from ..physics import sail as sailmod

    worst_f, worst_k, lmin, lmax, singular = 0.0, 0.0, math.inf, -math.inf, 0
    cases = [SizedSails.from_record(rec, f"design.sails_by_speed[{i}]")
             for i, rec in enumerate(result["design"]["sails_by_speed"])]
    for case in cases:
        sail = sailmod.TorusSail(case.outer_diameter_m, case.inner_diameter_m,
                                 case.section_height_m, crest_position=study.sail.crest_position)
        split = sailmod.SailSplit(case.n_sails, sail, study.sail.area_kind,
                                  case.seed_area_m2 / case.n_sails, case.seed_area_m2)
        area = reference_area_m2(model.reference_area_kind, split, case.seed_area_m2)
        for k in range(n_a):
            alpha = 2 * math.pi * k / n_a
            for j in range(n_t + 1):
                phi = beta * j / n_t
                p, R = tilt_pose(geom, alpha, phi, wb.mass_centre_height_m)
                w = wrench(study, model, area, rho, case.wind_speed_m_s, alpha, phi, R,
                           aero_h)[0]
                L = leg_lengths_m(geom, p, R)
                lmin, lmax = min(lmin, float(L.min())), max(lmax, float(L.max()))
                worst_k = max(worst_k, condition_number(geom, p, R))
                try:
                    worst_f = max(worst_f, float(np.abs(leg_forces_N(geom, p, R, w)).max()))
                except SingularPoseError:
                    singular += 1
    recorded = _number(result["kpis"], "max_leg_force_N", "kpis")
    return [
        _limit(f"leg force on a {n_a}×{n_t + 1} grid", worst_f, upper=pf.leg_force_rating_N,
               unit="N", note=f"study grid recorded {recorded:.6g} N"),
        _limit("condition number", worst_k, upper=pf.condition_number_max),
        _limit("shortest leg", lmin, lower=pf.leg_length_min_m, unit="m"),
        _limit("longest leg", lmax, upper=pf.leg_length_max_m, unit="m"),
        _limit("singular poses", singular, upper=0),
        Check("dense grid not below the study's worst force", worst_f, recorded, "N",
              worst_f >= recorded * (1 - REL_TOL)),
    ]


def _check_design(result: dict, study, tables: dict) -> list[Check]:
    """Design results: platform kinematics at the optimum on a 4× denser grid of wind
    directions and five tilts per side (numpy, physics.platform), κ by SVD, the AEP re-integrated
    from the recorded power per bin by the IEC method of bins, every bin's power below its
    drag-device bound."""
    from ..physics import platform as pf
    from ..physics import wind
    from .design import model_constants

    design = Design.from_values(result["design"], constants=model_constants(study))
    lim = study.limits
    geom = pf.PlatformGeometry.octahedral(design.upper_side_m, design.lower_side_m,
                                          design.platform_height_m)
    stability, pivot = _check_rest(result, study, design)
    n_alpha = 4 * study.n_wind_directions
    lmin, lmax, kmax = math.inf, -math.inf, 0.0
    beta = math.radians(lim.tilt_deg)
    for k in range(n_alpha):
        alpha = 2 * math.pi * k / n_alpha
        for j in range(-5, 6):
            p, R = pf.tilt_pose(geom, alpha, beta * j / 5, pivot)
            L = pf.leg_lengths_m(geom, p, R)
            lmin, lmax = min(lmin, float(L.min())), max(lmax, float(L.max()))
            kmax = max(kmax, pf.condition_number(geom, p, R))
    checks = stability + [
        _limit(f"condition number on {n_alpha}×11 poses (SVD)", kmax,
               upper=lim.condition_number_max),
        _limit(f"shortest leg on {n_alpha}×11 poses", lmin, lower=lim.leg_length_min_m, unit="m"),
        _limit(f"longest leg on {n_alpha}×11 poses", lmax, upper=lim.leg_length_max_m, unit="m"),
    ]
    if design.leg_length_closed_m is not None:
        closed, opened = design.leg_length_closed_m, design.leg_length_open_m
        checks += [
            _limit(f"shortest leg on {n_alpha}×11 poses within the cylinder's closed length",
                   lmin, lower=closed, unit="m"),
            _limit(f"longest leg on {n_alpha}×11 poses within the cylinder's open length", lmax,
                   upper=opened, unit="m"),
            _limit("cylinder stroke: 2 × closed − open length ≥ dead length",
                   2 * closed - opened, lower=lim.cylinder_dead_length_m, unit="m")]
    h, rows = tables["power_per_bin"]
    col = {name: [float(r[i]) for r in rows] for i, name in enumerate(h)}
    for v, pw, bound in zip(col["wind_speed_m_s"], col["power_W"], col["drag_bound_W"],
                            strict=True):
        checks.append(_limit(f"bin {v:g} m/s power within the drag-device bound", pw,
                             upper=bound * (1 + 1e-9), unit="W"))
    aep = float(wind.aep_method_of_bins_J(col["wind_speed_m_s"], col["power_W"],
                                          build.site_cdf(study.site)))
    # power_per_bin is the design's own (nominal) schedule; a robust design's aep_J is its
    # objective over the scenarios (expected or worst case), its nominal AEP is aep_nominal_J
    if study.aerodynamics.objective == "nominal":
        checks.append(_reproduced("AEP from the power per bin", aep,
                                  _number(result["kpis"], "aep_J", "kpis"), "J"))
    else:
        checks.append(_reproduced("nominal AEP from the power per bin", aep,
                                  _number(result["kpis"], "aep_nominal_J", "kpis"), "J"))
    if study.power_model == "periodic":
        checks += _check_orbits(result, study, design)
    return checks


def _check_rest(result: dict, study, design: Design) -> tuple[list[Check], float]:
    """The design as the 12-state model at rest (studies/design_full_model): every eigenvalue of
    M⁻¹K positive, the tilt mode's within the study's frequency limit, the wind-plane pair
    decoupled (the reduced models' premise) and the recorded pivot reproduced. Returns the
    checks and the recomputed pivot height (m), about which the poses are sampled."""
    from .design_full_model import rest_stability, rest_tilt_mode

    rest = rest_stability(design)
    mode, coupling = rest_tilt_mode(design)
    lam_min = min(rest["eigenvalues_rad2_s2"])
    floor = study.limits.rest_tilt_frequency_min_rad_s ** 2
    checks = [
        Check("6-DOF model at rest: smallest eigenvalue of M⁻¹K (stable if > 0)", lam_min, 0.0,
              "rad²/s²", bool(lam_min > 0.0)),
        _limit("6-DOF model at rest: tilt mode eigenvalue within the frequency limit",
               mode.eigenvalue_rad2_s2, lower=floor, unit="rad²/s²"),
        _limit("wind-plane pair (translation, tilt) decoupled from the other directions",
               coupling, upper=1e-9, unit="relative"),
        _reproduced("tilt pivot height", mode.pivot_height_m,
                    _number(result["kpis"], "tilt_pivot_height_m", "kpis"), "m")]
    return checks, mode.pivot_height_m


def _check_orbits(result: dict, study, design: Design) -> list[Check]:
    """Every recorded orbit re-simulated, with its Floquet multipliers (studies/orbit_check)."""
    from . import orbit_check

    orbits = result.get("orbits")
    if not isinstance(orbits, list) or len(orbits) != len(study.bins.speeds()):
        return [Check("one recorded orbit per wind bin", float(len(orbits or [])),
                      float(len(study.bins.speeds())), "-", False)]
    terms = orbit_check.tilt_terms(design, study.n_wind_directions)
    rho = build.air_density_kg_m3(study.site)
    checks = [_limit("largest tilt leg rate over every wind direction within G",
                     terms.leg_rate_max_m_rad, upper=design.leg_rate_max_m_rad, unit="m/rad")]
    for orbit in orbits:
        for name, value, limit, unit, ok in orbit_check.check_orbit(
                orbit, terms, design, study.limits.spring_stroke_m, rho,
                math.radians(study.limits.tilt_deg)):
            checks.append(Check(name, value, limit, unit, ok))
    return checks


def _check_pareto(result: dict) -> list[Check]:
    """Pareto results: every point's recorded status, and the dominance labels recomputed from
    the recorded objectives."""
    from ..problems.pareto import FrontPoint, mark_front

    front = [FrontEntry.from_record(p) for p in result["front"]]
    pts = [FrontPoint(p.epsilon, p.n_sails, p.status, p.return_status, p.aep_J or 0.0,
                      p.cost or 0.0, p.peak_leg_force_N or 0.0, 0, False, [], [], [], {})
           for p in front]
    labels = mark_front(pts)
    checks = [Check("dominance labels recomputed", float(sum(a != p.label for a, p in
                                                            zip(labels, front, strict=True))),
                    0.0, "points", labels == [p.label for p in front])]
    for p in front:
        if p.ok:
            checks.append(_limit(f"point ε = {p.epsilon:.6g}: cost within its budget",
                                 p.cost, upper=p.epsilon * (1 + 1e-6)))
    checks.append(Check("no failed point", float(sum(not p.ok for p in front)), 0.0, "points",
                        all(p.ok for p in front)))
    return checks


def _audit_checks(result: dict, study) -> list[Check]:
    """Re-run the audit of every figure sailopt claims (the seeds' own figures stay flagged in the
    result and are not sailopt's claims)."""
    from ..problems.audit import audit_power

    rho = build.air_density_kg_m3(study.site)
    out = []
    for ln in result.get("audit", {}).get("lines", []):
        if ln["source"].startswith("seed"):
            continue
        drag = {} if ln["drag_coefficient"] is None else {ln["area_name"]: ln["drag_coefficient"]}
        redo = audit_power(ln["figure"], ln["source"], ln["power_W"], ln["wind_speed_m_s"], rho,
                           {ln["area_name"]: ln["area_m2"]}, drag)[0]
        bound = min(x for x in (redo.betz_limit, redo.drag_bound) if x is not None)
        out.append(Check(f"audit: {ln['figure']} on {ln['area_name']}", redo.power_coefficient,
                         bound, "-", not redo.flags))
    return out


ReportNames = Callable[[dict, dict], set[str]]
"""(result, tables) → the report and figure file names the result must have."""


def certify(result_dir: str | Path, report_names: ReportNames | None = None
            ) -> tuple[list[Check], dict]:
    """Every check of a result folder. ``report_names(result, tables)``: the report and
    figure files the result must have (default: report.md, report.html and the figures
    report.md shows). Raises
    :class:`~sailopt.errors.StudyInputError` (exit 2) only for a folder that is not a result."""
    d, result = read_result_folder(result_dir)
    bad = non_finite_paths(result)
    if bad:
        return [failed(f"result.json: {p} is not a finite number") for p in bad], result
    kind = result.get("kind")
    if kind not in KINDS:
        return [failed(f"result.json: kind {str(kind)[:40]!r} is not a study kind "
                      f"({', '.join(KINDS)})")], result
    try:
        study = parse_study_dict(result["study"], "result.json study")
    except SailoptError as exc:
        return [failed(f"result.json: study is not a valid study "
                      f"({str(exc).splitlines()[0][:80]})")], result
    except (KeyError, TypeError, ValueError):
        return [failed("result.json: study is missing or not a mapping")], result
    if study.kind != kind:
        return [failed(f"result.json: kind {kind!r} but the stored study is a {study.kind!r} "
                      "study")], result
    try:
        checks = _certify_kind(d, result, study, kind, report_names)
    except Exception as exc:  # noqa: BLE001 - whatever cannot be recomputed fails, one line
        text = str(exc).splitlines()[0][:100] if str(exc) else ""
        checks = [failed(f"cannot recompute the {kind} result: {type(exc).__name__}"
                        + (f": {text}" if text else ""))]
    return checks, result


def _certify_kind(d: Path, result: dict, study, kind: str,
                  report_names: ReportNames | None) -> list[Check]:
    checks = [Check("recorded status", 0.0, None, "-",
                    result.get("status") in ("feasible", "reproduced"),
                    f"status {result.get('status')!r}")]
    points_dir = d / "points"
    records: dict = {}
    if points_dir.exists():
        if points_dir.is_symlink() or not points_dir.is_dir():
            checks.append(failed("points: not a folder"))
        else:
            from .stored_points import sealed_points

            records, sealed = sealed_points(points_dir)
            checks += sealed
    fresh, recompute_checks = _recompute(d, result, study, kind, records)
    checks += recompute_checks
    if fresh is None:
        return checks
    checks += compare_bundle(fresh.bundle, result, d, skip=_skipped(kind),
                             skip_tables=_skipped_tables(kind))
    n_points = len(study.pareto.values()) * len(set(study.n_sails)) if kind == "pareto" \
        else None
    checks += provenance_checks(result, n_points)
    status = str(result.get("solver", {}).get("status", ""))
    checks.append(Check("solver status", 0.0, None, "-",
                        status in ("success", "Solve_Succeeded", "Solved_To_Acceptable_Level")
                        or status.startswith("not appl"), status))
    checks += [Check(f"recorded constraint: {c['name']}", c["value"], c["upper"] if c["upper"]
                     is not None else c["lower"], c["unit"], bool(c["satisfied"]))
               for c in fresh.bundle.result.get("constraints", [])]
    if kind == "sizing":
        checks += _check_sizing(fresh.bundle.result, study)
    elif kind == "design":
        checks += _check_design(fresh.bundle.result, study, fresh.bundle.tables)
    elif kind == "pareto":
        checks += _check_pareto(fresh.bundle.result)
    checks += _audit_checks(fresh.bundle.result, study)
    expected = {"result.json", MARKER_NAME} | {f"{t}.csv" for t in fresh.bundle.tables}
    if fresh.bundle.log:
        expected.add(LOG_FOLDER)  # a folder: its files are named by log_checks
    mode = str(result.get("study", {}).get("verification", "full"))
    if kind in VERIFIED_KINDS and mode != "none":
        expected.add("verification_bins.csv")
    if kind in ("control", "pareto"):
        expected.add("points")
    if report_names is not None:
        expected |= set(report_names(result, fresh.bundle.tables))
    else:
        expected |= report_files(d)
    checks += file_set_checks(d, expected)
    checks += log_checks(d, fresh.bundle.log)
    if kind in VERIFIED_KINDS:
        # the 3-D runs take tens of seconds: a result that already fails is not run again (its
        # recorded status aside: a design recorded as not holding is run to say why)
        if mode == "none" or all(c.ok for c in checks if c.name != "recorded status"):
            checks += _check_3d(d, result)
        else:
            checks.append(failed("3-D verification not run: the result already fails the "
                                "checks above"))
    return checks


def _recompute(d: Path, result: dict, study, kind: str, records: dict):
    """(the freshly built outcome or None, the checks made on the way)."""
    if kind in RERUN_KINDS:
        return _rerun(study, kind, result, records)
    if kind == "design":
        return _recompute_design(d, result, study)
    return _recompute_pareto(result, study, records)


def recomputed(result_dir: str | Path):
    """(result as stored, the recomputed outcome, the top-level keys and tables not compared)
    of a result folder: what :func:`certify` compares, for tests that tamper with many copies."""
    from .stored_points import sealed_points

    d, result = read_result_folder(result_dir)
    study = parse_study_dict(result["study"], "result.json study")
    records = sealed_points(d / "points")[0] if (d / "points").is_dir() else {}
    fresh, _ = _recompute(d, result, study, result["kind"], records)
    return result, fresh, _skipped(result["kind"]), _skipped_tables(result["kind"])


VERIFIED_KINDS = ("design", "pareto")
"""Kinds whose result is run in the consistent 3-D model by the certificate itself."""


def _skipped(kind: str) -> tuple[str, ...]:
    # the 3-D verification is not part of the rebuilt bundle: _check_3d re-runs and compares it
    # (with the status it sets: the "recorded status" check and the re-run judge that)
    verified = ("verification", "status") if kind in VERIFIED_KINDS else ()
    if kind == "design":
        from .design_rebuild import SOLVER_RECORDS

        return ("run", "versions", *SOLVER_RECORDS, *verified)
    return ("run", "versions", *verified)


def _skipped_tables(kind: str) -> tuple[str, ...]:
    verified = ("verification_bins",) if kind in VERIFIED_KINDS else ()
    if kind == "design":
        from .design_rebuild import SOLVER_TABLES

        return (*SOLVER_TABLES, *verified)
    return verified


_VERIFIED: dict = {}


def _verified(d: Path, quick: bool):
    """:func:`~.verification.verify` of the folder, computed once per process for the same
    inputs (result.json and the point files, by SHA-256): the runs are deterministic, so a
    folder checked again in one process (a test's copies) is not simulated twice."""
    import hashlib

    from .verification import verify

    h = hashlib.sha256((d / "result.json").read_bytes())
    points = d / "points"
    if points.is_dir() and not points.is_symlink():
        for p in sorted(points.glob("*.json")):
            h.update(p.name.encode() + p.read_bytes())
    key = (h.hexdigest(), quick)
    if key not in _VERIFIED:
        if len(_VERIFIED) >= 16:
            _VERIFIED.clear()
        _VERIFIED[key] = verify(d, quick=quick)
    return _VERIFIED[key]


def _check_3d(d: Path, result: dict) -> list[Check]:
    """The design (a Pareto result's chosen one) run again in the consistent 3-D model with its
    own control — steady runs per bin, IEC NTM and EOG runs — judged by the criteria, and the
    stored verification record and table compared with the re-run (never trusted)."""
    from .verification import TABLE_HEADER, verification_record

    mode = result["study"].get("verification", "full")
    if mode == "none":
        return [failed("not verified in the 3-D model (the study's verification is \"none\")")]
    report = _verified(d, mode == "steady")
    checks = [failed(f"3-D verification: {r}") for r in report.verdict.reasons]
    checks.append(Check(f"holds in the consistent 3-D model (3-D AEP "
                        f"{report.aep_3d_J / 3.6e6:.4g} kWh, design model "
                        f"{report.aep_design_J / 3.6e6:.4g} kWh)",
                        float(len(report.verdict.reasons)), 0.0, "failed criteria",
                        report.holds))
    stored = result.get("verification")
    if not isinstance(stored, dict):
        return [*checks, failed("result.json: no 3-D verification recorded")]
    diffs = tree_differences(json_form(verification_record(report)), stored, "verification")
    checks += [failed(x) for x in diffs[:12]]
    checks.append(Check("verification record recomputed and compared", float(len(diffs)),
                        0.0, "differences", not diffs))
    diffs = table_differences("verification_bins", (TABLE_HEADER, report.table_rows()),
                              d / "verification_bins.csv")
    checks += [failed(x) for x in diffs[:12]]
    checks.append(Check("verification_bins.csv recomputed and compared", float(len(diffs)),
                        0.0, "differences", not diffs))
    return checks


def _rerun(study, kind: str, result: dict, records: dict):
    """The study run again (serially, its points stored in a scratch folder), and its points
    compared with the stored ones."""
    from .points import Execution, read_sealed
    from .registry import runner_for
    from .results import points_folder

    with tempfile.TemporaryDirectory(prefix="sailopt-check-") as tmp:
        out = Path(tmp) / "result"
        fresh = runner_for(kind)(study, base_dir=None, quiet=True,
                                 execution=Execution(out_dir=out, quiet=True))
        store = points_folder(out)
        fresh_points = {p.name: read_sealed(p) for p in sorted(store.glob("*.json"))} \
            if store.is_dir() else {}
    checks = []
    if fresh_points or records:
        diffs = [f"points/{n}: missing" for n in sorted(set(fresh_points) - set(records))]
        diffs += [f"points/{n}: not a point of this study"
                  for n in sorted(set(records) - set(fresh_points))]
        for n in sorted(set(records) & set(fresh_points)):
            diffs += tree_differences(fresh_points[n], records[n], f"points/{n}")
        checks += [failed(x) for x in diffs[:12]]
        checks.append(Check(f"points: {len(fresh_points)} recomputed and compared",
                            float(len(diffs)), 0.0, "differences", not diffs))
    return fresh, checks


def _recompute_design(d: Path, result: dict, study):
    """The design rebuilt from its stored values, every figure rebuilt from it, and the
    optimum re-solved: a KKT point of the current model stays put (objective to 1e-6)."""
    from .design import design_outcome
    from .design_rebuild import (
        aero_sensitivity_checks,
        kkt_resolve,
        rebuilt_solution,
        solver_records,
    )
    from .duals import kkt_certificate

    spec, inputs, sol, sols = rebuilt_solution(study, result)
    fresh = design_outcome(study, spec, sol, sols)
    checks = solver_records(d, result, spec, sol)
    if sol.ok:
        checks += kkt_certificate(spec, inputs, sol.x, result["sensitivities"])[0]
    else:
        checks.append(Check("no sensitivities recorded for an unconverged solve",
                            float(len(result["sensitivities"])), 0.0, "rows",
                            not result["sensitivities"]))
    # the periodic model's re-solve took 195 s (17 iterations, 2 loaded cores): over the check's
    # budget; its optimum is certified by the re-simulated orbits and Floquet multipliers instead
    if sol.ok and not spec.periodic:
        again = kkt_resolve(spec, inputs, sol)
        err = abs(again.objective_value - sol.objective_value) / max(
            abs(sol.objective_value), 1e-12)
        checks.append(Check(f"KKT point of the current model: IPOPT from the stored design "
                            f"({again.return_status}, {again.iterations} iterations)", err,
                            1e-6, "relative objective change", again.ok and err <= 1e-6))
        checks += aero_sensitivity_checks(result, spec, inputs, again)
    else:
        # periodic: recomputed at the stored design from the least-squares multipliers of its
        # KKT conditions, as run computed them (no re-solve); unconverged: none
        checks += aero_sensitivity_checks(result, spec, inputs,
                                          sol if sol.ok and spec.periodic else None)
    return fresh, checks


def _recompute_pareto(result: dict, study, records: dict):
    """The front rebuilt from the stored points, each re-evaluated at its x."""
    from .pareto import pareto_outcome
    from .stored_points import pareto_chains

    if not records:
        return None, [failed("points/: missing (a Pareto result's designs are its points)")]
    chains, checks = pareto_chains(study, records)
    if chains is None:
        return None, checks
    return pareto_outcome(study, chains), checks


def format_checks(checks: list[Check]) -> str:
    lines = [f"  {'':4} {'check':60} {'value':>12} {'limit':>12} unit"]
    for c in sorted(checks, key=lambda c: c.ok):
        lim = "" if c.limit is None else f"{c.limit:12.6g}"
        name = f"{c.name[:60]:60}" if c.ok or len(c.name) <= 60 else c.name  # a failure in full
        lines.append(f"  {'ok  ' if c.ok else 'FAIL'} {name} {c.value:12.6g} "
                     f"{lim:>12} {c.unit}" + (f"  ({c.note})" if c.note else ""))
    n_bad = sum(not c.ok for c in checks)
    lines.append(f"{len(checks) - n_bad} checks hold, {n_bad} fail")
    return "\n".join(lines)
