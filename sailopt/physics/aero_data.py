"""Published lift/drag measurements of circular and annular wings, and the fit of
:class:`~sailopt.physics.aero.FittedRingWingAero` to them (issue 19).

The data sets are the CSV files in ``sailopt/data/aero/``: ``#``-comment header lines
``key: value`` (source with table/figure, how it was transcribed, reading precision, geometry,
aspect ratio, thickness ratio, reference area, Reynolds number), then the columns
``incidence_deg,c_lift,c_drag[,c_moment]``; an empty field means that the source gives no value at
that incidence.  :func:`fit` re-runs the least-squares fit of one :data:`FIT_SPECS` entry from the
shipped files, so every fitted constant in :data:`sailopt.physics.aero.FITTED_CONSTANTS` can be
re-derived.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from types import MappingProxyType

import numpy as np

from .aero import (
    DATA_STALL_ANGLE_RAD,
    HOERNER_DISC_NORMAL_DRAG,
    SAIL_STALL_WIDTH_RAD,
    FittedRingWingAero,
)

DATA_FOLDER = ("data", "aero")
COLUMNS = ("incidence_deg", "c_lift", "c_drag")
OPTIONAL_COLUMNS = ("c_moment",)
REQUIRED_KEYS = ("dataset", "source", "transcribed_from", "precision", "aspect_ratio",
                 "thickness_ratio", "reference_area", "reynolds_number")
MODEL_VALIDITY_DEG = 90.0
"""The model holds for |θ| ≤ 90°; data beyond (a ring wing's 94° readings) are not fitted."""


@dataclass(frozen=True)
class AeroDataSet:
    """One shipped data set: incidences (deg) and coefficients (NaN where the source gives none),
    with the header's ``key: value`` lines as :attr:`header`."""

    name: str
    header: MappingProxyType
    incidence_deg: np.ndarray
    c_lift: np.ndarray
    c_drag: np.ndarray
    c_moment: np.ndarray | None = None

    @property
    def incidence_rad(self) -> np.ndarray:
        return np.radians(self.incidence_deg)


def dataset_names() -> tuple[str, ...]:
    """Names (file stems) of the shipped data sets, sorted."""
    folder = resources.files("sailopt").joinpath(*DATA_FOLDER)
    return tuple(sorted(p.name[:-4] for p in folder.iterdir() if p.name.endswith(".csv")))


def load_dataset(name: str) -> AeroDataSet:
    """The shipped data set ``name`` (see :func:`dataset_names`); ValueError naming it if absent
    or malformed."""
    if name not in dataset_names():
        raise ValueError(f"no aero data set {name!r}; shipped: {', '.join(dataset_names())}")
    text = resources.files("sailopt").joinpath(*DATA_FOLDER, f"{name}.csv").read_text("utf-8")
    return parse_dataset(text, name)


def parse_dataset(text: str, name: str) -> AeroDataSet:
    """Parse the CSV text of a data set (format in the module docstring)."""
    header: dict[str, str] = {}
    columns: list[str] | None = None
    rows: list[list[float]] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            key, sep, value = line[1:].partition(":")
            if not sep:
                raise ValueError(f"{name} line {number}: header line without 'key: value'")
            header[key.strip()] = value.strip()
            continue
        fields = [f.strip() for f in line.split(",")]
        if columns is None:
            if fields[:3] != list(COLUMNS) or any(f not in OPTIONAL_COLUMNS for f in fields[3:]):
                raise ValueError(f"{name} line {number}: columns must be {','.join(COLUMNS)}"
                                 f"[,{','.join(OPTIONAL_COLUMNS)}], got {line!r}")
            columns = fields
            continue
        if len(fields) != len(columns):
            raise ValueError(f"{name} line {number}: expected {len(columns)} fields")
        try:
            row = [float(f) if f else math.nan for f in fields]
        except ValueError:
            raise ValueError(f"{name} line {number}: not a number in {line!r}") from None
        if not math.isfinite(row[0]):
            raise ValueError(f"{name} line {number}: incidence_deg is required")
        rows.append(row)
    missing = [k for k in REQUIRED_KEYS if k not in header]
    if missing or columns is None or not rows:
        raise ValueError(f"{name}: missing header keys {missing} or no data rows")
    if header["dataset"] != name:
        raise ValueError(f"{name}: header names the data set {header['dataset']!r}")
    table = np.array(rows, dtype=float)
    if np.any(np.diff(table[:, 0]) <= 0.0):
        raise ValueError(f"{name}: incidence_deg must increase")
    moment = table[:, 3].copy() if len(columns) > 3 else None
    return AeroDataSet(name, MappingProxyType(header), table[:, 0].copy(), table[:, 1].copy(),
                       table[:, 2].copy(), moment)


# --- the fit ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class FitSpec:
    """What one fit adjusts: the data sets, the aspect ratio of the model (-), the free parameters
    as name → (start, lower bound, upper bound) and the fixed ones as name → value (each fixed
    value is a named assumption, stated in ``assumptions``), the tolerances its test asserts: RMS and
    worst-point |model − data| of c_lift and of c_drag (-), and the largest |incidence| (deg)
    fitted and checked."""

    datasets: tuple[str, ...]
    aspect_ratio: float
    free: MappingProxyType
    fixed: MappingProxyType
    assumptions: str
    tolerance_rms: float
    tolerance_worst: float
    max_incidence_deg: float = MODEL_VALIDITY_DEG


_DISC_AR = 4.0 / math.pi
_RING_FREE = MappingProxyType({
    "lift_slope_factor": (1.5, 0.2, 5.0),
    "vortex_lift_coefficient": (1.0, 0.0, 8.0),
    "zero_lift_drag_coefficient": (0.02, 0.0, 0.3),
    "oswald_efficiency": (0.8, 0.1, 1.0),
    "normal_force_coefficient": (1.3, 0.3, 3.0),
    "stall_angle_rad": (math.radians(25.0), math.radians(5.0), math.radians(70.0)),
    "stall_width_rad": (0.05, 0.005, 0.5),
})


def _ring_spec(tag: str, aspect_ratio: float) -> FitSpec:
    return FitSpec(
        datasets=(f"fletcher_1957_ring_ar{tag}",), aspect_ratio=aspect_ratio, free=_RING_FREE,
        fixed=MappingProxyType({"zero_lift_incidence_rad": 0.0}),
        assumptions="symmetric ring: zero-lift incidence 0; Helmbold's slope at Fletcher's "
                    "AR = diameter/chord, the ring's own factor k_L fitted (Weissinger's ring "
                    "wing has about twice a plane wing's slope); fitted up to 50°: beyond, the "
                    "ring turns broadside (a short open cylinder, drag falling to 0.5-0.8 at "
                    "94°), which a plate's normal force does not describe",
        tolerance_rms=0.08, tolerance_worst=0.25, max_incidence_deg=50.0)


FIT_SPECS = MappingProxyType({
    "potts_crowther_2002_frisbee": FitSpec(
        datasets=("potts_crowther_2002_frisbee",), aspect_ratio=_DISC_AR,
        free=MappingProxyType({
            "lift_slope_factor": (1.5, 0.2, 5.0),
            "vortex_lift_coefficient": (1.0, 0.0, 8.0),
            "zero_lift_drag_coefficient": (0.08, 0.0, 0.3),
            "oswald_efficiency": (0.8, 0.1, 1.0),
            "zero_lift_incidence_rad": (-0.05, -0.3, 0.3),
        }),
        fixed=MappingProxyType({
            "stall_angle_rad": DATA_STALL_ANGLE_RAD, "stall_width_rad": SAIL_STALL_WIDTH_RAD,
            "normal_force_coefficient": HOERNER_DISC_NORMAL_DRAG}),
        assumptions="no stall within the data (lift still rising at 30°): the data stall model's "
                    "onset beyond them (45°, width 0.05 rad, s(30°) = 0.005), so that the attached "
                    "branch is what is fitted; post-stall normal force Hoerner's disc value",
        tolerance_rms=0.035, tolerance_worst=0.05),
    "hoerner_1965_disc_normal": FitSpec(
        datasets=("hoerner_1965_disc_normal",), aspect_ratio=_DISC_AR,
        free=MappingProxyType({"normal_force_coefficient": (1.0, 0.3, 3.0)}),
        fixed=MappingProxyType({"stall_angle_rad": DATA_STALL_ANGLE_RAD,
                                "stall_width_rad": SAIL_STALL_WIDTH_RAD,
                                "zero_lift_drag_coefficient": 0.0}),
        assumptions="one point: the separated branch's normal force at 90°; zero-lift drag "
                    "counted in it",
        tolerance_rms=1e-6, tolerance_worst=1e-6),
    "fletcher_1957_ring_ar0p33": _ring_spec("0p33", 1.0 / 3.0),
    "fletcher_1957_ring_ar0p67": _ring_spec("0p67", 2.0 / 3.0),
    "fletcher_1957_ring_ar1p0": _ring_spec("1p0", 1.0),
    "fletcher_1957_ring_ar1p5": _ring_spec("1p5", 1.5),
    "fletcher_1957_ring_ar3p0": _ring_spec("3p0", 3.0),
})
"""One fit per shipped data set, by data-set name."""


@dataclass(frozen=True)
class DataSetError:
    """Fit error on one data set: RMS and worst |model − data| of c_lift and c_drag (-), with the
    incidence (deg) of each worst point and the number of points compared."""

    name: str
    rms_lift: float
    worst_lift: float
    worst_lift_at_deg: float
    rms_drag: float
    worst_drag: float
    worst_drag_at_deg: float
    n_points: int


@dataclass(frozen=True)
class FitResult:
    """A fit: its parameters (free and fixed), the model they give, whether the optimiser
    converged, and the error on each data set."""

    name: str
    parameters: MappingProxyType
    free: tuple[str, ...]
    model: FittedRingWingAero
    converged: bool
    status_message: str
    errors: tuple[DataSetError, ...] = field(default_factory=tuple)


def model_with(spec: FitSpec, parameters) -> FittedRingWingAero:
    """The model of a fit spec at ``parameters`` (name → value, the free ones)."""
    return FittedRingWingAero(aspect_ratio=spec.aspect_ratio, **(dict(spec.fixed)
                                                                  | dict(parameters)))


def _points(dataset: AeroDataSet, column: str, max_incidence_deg: float = MODEL_VALIDITY_DEG):
    values = getattr(dataset, column)
    keep = np.isfinite(values) & (np.abs(dataset.incidence_deg) <= max_incidence_deg)
    return dataset.incidence_rad[keep], values[keep], dataset.incidence_deg[keep]


def data_set_error(model: FittedRingWingAero, dataset: AeroDataSet,
                   max_incidence_deg: float = MODEL_VALIDITY_DEG) -> DataSetError:
    """RMS and worst-point error of ``model`` against ``dataset`` at the points with
    |θ| ≤ ``max_incidence_deg`` (deg)."""
    out = []
    for column, index in (("c_lift", 0), ("c_drag", 1)):
        theta, values, degrees = _points(dataset, column, max_incidence_deg)
        if values.size == 0:
            out.append((0.0, 0.0, math.nan, 0))
            continue
        error = np.abs(np.asarray(model.coefficients(theta)[index]) - values)
        worst = int(np.argmax(error))
        out.append((float(np.sqrt(np.mean(error**2))), float(error[worst]),
                    float(degrees[worst]), values.size))
    (rl, wl, al, nl), (rd, wd, ad, nd) = out
    return DataSetError(dataset.name, rl, wl, al, rd, wd, ad, nl + nd)


def fit(name: str) -> FitResult:
    """Least-squares fit (scipy.optimize.least_squares, trust-region reflective within the
    spec's bounds) of the :data:`FIT_SPECS` entry ``name`` to its shipped data: residuals are
    model − data of c_lift and c_drag at every incidence where the source gives them, up to the
    spec's ``max_incidence_deg``.

    Parameters
    ----------
    name : str
        A key of :data:`FIT_SPECS`.

    Returns
    -------
    FitResult
        Fitted parameters (angles in rad), the model, convergence and the per-data-set errors."""
    from scipy.optimize import least_squares

    if name not in FIT_SPECS:
        raise ValueError(f"no fit {name!r}; known: {', '.join(FIT_SPECS)}")
    spec = FIT_SPECS[name]
    datasets = [load_dataset(n) for n in spec.datasets]
    names = tuple(spec.free)
    start = np.array([spec.free[n][0] for n in names])
    lower = np.array([spec.free[n][1] for n in names])
    upper = np.array([spec.free[n][2] for n in names])
    limit = spec.max_incidence_deg
    columns = [(_points(d, "c_lift", limit), _points(d, "c_drag", limit)) for d in datasets]

    def residuals(x):
        model = model_with(spec, dict(zip(names, x, strict=True)))
        parts = []
        for (t_l, v_l, _), (t_d, v_d, _) in columns:
            if v_l.size:
                parts.append(np.asarray(model.coefficients(t_l)[0]) - v_l)
            if v_d.size:
                parts.append(np.asarray(model.coefficients(t_d)[1]) - v_d)
        return np.concatenate(parts)

    solution = least_squares(residuals, start, bounds=(lower, upper), method="trf",
                             x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=20000)
    parameters = dict(zip(names, (float(v) for v in solution.x), strict=True))
    model = model_with(spec, parameters)
    return FitResult(name, MappingProxyType(dict(spec.fixed) | parameters), names, model,
                     bool(solution.success), str(solution.message),
                     tuple(data_set_error(model, d, limit) for d in datasets))


# --- the fit's confidence band (issue 19, item 4) ----------------------------------------------

BAND_CONSTANTS = ("lift_slope_factor", "vortex_lift_coefficient", "zero_lift_drag_coefficient",
                  "oswald_efficiency")
"""The attached-flow constants a confidence-band scenario moves (the other free parameter of the
disc fit, its zero-lift incidence, describes the disc's camber, which the sail does not have)."""


def fit_covariance(name: str):
    """(free parameter names, fitted values, covariance) of the :data:`FIT_SPECS` fit ``name``:
    the linearised least-squares covariance s² (JᵀJ)⁻¹ with s² = |r|²/(n − p) the residual
    variance and J the residuals' Jacobian at the fit (central differences, step 1e-6 of each
    value's magnitude, at least 1e-6)."""
    result = fit(name)
    spec = FIT_SPECS[name]
    names = result.free
    x = np.array([result.parameters[n] for n in names])
    datasets = [load_dataset(n) for n in spec.datasets]
    limit = spec.max_incidence_deg
    columns = [(_points(d, "c_lift", limit), _points(d, "c_drag", limit)) for d in datasets]

    def residuals(v):
        model = model_with(spec, dict(zip(names, v, strict=True)))
        parts = []
        for (t_l, v_l, _), (t_d, v_d, _) in columns:
            parts += [np.asarray(model.coefficients(t_l)[0]) - v_l,
                      np.asarray(model.coefficients(t_d)[1]) - v_d]
        return np.concatenate(parts)

    r = residuals(x)
    jac = np.zeros((r.size, x.size))
    for i in range(x.size):
        h = 1e-6 * max(1.0, abs(x[i]))
        step = np.zeros(x.size)
        step[i] = h
        jac[:, i] = (residuals(x + step) - residuals(x - step)) / (2.0 * h)
    s2 = float(r @ r) / max(r.size - x.size, 1)
    return names, x, s2 * np.linalg.inv(jac.T @ jac)


def confidence_band_constants(name: str, n_sigma: float, incidence_rad: float,
                              aspect_ratio: float) -> dict[str, float]:
    """The constants :data:`BAND_CONSTANTS` of the fit ``name`` moved to the edge of its
    linearised confidence band of the lift-to-drag ratio c_L/c_D at ``incidence_rad`` (rad) for
    a wing of ``aspect_ratio`` (-): p = p̂ + n C∇f / σ_f with σ_f = √(∇fᵀ C ∇f), the point of
    the covariance ellipsoid (C of :func:`fit_covariance`, restricted to those constants) where
    f = c_L/c_D moves by n = ``n_sigma`` (signed) of its own standard deviation σ_f (to first
    order); the zero-lift incidence is 0 as in the sail's model."""
    names, x, cov = fit_covariance(name)
    idx = [names.index(n) for n in BAND_CONSTANTS]
    p0, c = x[idx], cov[np.ix_(idx, idx)]
    spec = FIT_SPECS[name]

    def ratio(p):
        model = FittedRingWingAero(aspect_ratio=aspect_ratio, **(
            {k: v for k, v in spec.fixed.items() if k not in ("zero_lift_incidence_rad",)}
            | dict(zip(BAND_CONSTANTS, (float(v) for v in p), strict=True))))
        cl, cd = model.coefficients(incidence_rad)
        return float(cl) / float(cd)

    grad = np.zeros(p0.size)
    for i in range(p0.size):
        step = np.zeros(p0.size)
        step[i] = 1e-6
        grad[i] = (ratio(p0 + step) - ratio(p0 - step)) / 2e-6
    sigma = math.sqrt(float(grad @ c @ grad))
    p = p0 + n_sigma * (c @ grad) / sigma
    return dict(zip(BAND_CONSTANTS, (float(v) for v in p), strict=True))
