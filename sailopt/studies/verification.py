"""Verification of a design result in the consistent 3-D model (issue 15, items 1–3): a design
or Pareto result folder read as a station the simulator can run (:func:`design_station`), its
steady, turbulent and gust runs (:mod:`sailopt.problems.verification`) as Dask points
(:func:`verify`), and the criteria as a typed report with ``holds`` and its reasons.

Nothing here writes into the result folder: :func:`write_report` writes ``verification.json``
and ``verification_bins.csv`` only into the folder it is given.

What the station carries from the result: the design values (sail, mast and its mass per metre,
platform, springs, PTO damping, friction, generator efficiency, vented windage: the study's
``model`` constants), the constant-force weight support (:meth:`Design.station_model`), the
site's air density and shear, the per-bin windage upper value u_j and preload s_j (spread over
the legs by the tilt leg rates, :class:`~sailopt.problems.verification.DesignControl`), the
windage actuator's rate limit (``limits.windage_rate_max_per_s``), the rest tilt mode's period.
Both design models (quasi-static cycle, periodic orbit) are solved under the same phase-locked
windage law the runs apply, so nothing of the design's control is approximated here.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config.loader import parse_study_dict
from ..errors import StudyInputError
from ..physics import wind as windmod
from ..physics.station import Design
from ..problems.design.quasi_static import guard_amplitude_rad
from ..problems.verification import (
    DesignControl,
    DesignSimulator,
    RunEnvelope,
    SteadyRun,
    Verdict,
    VerificationLimits,
    gust_record,
    judge,
    record_run,
    steady_run,
    turbulent_record,
)
from . import build
from .design import model_constants
from .points import Execution, read_sealed, run_points
from .results import atomic_write_text, to_json_text

TURBULENCE_CATEGORY = "A"
"""IEC 61400-1 turbulence category of the NTM and EOG runs (I_ref = 0.16, the highest of the
standard's A/B/C; ASSUMPTION: the design studies name an IEC 61400-2 class, not a category)."""
TURBULENT_SEEDS = (1, 2)
TURBULENT_DIRECTIONS_DEG = (30.0, 90.0)
STEADY_DIRECTION_DEG = 30.0
GUST_START_S = 60.0
GUST_DURATION_S = 90.0


@dataclass(frozen=True)
class DesignStation:
    """A design result as a station to simulate (SI): the :class:`Design`, its
    :class:`DesignControl`, the criteria's :class:`VerificationLimits`, per bin the speed (m/s at
    the shear reference height), the design's power (W), amplitude (rad) and period (s); ρ
    (kg/m³), the wind distribution's CDF parameters, the IEC 61400-2 class, what was read
    (``source``) and notes on what is not replayed."""

    design: Design
    control: DesignControl
    limits: VerificationLimits
    bin_speeds_m_s: tuple[float, ...]
    design_power_W: tuple[float, ...]
    design_amplitude_rad: tuple[float, ...]
    design_period_s: tuple[float, ...]
    air_density_kg_m3: float
    distribution: tuple[str, float, float | None]
    iec_class: str
    source: str
    notes: tuple[str, ...] = ()
    study: object = None
    """The design or Pareto study the result was run from (its model constants and site)."""

    def station_model(self):
        return self.design.station_model(self.air_density_kg_m3)

    @property
    def hub_height_m(self) -> float:
        return float(self.design.platform_height_m + self.design.mast_length_m)

    def cdf(self):
        kind, a, b = self.distribution
        if kind == "rayleigh":
            return lambda v: windmod.rayleigh_cdf(v, a)
        return lambda v: windmod.weibull_cdf(v, a, b)

    def rated_bin(self) -> int:
        """The first bin whose design power reaches 99 % of the largest."""
        p = np.asarray(self.design_power_W)
        return int(np.flatnonzero(p >= 0.99 * p.max())[0])


def _read_result(result_dir: Path, strict: bool = False) -> dict:
    if strict:  # the certificate's reader: sailopt's marker, regular JSON, finite numbers
        from .recompute import non_finite_paths, read_result_folder

        result = read_result_folder(result_dir)[1]
        bad = non_finite_paths(result)
        if bad:
            raise StudyInputError(f"result.json: {bad[0]} is not a finite number",
                                  str(result_dir))
    else:
        path = Path(result_dir) / "result.json"
        try:
            result = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            raise StudyInputError("no readable result.json in this folder",
                                  str(result_dir)) from None
    if not isinstance(result, dict) or result.get("kind") not in ("design", "pareto"):
        raise StudyInputError("not a design or Pareto result", str(result_dir))
    return result


def _pareto_point(result_dir: Path, result: dict, study, point: int | None):
    """(design values, n_sails, per-bin windage, preload, amplitude (rad), power (W)) of a
    Pareto point (default the chosen one) from its stored point file."""
    front = result["front"]
    k = int(result["design"]["chosen_point"]["value"]) if point is None else int(point)
    if not 0 <= k < len(front):
        raise StudyInputError(f"Pareto point {k} is not on the front (0–{len(front) - 1})",
                              str(result_dir))
    entry = front[k]
    for path in sorted((Path(result_dir) / "points").glob(f"pareto-n{entry['n_sails']}-*.json")):
        data = read_sealed(path)  # a point whose SHA-256 does not match is never read
        if data is None:
            raise StudyInputError(f"points/{path.name} is not a point file with a matching "
                                  "SHA-256", str(result_dir))
        p = data.get("point", {})
        if p.get("epsilon") == entry["epsilon"] and p.get("n_sails") == entry["n_sails"]:
            break
    else:
        raise StudyInputError(f"the point file of Pareto point {k} is missing", str(result_dir))
    from .design import problem_inputs

    spec = next(s for s in problem_inputs(study).specs if s.n_sails == entry["n_sails"])
    layout = spec.layout()
    x = np.asarray(p["x"], dtype=float)
    return (p["design"], int(entry["n_sails"]), layout.bin_values(x, "windage"),
            layout.bin_values(x, "preload_m"), layout.bin_values(x, "amplitude_rad"),
            [float(b[1]) for b in p["bins"]])


def design_station(result_dir: str | Path, point: int | None = None, *,
                   strict: bool = False) -> DesignStation:
    """The station of a design result (quasi-static or periodic) or of a Pareto result's point
    (``point``: its index on the front; default the chosen design). Raises
    :class:`StudyInputError` for a folder that is not such a result; with ``strict`` also for
    one that fails the certificate's reading (no sailopt marker, not regular JSON, a
    non-finite number). A Pareto point file must carry its matching SHA-256."""
    result_dir = Path(result_dir)
    result = _read_result(result_dir, strict)
    try:
        study = parse_study_dict(result["study"], str(result_dir / "result.json"))
    except StudyInputError:
        raise
    except Exception as exc:  # noqa: BLE001 - any malformed study is "not a design result"
        raise StudyInputError(f"result.json's study is not a valid study ({exc})",
                              str(result_dir)) from None
    constants = model_constants(study)
    speeds = tuple(float(v) for v in study.bins.speeds())
    notes: list[str] = []
    lim = study.limits
    if result["kind"] == "pareto":
        values, n_sails, windage, preload, amplitude, power = _pareto_point(
            result_dir, result, study, point)
        design = Design.from_values(values, n_sails=n_sails, constants=constants)
        period = None
        source = f"Pareto point {point if point is not None else 'chosen'}"
    else:
        d = result["design"]
        design = Design.from_values(d, constants=constants)
        sched = d["schedule"]
        power = [float(p) for p in result["kpis"]["power_per_bin_W"]]
        preload = [float(b["preload_m"]) for b in sched]
        if study.power_model == "periodic":
            windage = [float(b["windage_max"]) for b in sched]
            period = [float(b["period_s"]) for b in sched]
            amplitude = [0.5 * float(np.ptp(o["tilt_rad"])) for o in result["orbits"]]
        else:
            windage = [float(b["windage"]) for b in sched]
            amplitude = [math.radians(float(b["amplitude_deg"])) for b in sched]
            period = None
        source = "design"
    if len(power) != len(speeds) or len(windage) != len(speeds):
        raise StudyInputError("the result's per-bin tables do not match its bins", str(result_dir))
    terms = design.tilt_terms([0.0])
    t_rest = 2.0 * math.pi / math.sqrt(terms.mode.eigenvalue_rad2_s2)
    # both design models estimate the swing's phase at the rest tilt mode's frequency
    omega = math.sqrt(float(terms.mode.eigenvalue_rad2_s2))
    control = DesignControl(speeds, tuple(float(w) for w in windage),
                            tuple(float(s) for s in preload), float(terms.pivot_height_m),
                            omega_rad_s=omega,
                            guard_amplitude_rad=guard_amplitude_rad(math.radians(lim.tilt_deg),
                                                                    constants),
                            constants=constants,
                            windage_rate_max_per_s=float(lim.windage_rate_max_per_s))
    limits = VerificationLimits(
        tilt_max_rad=math.radians(lim.tilt_deg),
        stall_angle_rad=float(design.stall_angle_rad()),
        leg_force_rating_N=float(lim.leg_force_rating_N), spring_stroke_m=float(lim.spring_stroke_m),
        leg_length_min_m=float(design.leg_length_closed_m or lim.leg_length_min_m),
        leg_length_max_m=float(design.leg_length_open_m or lim.leg_length_max_m))
    w = study.site.wind
    dist = ((w.distribution, w.mean_m_s, None) if w.distribution == "rayleigh"
            else (w.distribution, w.scale_m_s, w.shape))
    return DesignStation(
        design=design, control=control, limits=limits, bin_speeds_m_s=speeds,
        design_power_W=tuple(float(p) for p in power),
        design_amplitude_rad=tuple(float(a) for a in amplitude),
        design_period_s=tuple(period) if period else (t_rest,) * len(speeds),
        air_density_kg_m3=build.air_density_kg_m3(study.site), distribution=dist,
        iec_class=study.site.iec_class, source=source, notes=tuple(notes), study=study)


# --- the runs as points ------------------------------------------------------------------------


@functools.lru_cache(maxsize=4)
def _simulator(result_dir: str, point: int | None, rate_limited: bool, compiled: bool):
    station = design_station(result_dir, point)
    control = station.control
    if not rate_limited:
        from dataclasses import replace

        control = replace(control, windage_rate_max_per_s=None)
    return station, DesignSimulator(station.station_model(), control, compiled=compiled)


def verification_point(payload: dict) -> dict:
    """One run of the verification (a pure function of its JSON payload, for Dask): ``kind``
    ``steady`` (bin ``bin``), ``turbulent`` (mean ``mean_m_s``, ``seed``, ``direction_deg``) or
    ``gust`` (mean ``mean_m_s``), on the station of ``result_dir`` / ``point``."""
    station, sim = _simulator(payload["result_dir"], payload.get("point"),
                              payload.get("rate_limited", True), payload.get("compiled", True))
    step, kind = float(payload["step_s"]), payload["kind"]
    if kind == "steady":
        j = int(payload["bin"])
        run = steady_run(sim, station.bin_speeds_m_s[j], math.radians(STEADY_DIRECTION_DEG),
                         design_period_s=station.design_period_s[j],
                         design_amplitude_rad=station.design_amplitude_rad[j], step_s=step,
                         max_duration_s=float(payload["max_duration_s"]))
        return {"steady": run.to_dict()}
    v = float(payload["mean_m_s"])
    j = int(np.argmin(np.abs(np.asarray(station.bin_speeds_m_s) - v)))
    duration = float(payload["duration_s"])
    if kind == "turbulent":
        rec = turbulent_record(duration, step, v, station.hub_height_m, TURBULENCE_CATEGORY,
                               int(payload["seed"]))
    else:
        rec = gust_record(duration, step, v, station.hub_height_m, TURBULENCE_CATEGORY,
                          station.iec_class, float(station.design.outer_diameter_m), GUST_START_S)
    env = record_run(sim, rec, math.radians(float(payload["direction_deg"])), mean_speed_m_s=v,
                     design_period_s=station.design_period_s[j],
                     design_amplitude_rad=station.design_amplitude_rad[j], step_s=step)
    return {"envelope": env.to_dict()}


@dataclass
class VerificationReport:
    """The verification of one design: per bin the design's and the 3-D power (W), amplitude
    (rad) and the steady runs; the record runs (label, envelope); both AEPs (J, method of bins);
    the verdict; whether the windage actuator's rate limit was applied; notes."""

    source: str
    bin_speeds_m_s: list[float]
    design_power_W: list[float]
    design_amplitude_rad: list[float]
    steady: list[SteadyRun]
    records: list[tuple[str, RunEnvelope]]
    aep_design_J: float
    aep_3d_J: float
    verdict: Verdict
    rate_limited: bool
    notes: list[str] = field(default_factory=list)

    @property
    def holds(self) -> bool:
        return self.verdict.holds

    def to_dict(self) -> dict:
        return {"source": self.source, "holds": self.holds, "reasons": list(self.verdict.reasons),
                "rate_limited": self.rate_limited, "aep_design_kWh": self.aep_design_J / 3.6e6,
                "aep_3d_kWh": self.aep_3d_J / 3.6e6, "notes": self.notes,
                "bins": [{"wind_speed_m_s": v, "design_power_W": p,
                          "design_amplitude_deg": math.degrees(a)} | s.to_dict()
                         for v, p, a, s in zip(self.bin_speeds_m_s, self.design_power_W,
                                               self.design_amplitude_rad, self.steady,
                                               strict=True)],
                "records": [{"run": label} | env.to_dict() for label, env in self.records]}

    def table_rows(self) -> list[list]:
        """Per bin: speed, design power, 3-D power, design and 3-D amplitude (deg), open-sail
        incidence (deg), settled, duration (s)."""
        return [[v, p, s.electrical_power_W, math.degrees(a), math.degrees(s.amplitude_rad),
                 math.degrees(s.envelope.incidence_open_max_rad), s.settled,
                 s.envelope.duration_s]
                for v, p, a, s in zip(self.bin_speeds_m_s, self.design_power_W,
                                      self.design_amplitude_rad, self.steady, strict=True)]


TABLE_HEADER = ["wind_speed_m_s", "design_power_W", "power_3d_W", "design_amplitude_deg",
                "amplitude_3d_deg", "incidence_open_max_deg", "settled", "duration_s"]


def _steady_from(d: dict) -> SteadyRun:
    d = dict(d)
    env = RunEnvelope(**d.pop("envelope"))
    return SteadyRun(**d, envelope=env)


def verify(result_dir: str | Path, *, point: int | None = None, quick: bool = False,
           bins: list[int] | None = None, step_s: float = 0.005, max_duration_s: float = 400.0,
           turbulent_duration_s: float = 600.0, rate_limited: bool = True,
           compiled: bool = True, execution: Execution | None = None) -> VerificationReport:
    """Verify a design result in the 3-D model: a settled steady run per bin (``bins``: indices,
    default all), and unless ``quick`` the NTM runs (seeds × directions, ``turbulent_duration_s``)
    and the EOG at the rated and the highest bin; judged by
    :func:`~sailopt.problems.verification.judge`."""
    station = design_station(result_dir, point)
    rd = str(Path(result_dir).resolve())
    idx = list(range(len(station.bin_speeds_m_s))) if bins is None else list(bins)
    common = {"result_dir": rd, "point": point, "rate_limited": rate_limited,
              "compiled": compiled, "step_s": step_s}
    payloads = [common | {"kind": "steady", "bin": j, "max_duration_s": max_duration_s}
                for j in idx]
    labels: list[str] = []
    if not quick:
        speeds = sorted({station.bin_speeds_m_s[station.rated_bin()], station.bin_speeds_m_s[-1]})
        for v in speeds:
            for seed in TURBULENT_SEEDS:
                for a in TURBULENT_DIRECTIONS_DEG:
                    payloads.append(common | {"kind": "turbulent", "mean_m_s": v, "seed": seed,
                                              "direction_deg": a,
                                              "duration_s": turbulent_duration_s})
                    labels.append(f"NTM {v:g} m/s seed {seed} at {a:g}°")
            payloads.append(common | {"kind": "gust", "mean_m_s": v,
                                      "direction_deg": STEADY_DIRECTION_DEG,
                                      "duration_s": GUST_DURATION_S})
            labels.append(f"EOG at {v:g} m/s")
    ex = execution or Execution(quiet=True)
    done = run_points("verify", payloads, verification_point, ex).results
    steady = [_steady_from(r["steady"]) for r in done[:len(idx)]]
    records = [(lab, RunEnvelope(**r["envelope"]))
               for lab, r in zip(labels, done[len(idx):], strict=True)]
    p_design = [station.design_power_W[j] for j in idx]
    verdict = judge(p_design, steady, records, station.limits)
    speeds = [station.bin_speeds_m_s[j] for j in idx]
    p3 = [max(s.electrical_power_W, 0.0) if math.isfinite(s.electrical_power_W) else 0.0
          for s in steady]
    cdf = station.cdf()
    if len(speeds) >= 2:
        aep_d = windmod.aep_method_of_bins_J(speeds, p_design, cdf)
        aep_3 = windmod.aep_method_of_bins_J(speeds, p3, cdf)
    else:
        aep_d = aep_3 = math.nan
    notes = list(station.notes)
    if not rate_limited:
        notes.append("windage actuator rate limit NOT applied (the law's command acts at once)")
    return VerificationReport(station.source, speeds, p_design,
                              [station.design_amplitude_rad[j] for j in idx], steady, records,
                              aep_d, aep_3, verdict, rate_limited, notes)


def summary_lines(report: VerificationReport) -> list[str]:
    """The table and the verdict as text lines."""
    lines = [f"3-D verification of the {report.source} (windage rate limit "
             f"{'applied' if report.rate_limited else 'not applied'}):",
             "  wind m/s | design W | 3-D W   | design amp deg | 3-D amp deg | incidence deg | "
             "settled"]
    for v, p, p3, a, a3, inc, ok, _ in report.table_rows():
        lines.append(f"  {v:8.3g} | {p:8.4g} | {p3:7.4g} | {a:14.3g} | {a3:11.3g} | "
                     f"{inc:13.3g} | {'yes' if ok else 'no'}")
    for label, env in report.records:
        lines.append(f"  {label}: peak tilt {math.degrees(env.tilt_max_rad):.3g}°, leg force "
                     f"{env.leg_force_max_N:.4g} N, stroke {env.stroke_max_m:.3g} m"
                     + (f", FALLS OVER ({env.failure})" if env.fell_over else ""))
    lines.append(f"  AEP: design {report.aep_design_J / 3.6e6:.4g} kWh, 3-D "
                 f"{report.aep_3d_J / 3.6e6:.4g} kWh (method of bins)")
    lines += [f"  note: {n}" for n in report.notes]
    lines.append("  holds" if report.holds else "  does NOT hold")
    return lines


def verification_record(report: VerificationReport) -> dict:
    """The report as result.json's ``verification`` block (a fallen run's NaN as null)."""
    return _finite_or_none(report.to_dict())


def _finite_or_none(obj):
    """A copy of ``obj`` with every non-finite float (a fallen run's NaN) as None."""
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite_or_none(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def write_report(report: VerificationReport, out_dir: str | Path) -> list[Path]:
    """``verification.json`` and ``verification_bins.csv`` into ``out_dir`` (created; never a
    result folder: refused where a result.json is)."""
    out = Path(out_dir)
    if (out / "result.json").exists():
        raise StudyInputError("--out must not be a result folder (it holds result.json)",
                              str(out))
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(TABLE_HEADER)
    w.writerows(report.table_rows())
    paths = [out / "verification.json", out / "verification_bins.csv"]
    atomic_write_text(paths[0], to_json_text(_finite_or_none(report.to_dict())))
    atomic_write_text(paths[1], buf.getvalue())
    return paths
