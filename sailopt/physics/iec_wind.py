"""IEC 61400 wind conditions: small-turbine classes, extreme winds, turbulence and gusts.

The IEC 61400-2 classes and their extreme winds V_e50 and V_e1, the IEC 61400-1 normal
turbulence model, the Kaimal spectra and turbulence time series, the extreme operating gust and
the seeds' pulsating wind. The gusts and the pulsating wind evaluate on floats / numpy arrays and
on CasADi symbols via :mod:`sailopt.backend`; table look-ups and the turbulence time series are
numeric only.

Sources: IEC 61400-1 ed.3 §6.3 and its informative Kaimal annex, IEC 61400-2 (small-turbine
classes), as quoted in the project's physics.md [std] (clause numbers to be checked against the
purchased texts); seed 000 §3 (the "pulsating load"), seed 001 §4 (pulsation period).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import casadi as ca
import numpy as np

from sailopt.backend import is_symbolic, power, sin, to_numpy
from sailopt.physics.inputs import (
    column_if_symbolic,
    elementwise_min,
    lookup,
    require_finite,
    require_nonnegative,
    require_positive,
)

# --- constants --------------------------------------------------------------------------------

IEC61400_1_IREF = MappingProxyType({"A+": 0.18, "A": 0.16, "B": 0.14, "C": 0.12})
"""Turbulence intensity I_ref at 15 m/s by category, IEC 61400-1 ed.4 table 1 (A+ new in ed.4)."""

KAIMAL_SIGMA_RATIO = MappingProxyType({"u": 1.0, "v": 0.8, "w": 0.5})
"""σ_k / σ_1 for the longitudinal, lateral, vertical components (IEC 61400-1 Kaimal model)."""
KAIMAL_LENGTH_RATIO = MappingProxyType({"u": 8.1, "v": 2.7, "w": 0.66})
"""Integral scale L_k / Λ_1 per component (IEC 61400-1 Kaimal model table)."""

EOG_PERIOD_S = 10.5
"""Duration T of the extreme operating gust, IEC 61400-1 ed.3 §6.3.2.2."""


# --- IEC 61400-2 small wind turbine classes ---------------------------------------------------


@dataclass(frozen=True)
class IEC61400_2Class:
    """An IEC 61400-2 §6.2 wind class at hub height.

    V_ref (10-min extreme, 50-year recurrence) and V_ave in m/s, turbulence intensity I_15 at
    15 m/s and slope parameter a (dimensionless).  Class "S": construct with the designer's values.

    Parameters
    ----------
    name : str
        The class name ("I".."IV", or "S").
    v_ref_m_s, v_ave_m_s : float
        Reference and annual average speed in m/s (V_ave < V_ref).
    turbulence_I15, turbulence_a : float, optional
        I_15 (default 0.18) and a (default 2), dimensionless.
    """

    name: str
    v_ref_m_s: float
    v_ave_m_s: float
    turbulence_I15: float = 0.18
    turbulence_a: float = 2.0

    def __post_init__(self):
        for field in ("v_ref_m_s", "v_ave_m_s", "turbulence_I15", "turbulence_a"):
            value = getattr(self, field)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (
                    math.isfinite(value) and value > 0):
                raise ValueError(f"IEC61400_2Class.{field} must be a finite number > 0; got "
                                 f"{value!r}")
        if self.v_ave_m_s >= self.v_ref_m_s:
            raise ValueError(f"IEC61400_2Class.v_ave_m_s must be < v_ref_m_s = {self.v_ref_m_s}; "
                             f"got {self.v_ave_m_s}")


_IEC61400_2_VREF_M_S = MappingProxyType({"I": 50.0, "II": 42.5, "III": 37.5, "IV": 30.0})


def iec61400_2_class(name: str) -> IEC61400_2Class:
    """Standard class "I".."IV" of IEC 61400-2 table 1 (V_ave = 0.2 V_ref, I_15 = 0.18, a = 2).

    Parameters
    ----------
    name : str
        "I", "II", "III" or "IV".

    Returns
    -------
    IEC61400_2Class
        The class.
    """
    v_ref = lookup(_IEC61400_2_VREF_M_S, name, "IEC 61400-2 class name")
    return IEC61400_2Class(name=name, v_ref_m_s=v_ref, v_ave_m_s=0.2 * v_ref)


def extreme_wind_ve50_m_s(wind_class: IEC61400_2Class, z_m, z_hub_m):
    """50-year extreme (3 s) wind V_e50 = 1.4 V_ref (z/z_hub)^0.11 in m/s (IEC 61400-2 §6.3.2.1).

    Parameters
    ----------
    wind_class : IEC61400_2Class
        The class (its V_ref).
    z_m, z_hub_m : float, array or SX/MX
        Height z and hub height in m.

    Returns
    -------
    float, array or SX/MX
        V_e50 in m/s.
    """
    require_positive("z_m", z_m)
    require_positive("z_hub_m", z_hub_m)
    return 1.4 * wind_class.v_ref_m_s * power(z_m / z_hub_m, 0.11)


def extreme_wind_ve1_m_s(wind_class: IEC61400_2Class, z_m, z_hub_m):
    """1-year extreme wind V_e1 = 0.75 V_e50 in m/s (IEC 61400-2 §6.3.2.1; 61400-1 uses 0.8).

    Parameters
    ----------
    wind_class : IEC61400_2Class
        The class (its V_ref).
    z_m, z_hub_m : float, array or SX/MX
        Height z and hub height in m.

    Returns
    -------
    float, array or SX/MX
        V_e1 in m/s.
    """
    return 0.75 * extreme_wind_ve50_m_s(wind_class, z_m, z_hub_m)


def normal_turbulence_sigma1_iec61400_2(v_hub_m_s, I15=0.18, a=2.0):
    """Longitudinal σ_1 = I_15 (15 + a V_hub)/(a + 1) in m/s (IEC 61400-2 §6.3.1.3, NTM).

    Parameters
    ----------
    v_hub_m_s : float, array or SX/MX
        Hub-height speed V_hub in m/s.
    I15, a : float, array or SX/MX
        Turbulence intensity at 15 m/s (default 0.18) and slope (default 2), dimensionless.

    Returns
    -------
    float, array or SX/MX
        σ_1 in m/s.
    """
    require_nonnegative("v_hub_m_s", v_hub_m_s)
    require_positive("I15", I15)
    require_positive("a", a)
    return I15 * (15.0 + a * v_hub_m_s) / (a + 1.0)


# --- IEC 61400-1 turbulence and gusts ---------------------------------------------------------


def turbulence_category_iref(category: str) -> float:
    """Reference turbulence intensity I_ref (dimensionless) of category "A+", "A", "B" or "C".

    Parameters
    ----------
    category : str
        The IEC 61400-1 turbulence category.

    Returns
    -------
    float
        I_ref (dimensionless).
    """
    return lookup(IEC61400_1_IREF, category, "turbulence category")


def normal_turbulence_sigma1_iec61400_1(v_hub_m_s, i_ref):
    """Longitudinal σ_1 = I_ref (0.75 V_hub + 5.6) in m/s (IEC 61400-1 ed.3 §6.3.1.3, NTM).

    Parameters
    ----------
    v_hub_m_s : float, array or SX/MX
        Hub-height speed V_hub in m/s.
    i_ref : float, array or SX/MX
        Reference turbulence intensity I_ref (dimensionless).

    Returns
    -------
    float, array or SX/MX
        σ_1 in m/s.
    """
    require_nonnegative("v_hub_m_s", v_hub_m_s)
    require_positive("i_ref", i_ref)
    return i_ref * (0.75 * v_hub_m_s + 5.6)


def turbulence_scale_m(z_hub_m):
    """Turbulence scale parameter Λ_1 = 0.7 min(z_hub, 60 m) in m (IEC 61400-1 ed.3 §6.3).

    Parameters
    ----------
    z_hub_m : float, array or SX/MX
        Hub height in m.

    Returns
    -------
    float, array or SX/MX
        Λ_1 in m.
    """
    require_positive("z_hub_m", z_hub_m)
    return 0.7 * elementwise_min(z_hub_m, 60.0)


def kaimal_sigma_m_s(sigma1_m_s, component: str = "u"):
    """Standard deviation σ_k in m/s of component "u", "v" or "w" (IEC 61400-1 Kaimal model).

    Parameters
    ----------
    sigma1_m_s : float, array or SX/MX
        Longitudinal σ_1 in m/s.
    component : str, optional
        "u" (default), "v" or "w".

    Returns
    -------
    float, array or SX/MX
        σ_k in m/s.
    """
    require_nonnegative("sigma1_m_s", sigma1_m_s)
    return lookup(KAIMAL_SIGMA_RATIO, component, "component") * sigma1_m_s


def kaimal_length_scale_m(z_hub_m, component: str = "u"):
    """Integral scale L_k = (8.1, 2.7, 0.66) Λ_1 in m of component "u", "v", "w" (IEC 61400-1).

    Parameters
    ----------
    z_hub_m : float, array or SX/MX
        Hub height in m.
    component : str, optional
        "u" (default), "v" or "w".

    Returns
    -------
    float, array or SX/MX
        L_k in m.
    """
    return lookup(KAIMAL_LENGTH_RATIO, component, "component") * turbulence_scale_m(z_hub_m)


def kaimal_psd(f_Hz, v_hub_m_s, sigma_m_s, length_scale_m):
    """One-sided Kaimal spectrum S(f) = (4σ²L/V)/(1 + 6fL/V)^(5/3) in m²/s (IEC 61400-1).

    ∫_0^∞ S df = σ².

    Parameters
    ----------
    f_Hz : float, array or SX/MX
        Frequency f in Hz.
    v_hub_m_s, sigma_m_s : float, array or SX/MX
        Hub-height speed V_hub and the component's σ in m/s.
    length_scale_m : float, array or SX/MX
        Integral scale L in m.

    Returns
    -------
    float, array or SX/MX
        S(f) in m²/s.
    """
    require_nonnegative("f_Hz", f_Hz)
    require_positive("v_hub_m_s", v_hub_m_s)
    require_nonnegative("sigma_m_s", sigma_m_s)
    require_positive("length_scale_m", length_scale_m)
    f_Hz = column_if_symbolic(f_Hz, v_hub_m_s, sigma_m_s, length_scale_m)
    time_scale_s = length_scale_m / v_hub_m_s
    return 4.0 * sigma_m_s**2 * time_scale_s / power(1.0 + 6.0 * f_Hz * time_scale_s, 5.0 / 3.0)


def kaimal_time_series(duration_s: float, dt_s: float, v_hub_m_s: float, sigma_m_s: float,
                       length_scale_m: float, seed: int):
    """Longitudinal wind u(t) in m/s with a Kaimal spectrum, by inverse FFT (numeric only).

    N = round(duration/dt) samples t = 0, dt, ... .  u = V_hub + Σ_k A_k
    cos(2π f_k t + φ_k) over the Fourier frequencies f_k = k/(N dt), 0 < k < N/2, with deterministic
    amplitudes A_k = sqrt(2 S(f_k) Δf) and phases φ_k uniform on [0, 2π) from
    ``numpy.random.default_rng(seed)``.  Not rescaled: by Parseval the sample variance is exactly
    Σ S(f_k) Δf, i.e. σ² less the spectrum below ≈ Δf/2 and above Nyquist (≈ (2 L/V + ...) / T,
    a few % for hour-long records).  The series is periodic in its duration.

    Parameters
    ----------
    duration_s, dt_s : float
        Record length and sample step in s (≥ 8 samples).
    v_hub_m_s, sigma_m_s : float
        Mean speed V_hub and σ in m/s.
    length_scale_m : float
        Integral scale L in m.
    seed : int
        Seed of the phases (≥ 0).

    Returns
    -------
    t_s : numpy.ndarray
        Sample times in s.
    u_m_s : numpy.ndarray
        Wind speed in m/s.
    """
    require_positive("duration_s", duration_s)
    require_positive("dt_s", dt_s)
    require_positive("v_hub_m_s", v_hub_m_s)
    require_nonnegative("sigma_m_s", sigma_m_s)
    require_positive("length_scale_m", length_scale_m)
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be an int >= 0; got {seed!r}")
    n = int(round(duration_s / dt_s))
    if n < 8:
        raise ValueError(f"duration_s / dt_s must give >= 8 samples; got {duration_s}/{dt_s}")
    df_Hz = 1.0 / (n * dt_s)
    k = np.arange(1, (n - 1) // 2 + 1)  # excludes DC and, for even n, the Nyquist bin
    amplitude = np.sqrt(2.0 * kaimal_psd(k * df_Hz, v_hub_m_s, sigma_m_s, length_scale_m) * df_Hz)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, k.size)
    spectrum = np.zeros(n // 2 + 1, dtype=complex)
    spectrum[k] = 0.5 * n * amplitude * np.exp(1j * phase)  # irfft divides by n
    return dt_s * np.arange(n), v_hub_m_s + np.fft.irfft(spectrum, n=n)


def extreme_operating_gust_amplitude_m_s(v_hub_m_s, sigma1_m_s, v_e1_m_s, rotor_diameter_m,
                                         length_scale_m):
    """EOG magnitude V_gust = min{1.35 (V_e1 − V_hub); 3.3 σ_1/(1 + 0.1 D/Λ_1)} in m/s.

    IEC 61400-1 ed.3 §6.3.2.2; D is the rotor (here: sail) diameter, Λ_1 the turbulence
    scale parameter of :func:`turbulence_scale_m`, both in m.

    Parameters
    ----------
    v_hub_m_s, sigma1_m_s, v_e1_m_s : float, array or SX/MX
        Hub speed V_hub, σ_1 and the 1-year extreme V_e1, in m/s.
    rotor_diameter_m, length_scale_m : float, array or SX/MX
        D and Λ_1 in m.

    Returns
    -------
    float, array or SX/MX
        V_gust in m/s.
    """
    require_nonnegative("v_hub_m_s", v_hub_m_s)
    require_nonnegative("sigma1_m_s", sigma1_m_s)
    require_positive("v_e1_m_s", v_e1_m_s)
    require_positive("rotor_diameter_m", rotor_diameter_m)
    require_positive("length_scale_m", length_scale_m)
    return elementwise_min(1.35 * (v_e1_m_s - v_hub_m_s),
                 3.3 * sigma1_m_s / (1.0 + 0.1 * rotor_diameter_m / length_scale_m))


def extreme_operating_gust(t_s, v_hub_m_s, sigma1_m_s, v_e1_m_s, rotor_diameter_m,
                           length_scale_m, period_s=EOG_PERIOD_S):
    """Wind speed in m/s during the IEC 61400-1 extreme operating gust (ed.3 §6.3.2.2).

    V(t) = V_hub − 0.37 V_gust sin(3πt/T)(1 − cos(2πt/T)) for 0 ≤ t ≤ T, V_hub otherwise: a dip,
    a rise to V_hub + 0.74 V_gust at t = T/2, a dip, symmetric about T/2.  t in s (CasADi-capable;
    the switch at 0 and T is C¹ since the shape and its slope vanish there).

    Parameters
    ----------
    t_s : float, array or SX/MX
        Time t in s.
    v_hub_m_s, sigma1_m_s, v_e1_m_s, rotor_diameter_m, length_scale_m
        As for :func:`extreme_operating_gust_amplitude_m_s` (m/s, m).
    period_s : float, optional
        Gust duration T in s (default 10.5).

    Returns
    -------
    float, array or SX/MX
        V(t) in m/s.
    """
    require_finite("t_s", t_s)
    require_positive("period_s", period_s)
    gust = extreme_operating_gust_amplitude_m_s(v_hub_m_s, sigma1_m_s, v_e1_m_s,
                                                rotor_diameter_m, length_scale_m)
    return v_hub_m_s - 0.37 * gust * _eog_shape(t_s, period_s, v_hub_m_s, sigma1_m_s, v_e1_m_s,
                                                rotor_diameter_m, length_scale_m)


def _eog_shape(t_s, period_s, *others):
    """sin(3πt/T)(1 − cos(2πt/T)) on 0 ≤ t ≤ T and 0 outside, for numeric or symbolic t."""
    if is_symbolic(t_s, period_s):
        phase = t_s / period_s
        shape = ca.sin(3.0 * math.pi * phase) * (1.0 - ca.cos(2.0 * math.pi * phase))
        return ca.if_else(ca.logic_and(t_s >= 0, t_s <= period_s), shape, 0.0)
    t = np.asarray(to_numpy(t_s), dtype=float)
    phase = t / period_s
    shape = np.sin(3.0 * math.pi * phase) * (1.0 - np.cos(2.0 * math.pi * phase))
    window = np.where((t >= 0) & (t <= period_s), shape, 0.0)
    if window.ndim == 0:
        return float(window)
    return column_if_symbolic(window, *others)


def pulsating_wind(t_s, mean_m_s, amplitude_m_s, period_s):
    """Sinusoidal wind v(t) = V̄ + ΔV sin(2πt/T) in m/s: the seeds' "pulsating load".

    Seed 000 §3 (v_W is the expectation of a pulsating wind) and seed 001 §4 (only the
    low-frequency component with period H, forward stroke T_1 = H/2).

    Parameters
    ----------
    t_s : float, array or SX/MX
        Time t in s.
    mean_m_s, amplitude_m_s : float, array or SX/MX
        Mean V̄ and amplitude ΔV (≥ 0) in m/s.
    period_s : float, array or SX/MX
        Period T in s.

    Returns
    -------
    float, array or SX/MX
        v(t) in m/s.
    """
    require_finite("t_s", t_s)
    require_finite("mean_m_s", mean_m_s)
    require_nonnegative("amplitude_m_s", amplitude_m_s)
    require_positive("period_s", period_s)
    t_s = column_if_symbolic(t_s, mean_m_s, amplitude_m_s, period_s)
    return mean_m_s + amplitude_m_s * sin(2.0 * math.pi * t_s / period_s)
