"""The site's wind: air density, shear, speed distributions and the method of bins.

Everything a design NLP touches (density, shear, distributions, method of bins) evaluates on
floats / numpy arrays and on CasADi symbols via :mod:`sailopt.backend`.  Table look-ups and the
Weibull scale from a mean (Γ function) are numeric only.  The IEC 61400 classes, extreme winds,
turbulence and gusts are in :mod:`sailopt.physics.iec_wind`.

Sources: IEC 61400-1 ed.3 §6.3 and its informative Kaimal annex, IEC 61400-2 (small-turbine
classes), IEC 61400-12-1 (method of bins, AEP, air density), as quoted in the project's physics.md
[std] (clause numbers to be checked against the purchased texts); ISA (ISO 2533) troposphere;
seed 000 §3 (the Hellman law, the "pulsating load"), seed 001 §4 (pulsation period).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from types import MappingProxyType

import casadi as ca
import numpy as np

from sailopt.backend import (
    exp,
    is_symbolic,
    log,
    power,
    to_numpy,
    vertcat,
)
from sailopt.physics.inputs import (
    check_entries,
    column_if_symbolic,
    lookup,
    numeric_or_none,
    require_finite,
    require_nonnegative,
    require_positive,
)

# --- constants --------------------------------------------------------------------------------

R_AIR_J_KGK = 287.05
"""Specific gas constant of dry air in J/(kg·K) (physics.md; ISO 2533 gives 287.05287)."""
G0_M_S2 = 9.80665
ISA_T0_K = 288.15
ISA_P0_PA = 101325.0
ISA_LAPSE_K_M = 0.0065
ISA_TROPOPAUSE_M = 11000.0
RHO_STANDARD_KG_M3 = 1.225
"""IEC 61400-12-1 reference density at 288.15 K and 1013.3 hPa."""
VON_KARMAN = 0.4
SECONDS_PER_HOUR = 3600.0

ROUGHNESS_LENGTH_M = MappingProxyType(
    {"sea": 0.0002, "grass": 0.03, "crops": 0.1, "parkland": 0.5, "suburb": 1.0, "forest": 1.0,
     "city": 2.0}
)
"""Aerodynamic roughness length z_0 in m by terrain (physics.md [lit]; 'city' is a lower bound)."""

HELLMAN_EXPONENT = MappingProxyType(
    {
        "open_water": MappingProxyType({"unstable": 0.06, "neutral": 0.10, "stable": 0.27}),
        "flat_coast": MappingProxyType({"unstable": 0.11, "neutral": 0.16, "stable": 0.40}),
        "built_up": MappingProxyType({"unstable": 0.27, "neutral": 0.34, "stable": 0.60}),
    }
)
"""Hellman (power-law) exponent α by terrain and atmospheric stability (physics.md [lit])."""

HELLMAN_EXPONENT_TYPICAL = MappingProxyType(
    {"onshore": 1.0 / 7.0, "offshore": 1.0 / 9.0, "iec_normal_profile": 0.2,
     "iec_extreme_profile": 0.11}
)
"""Rule-of-thumb exponents; the IEC ones are IEC 61400-1 §6.3.1.2 (NWP) and §6.3.2.1 (EWM)."""

# --- air density ------------------------------------------------------------------------------


def air_density_ideal_gas(pressure_Pa, temperature_K):
    """Dry-air density ρ = p / (R T) in kg/m³, R = 287.05 J/(kg·K) (ideal gas law).

    Parameters
    ----------
    pressure_Pa, temperature_K : float, array or SX/MX
        Pressure p in Pa and temperature T in K (both > 0).

    Returns
    -------
    float, array or SX/MX
        Density ρ in kg/m³.
    """
    require_positive("pressure_Pa", pressure_Pa)
    require_positive("temperature_K", temperature_K)
    return pressure_Pa / (R_AIR_J_KGK * temperature_K)


def air_density_iec(temperature_K, pressure_hPa):
    """Density ρ = 1.225 (288.15/T)(B/1013.3) in kg/m³, T in K, B in hPa (IEC 61400-12-1 §8.1).

    Parameters
    ----------
    temperature_K, pressure_hPa : float, array or SX/MX
        Air temperature T in K and pressure B in hPa (both > 0).

    Returns
    -------
    float, array or SX/MX
        Density ρ in kg/m³.
    """
    require_positive("temperature_K", temperature_K)
    require_positive("pressure_hPa", pressure_hPa)
    return RHO_STANDARD_KG_M3 * (ISA_T0_K / temperature_K) * (pressure_hPa / 1013.3)


def _check_troposphere(altitude_m) -> None:
    check_entries("altitude_m", altitude_m, lambda a: (a >= 0) & (a <= ISA_TROPOPAUSE_M),
           f"within the ISA troposphere 0 ... {ISA_TROPOPAUSE_M:g} m")


def isa_temperature_K(altitude_m):
    """ISA temperature T = 288.15 − 0.0065 h in K for 0 ≤ h ≤ 11 000 m (ISO 2533).

    Parameters
    ----------
    altitude_m : float, array or SX/MX
        Altitude h in m, within the troposphere.

    Returns
    -------
    float, array or SX/MX
        Temperature T in K.
    """
    _check_troposphere(altitude_m)
    return ISA_T0_K - ISA_LAPSE_K_M * altitude_m


def isa_pressure_Pa(altitude_m):
    """ISA pressure p = 101 325 (T/288.15)^(g0/(R L)) in Pa, exponent 5.2559 (ISO 2533).

    Parameters
    ----------
    altitude_m : float, array or SX/MX
        Altitude h in m, 0 ≤ h ≤ 11 000 m.

    Returns
    -------
    float, array or SX/MX
        Pressure p in Pa.
    """
    exponent = G0_M_S2 / (R_AIR_J_KGK * ISA_LAPSE_K_M)
    return ISA_P0_PA * power(isa_temperature_K(altitude_m) / ISA_T0_K, exponent)


def air_density_isa(altitude_m):
    """ISA density in kg/m³: p/(R T) = 1.225 (1 − 2.25577e-5 h)^4.2559 for 0 ≤ h ≤ 11 km.

    Parameters
    ----------
    altitude_m : float, array or SX/MX
        Altitude h in m, 0 ≤ h ≤ 11 000 m.

    Returns
    -------
    float, array or SX/MX
        Density ρ in kg/m³.
    """
    return isa_pressure_Pa(altitude_m) / (R_AIR_J_KGK * isa_temperature_K(altitude_m))


# --- shear ------------------------------------------------------------------------------------


def shear_power_law(v_ref_m_s, z_m, z_ref_m, alpha):
    """Wind speed in m/s at height z: v_ref (z/z_ref)^α (Hellman law, seed 000 §3 ref. [23]).

    Parameters
    ----------
    v_ref_m_s : float, array or SX/MX
        Speed v_ref in m/s at the reference height (≥ 0).
    z_m, z_ref_m : float, array or SX/MX
        Height z and reference height z_ref in m (> 0).
    alpha : float, array or SX/MX
        Hellman exponent α (dimensionless).

    Returns
    -------
    float, array or SX/MX
        Speed v(z) in m/s.
    """
    require_nonnegative("v_ref_m_s", v_ref_m_s)
    require_positive("z_m", z_m)
    require_positive("z_ref_m", z_ref_m)
    require_finite("alpha", alpha)
    return v_ref_m_s * power(z_m / z_ref_m, alpha)


def _above(name: str, z, floor, floor_name: str) -> None:
    if not is_symbolic(z, floor):
        check_entries(name, z, lambda a: a > numeric_or_none(floor), f"> {floor_name} = {floor}")


def shear_log_law(v_ref_m_s, z_m, z_ref_m, roughness_m, displacement_m=0.0):
    """Wind speed in m/s at z from the neutral log law u = (u*/κ) ln((z − d)/z_0), scaled to v_ref.

    v(z) = v_ref ln((z − d)/z_0) / ln((z_ref − d)/z_0); both heights must exceed d + z_0.

    Parameters
    ----------
    v_ref_m_s : float, array or SX/MX
        Speed v_ref in m/s at the reference height (≥ 0).
    z_m, z_ref_m : float, array or SX/MX
        Height z and reference height z_ref in m.
    roughness_m, displacement_m : float, array or SX/MX
        Roughness length z_0 (> 0) and displacement height d (≥ 0, default 0) in m.

    Returns
    -------
    float, array or SX/MX
        Speed v(z) in m/s.
    """
    require_nonnegative("v_ref_m_s", v_ref_m_s)
    require_positive("roughness_m", roughness_m)
    require_nonnegative("displacement_m", displacement_m)
    floor = roughness_m + displacement_m
    _above("z_m", z_m, floor, "displacement_m + roughness_m")
    _above("z_ref_m", z_ref_m, floor, "displacement_m + roughness_m")
    return v_ref_m_s * log((z_m - displacement_m) / roughness_m) / log(
        (z_ref_m - displacement_m) / roughness_m)


def friction_velocity_m_s(v_m_s, z_m, roughness_m, displacement_m=0.0):
    """Friction velocity u* = κ v / ln((z − d)/z_0) in m/s, κ = 0.4 (the log law solved for u*).

    Parameters
    ----------
    v_m_s : float, array or SX/MX
        Speed v in m/s at height z.
    z_m : float, array or SX/MX
        Height z in m (> d + z_0).
    roughness_m, displacement_m : float, array or SX/MX
        Roughness length z_0 and displacement height d (default 0) in m.

    Returns
    -------
    float, array or SX/MX
        Friction velocity u* in m/s.
    """
    require_nonnegative("v_m_s", v_m_s)
    require_positive("roughness_m", roughness_m)
    require_nonnegative("displacement_m", displacement_m)
    _above("z_m", z_m, roughness_m + displacement_m, "displacement_m + roughness_m")
    return VON_KARMAN * v_m_s / log((z_m - displacement_m) / roughness_m)


def hellman_exponent_from_roughness(z_m, roughness_m):
    """Hellman exponent α = 1/ln(z/z_0): the log law's local slope d ln v/d ln z at z (d = 0).

    Parameters
    ----------
    z_m, roughness_m : float, array or SX/MX
        Height z and roughness length z_0 in m (z > z_0 > 0).

    Returns
    -------
    float, array or SX/MX
        Exponent α (dimensionless).
    """
    require_positive("roughness_m", roughness_m)
    _above("z_m", z_m, roughness_m, "roughness_m")
    return 1.0 / log(z_m / roughness_m)


def roughness_length_m(terrain: str) -> float:
    """Roughness length z_0 in m for a terrain name of :data:`ROUGHNESS_LENGTH_M`.

    Parameters
    ----------
    terrain : str
        A key of :data:`ROUGHNESS_LENGTH_M` ("sea", "grass", ...).

    Returns
    -------
    float
        z_0 in m.
    """
    return lookup(ROUGHNESS_LENGTH_M, terrain, "terrain")


def hellman_exponent(terrain: str, stability: str = "neutral") -> float:
    """Hellman exponent α (dimensionless) from :data:`HELLMAN_EXPONENT` by terrain and stability.

    Parameters
    ----------
    terrain : str
        "open_water", "flat_coast" or "built_up".
    stability : str, optional
        "unstable", "neutral" (default) or "stable".

    Returns
    -------
    float
        Exponent α (dimensionless).
    """
    return lookup(lookup(HELLMAN_EXPONENT, terrain, "terrain"), stability, "stability")


# --- speed distributions ----------------------------------------------------------------------


def weibull_cdf(v_m_s, scale_m_s, shape):
    """Weibull F(V) = 1 − exp(−(V/A)^k), V ≥ 0 in m/s, A in m/s (IEC 61400-12-1 §8.3).

    Parameters
    ----------
    v_m_s, scale_m_s : float, array or SX/MX
        Speed V (≥ 0) and scale A (> 0) in m/s.
    shape : float, array or SX/MX
        Shape k (dimensionless, > 0).

    Returns
    -------
    float, array or SX/MX
        F(V), dimensionless in [0, 1).
    """
    require_nonnegative("v_m_s", v_m_s)
    require_positive("scale_m_s", scale_m_s)
    require_positive("shape", shape)
    v_m_s = column_if_symbolic(v_m_s, scale_m_s, shape)
    return 1.0 - exp(-power(v_m_s / scale_m_s, shape))


def weibull_pdf(v_m_s, scale_m_s, shape):
    """Weibull density f(V) = (k/A)(V/A)^(k−1) exp(−(V/A)^k) in s/m (derivative of the cdf).

    Parameters
    ----------
    v_m_s, scale_m_s : float, array or SX/MX
        Speed V (≥ 0) and scale A (> 0) in m/s.
    shape : float, array or SX/MX
        Shape k (dimensionless, > 0).

    Returns
    -------
    float, array or SX/MX
        f(V) in s/m.
    """
    require_nonnegative("v_m_s", v_m_s)
    require_positive("scale_m_s", scale_m_s)
    require_positive("shape", shape)
    v_m_s = column_if_symbolic(v_m_s, scale_m_s, shape)
    x = v_m_s / scale_m_s
    return (shape / scale_m_s) * power(x, shape - 1.0) * exp(-power(x, shape))


def weibull_scale_from_mean(mean_m_s: float, shape: float) -> float:
    """Weibull scale A = V̄ / Γ(1 + 1/k) in m/s (mean of the Weibull law; numeric only).

    Parameters
    ----------
    mean_m_s : float
        Mean speed V̄ in m/s (> 0).
    shape : float
        Shape k (dimensionless, > 0).

    Returns
    -------
    float
        Scale A in m/s.
    """
    require_positive("mean_m_s", mean_m_s)
    require_positive("shape", shape)
    if is_symbolic(mean_m_s, shape):
        raise ValueError("weibull_scale_from_mean is numeric only (Γ has no CasADi form)")
    return float(mean_m_s) / math.gamma(1.0 + 1.0 / float(shape))


def rayleigh_cdf(v_m_s, mean_m_s):
    """Rayleigh F(V) = 1 − exp(−(π/4)(V/V_ave)²), V and V_ave in m/s (IEC 61400-12-1 §8.3).

    Parameters
    ----------
    v_m_s, mean_m_s : float, array or SX/MX
        Speed V (≥ 0) and mean speed V_ave (> 0) in m/s.

    Returns
    -------
    float, array or SX/MX
        F(V), dimensionless in [0, 1).
    """
    require_nonnegative("v_m_s", v_m_s)
    require_positive("mean_m_s", mean_m_s)
    v_m_s = column_if_symbolic(v_m_s, mean_m_s)
    return 1.0 - exp(-(math.pi / 4.0) * (v_m_s / mean_m_s) ** 2)


def rayleigh_pdf(v_m_s, mean_m_s):
    """Rayleigh density f(V) = (π/2)(V/V_ave²) exp(−(π/4)(V/V_ave)²) in s/m.

    Parameters
    ----------
    v_m_s, mean_m_s : float, array or SX/MX
        Speed V (≥ 0) and mean speed V_ave (> 0) in m/s.

    Returns
    -------
    float, array or SX/MX
        f(V) in s/m.
    """
    require_nonnegative("v_m_s", v_m_s)
    require_positive("mean_m_s", mean_m_s)
    v_m_s = column_if_symbolic(v_m_s, mean_m_s)
    return (math.pi / 2.0) * v_m_s / mean_m_s**2 * exp(-(math.pi / 4.0) * (v_m_s / mean_m_s) ** 2)


# --- IEC 61400-12-1 method of bins ------------------------------------------------------------


def bin_edges_m_s(v_min_m_s: float, v_max_m_s: float, width_m_s: float = 0.5) -> np.ndarray:
    """Bin edges v_min, v_min + w, ... up to the first edge ≥ v_max, in m/s (IEC: w = 0.5 m/s).

    Parameters
    ----------
    v_min_m_s, v_max_m_s, width_m_s : float
        First edge, the speed the last edge must reach, and the bin width w (default 0.5), in m/s.

    Returns
    -------
    numpy.ndarray
        The edges in m/s.
    """
    require_nonnegative("v_min_m_s", v_min_m_s)
    require_positive("width_m_s", width_m_s)
    check_entries("v_max_m_s", v_max_m_s, lambda a: a > v_min_m_s, f"> v_min_m_s = {v_min_m_s}")
    n = math.ceil((v_max_m_s - v_min_m_s) / width_m_s - 1e-9)
    return v_min_m_s + width_m_s * np.arange(n + 1)


def bin_centres_m_s(v_min_m_s: float, v_max_m_s: float, width_m_s: float = 0.5) -> np.ndarray:
    """Mid-points of :func:`bin_edges_m_s` in m/s: the speeds V_i a power curve is reported at.

    Parameters
    ----------
    v_min_m_s, v_max_m_s, width_m_s : float
        As for :func:`bin_edges_m_s`, in m/s.

    Returns
    -------
    numpy.ndarray
        The bin centres in m/s.
    """
    edges = bin_edges_m_s(v_min_m_s, v_max_m_s, width_m_s)
    return 0.5 * (edges[:-1] + edges[1:])


def _check_bins(bin_speeds_m_s) -> np.ndarray:
    if is_symbolic(bin_speeds_m_s):
        raise ValueError("bin_speeds_m_s must be numeric (the bins are fixed by the data)")
    v = np.asarray(to_numpy(bin_speeds_m_s), dtype=float).ravel()
    if v.size < 2 or not np.all(np.isfinite(v)) or v[0] < 0 or np.any(np.diff(v) <= 0):
        raise ValueError(
            f"bin_speeds_m_s must hold >= 2 finite, >= 0, strictly increasing speeds; got {v}")
    return v


def _bin_weights(bin_speeds_m_s, cdf):
    """w_j with Σ_i [F(V_i) − F(V_{i−1})](P_{i−1} + P_i)/2 = Σ_j w_j P_j, given P_0 = 0."""
    v = _check_bins(bin_speeds_m_s)
    v0 = max(0.0, v[0] - (v[1] - v[0]))
    cdf_values = vertcat(*[cdf(float(s)) for s in np.concatenate(([v0], v))])
    dF = cdf_values[1:] - cdf_values[:-1]
    return 0.5 * (dF + vertcat(dF[1:], 0.0)), v


def aep_method_of_bins_J(bin_speeds_m_s, power_W, cdf: Callable, hours_per_year=8760.0):
    """Annual energy production in J by the method of bins (IEC 61400-12-1 §8.3).

    AEP = N_h · 3600 · Σ_{i=1..N} [F(V_i) − F(V_{i−1})] (P_{i−1} + P_i)/2.  As the standard sets,
    the sum starts at V_0 = V_1 − ΔV (ΔV = V_2 − V_1, floored at 0 m/s) with P_0 = 0 W, and nothing
    is counted above V_N (the "measured" AEP: extend the curve to cut-out for the extrapolated one).
    Linear in ``power_W``.

    Parameters
    ----------
    bin_speeds_m_s : array_like
        Numeric bin speeds V_i in m/s (≥ 2, increasing).
    power_W : array_like or SX/MX
        P_i in W (numpy or a CasADi vector of the same length).
    cdf : callable
        v (float, m/s) → F(v), numeric or CasADi (e.g. ``lambda v: rayleigh_cdf(v, 5.0)``).
    hours_per_year : float, optional
        N_h in h (default 8760).

    Returns
    -------
    float or SX/MX
        AEP in J.
    """
    require_positive("hours_per_year", hours_per_year)
    weights, v = _bin_weights(bin_speeds_m_s, cdf)
    if is_symbolic(power_W):
        p = ca.vec(power_W)
    else:
        p = np.asarray(to_numpy(power_W), dtype=float).ravel()
        require_finite("power_W", p)
    if p.shape[0] != v.size:
        raise ValueError(f"power_W must have one entry per bin ({v.size}); got {p.shape[0]}")
    if is_symbolic(p, weights):
        energy = ca.dot(column_if_symbolic(weights, p, weights), column_if_symbolic(p, p, weights))
    else:
        energy = float(np.dot(weights, p))
    return hours_per_year * SECONDS_PER_HOUR * energy


def power_curve_capacity_factor(bin_speeds_m_s, power_W, cdf: Callable, rated_power_W):
    """Capacity factor AEP / (P_rated · 8760 h), dimensionless (AEP of IEC 61400-12-1 §8.3).

    Parameters
    ----------
    bin_speeds_m_s, power_W, cdf
        As for :func:`aep_method_of_bins_J` (m/s, W).
    rated_power_W : float or SX/MX
        Rated power P_rated in W.

    Returns
    -------
    float or SX/MX
        Capacity factor (dimensionless).
    """
    require_positive("rated_power_W", rated_power_W)
    aep_J = aep_method_of_bins_J(bin_speeds_m_s, power_W, cdf)
    return aep_J / (rated_power_W * 8760.0 * SECONDS_PER_HOUR)
