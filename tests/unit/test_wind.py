"""Physics checks of sailopt.physics.wind: air, shear, distributions, AEP, IEC, turbulence."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy import integrate

from sailopt.physics import iec_wind
from sailopt.physics import wind as w

X = ca.SX.sym("x")


def _eval(expr, sym, value):
    """Evaluate a CasADi expression of one symbol at a numeric value, as a numpy array."""
    return np.asarray(ca.Function("f", [sym], [expr])(value)).ravel()


# --- air density ------------------------------------------------------------------------------


@pytest.mark.parametrize(("altitude_m", "rho"), [(0.0, 1.225), (1000.0, 1.112), (2000.0, 1.007)])
def test_isa_density_matches_table(altitude_m, rho):
    """ISA troposphere ρ(h) = 1.225 (1 − 2.25577e-5 h)^4.2559: physics.md values to their rounding
    (the closed form gives 1.0065 at 2000 m, quoted as 1.007)."""
    assert w.air_density_isa(altitude_m) == pytest.approx(rho, abs=1e-3)
    closed_form = 1.225 * (1.0 - 2.25577e-5 * altitude_m) ** 4.2559
    assert w.air_density_isa(altitude_m) == pytest.approx(closed_form, rel=2e-5)


def test_isa_state_is_ideal_gas_and_standard_at_sea_level():
    """ISA: T(0) = 288.15 K, p(0) = 101 325 Pa, ρ = p/(R T) at every height; T falls 6.5 K/km."""
    h = np.array([0.0, 3000.0, 11000.0])
    temperature = w.isa_temperature_K(h)
    assert temperature == pytest.approx([288.15, 268.65, 216.65])
    assert w.isa_pressure_Pa(0.0) == pytest.approx(101325.0)
    assert w.air_density_isa(h) == pytest.approx(
        w.air_density_ideal_gas(w.isa_pressure_Pa(h), temperature))


@pytest.mark.parametrize("altitude_m", [-1.0, 11001.0, float("nan")])
def test_isa_rejects_outside_troposphere(altitude_m):
    with pytest.raises(ValueError, match="altitude_m"):
        w.air_density_isa(altitude_m)


@pytest.mark.parametrize(("temperature_K", "rho"), [(273.15, 1.292), (303.15, 1.164)])
def test_density_at_0_and_30_celsius(temperature_K, rho):
    """Ideal gas ρ = 101 325/(287.05 T) at sea-level pressure: 1.292 at 0 °C, 1.164 at 30 °C."""
    assert w.air_density_ideal_gas(101325.0, temperature_K) == pytest.approx(rho, abs=5e-4)


def test_iec_density_equals_ideal_gas_up_to_rounding():
    """IEC 61400-12-1: 1.225·(288.15/T)(B/1013.3) = 100 B/(287.05 T) up to the rounding of
    1.225 kg/m³ and 1013.3 hPa: the ratio is 1.225·288.15·287.05/101 330 = 1 − 6e-5."""
    temperature = np.array([263.15, 288.15, 313.15])
    pressure_hPa = np.array([950.0, 1013.3, 1040.0])
    ratio = w.air_density_iec(temperature, pressure_hPa) / w.air_density_ideal_gas(
        100.0 * pressure_hPa, temperature)
    assert ratio == pytest.approx(1.225 * 288.15 * 287.05 / 101330.0, rel=1e-12)
    assert np.all(np.abs(ratio - 1.0) < 1e-4)


def test_density_symbolic_matches_numeric():
    for f, value in ((w.air_density_isa, 1500.0), (lambda t: w.air_density_iec(t, 990.0), 280.0)):
        assert _eval(f(X), X, value) == pytest.approx(f(value), rel=1e-12)


def test_density_rejects_bad_input():
    with pytest.raises(ValueError, match="temperature_K"):
        w.air_density_ideal_gas(101325.0, -5.0)
    with pytest.raises(ValueError, match="pressure_hPa"):
        w.air_density_iec(288.15, 0.0)


# --- shear ------------------------------------------------------------------------------------


def test_log_law_at_reference_height_returns_reference_speed():
    """v(z_ref) = v_ref ln((z_ref−d)/z0)/ln((z_ref−d)/z0) = v_ref, any z0 and d."""
    assert w.shear_log_law(6.0, 10.0, 10.0, 0.03) == pytest.approx(6.0)
    assert w.shear_log_law(6.0, 25.0, 25.0, 1.0, displacement_m=5.0) == pytest.approx(6.0)


def test_log_law_recovers_friction_velocity():
    """u = (u*/κ) ln(z/z0): the u* from one height reproduces the speed at any other height."""
    u_star = w.friction_velocity_m_s(5.0, 10.0, 0.1)
    assert u_star == pytest.approx(0.4 * 5.0 / math.log(100.0))
    v_40 = w.shear_log_law(5.0, 40.0, 10.0, 0.1)
    assert u_star / 0.4 * math.log(40.0 / 0.1) == pytest.approx(v_40)


def test_hellman_exponent_is_local_slope_of_log_law():
    """d ln v/d ln z of v ∝ ln(z/z0) is 1/ln(z/z0): central difference in ln z at z = 10 m."""
    z, z0, h = 10.0, 0.03, 1e-4
    slope = (math.log(w.shear_log_law(1.0, z * math.exp(h), z, z0))
             - math.log(w.shear_log_law(1.0, z * math.exp(-h), z, z0))) / (2 * h)
    assert slope == pytest.approx(w.hellman_exponent_from_roughness(z, z0), rel=1e-7)


@pytest.mark.parametrize("eps", [0.02, 0.05, 0.1])
def test_power_and_log_laws_agree_to_first_order(eps):
    """With ε = ln(z/z_ref), L = ln(z_ref/z0), α = 1/L: log law 1 + ε/L exactly, power law
    e^{ε/L} = 1 + ε/L + ε²/(2L²) + O(ε³); so they differ by ε²/(2L²) to leading order."""
    z_ref, z0 = 10.0, 0.03
    z = z_ref * math.exp(eps)
    big_l = math.log(z_ref / z0)
    alpha = w.hellman_exponent_from_roughness(z_ref, z0)
    v_pow = w.shear_power_law(1.0, z, z_ref, alpha)
    v_log = w.shear_log_law(1.0, z, z_ref, z0)
    assert v_log == pytest.approx(1.0 + eps / big_l, rel=1e-12)
    assert v_pow - v_log == pytest.approx(eps**2 / (2 * big_l**2), rel=0.05)


def test_power_law_values_and_symbolic():
    """(z/z_ref)^α: doubling the height with α = 1/7 multiplies the speed by 2^(1/7) = 1.1041."""
    assert w.shear_power_law(5.0, 20.0, 10.0, 1 / 7) == pytest.approx(5.0 * 2 ** (1 / 7))
    assert _eval(w.shear_power_law(5.0, X, 10.0, 0.2), X, 30.0) == pytest.approx(
        w.shear_power_law(5.0, 30.0, 10.0, 0.2))


def test_shear_tables_and_errors():
    assert w.roughness_length_m("sea") == 0.0002
    assert w.hellman_exponent("flat_coast", "stable") == 0.40
    assert w.hellman_exponent("open_water") == 0.10
    with pytest.raises(ValueError, match="terrain"):
        w.roughness_length_m("moon")
    with pytest.raises(ValueError, match="stability"):
        w.hellman_exponent("built_up", "windy")
    with pytest.raises(ValueError, match="z_m"):
        w.shear_log_law(5.0, 0.5, 10.0, 0.5, displacement_m=0.2)
    with pytest.raises(ValueError, match="z_ref_m"):
        w.shear_power_law(5.0, 10.0, 0.0, 0.2)


# --- distributions ----------------------------------------------------------------------------


def test_weibull_k2_with_rayleigh_scale_is_rayleigh():
    """Γ(3/2) = √π/2, so A = V̄/Γ(1.5) = 2V̄/√π; then (V/A)² = (π/4)(V/V̄)²: equal cdf and pdf."""
    mean = 5.5
    scale = w.weibull_scale_from_mean(mean, 2.0)
    assert scale == pytest.approx(2 * mean / math.sqrt(math.pi), rel=1e-14)
    v = np.linspace(0.0, 30.0, 61)
    assert w.weibull_cdf(v, scale, 2.0) == pytest.approx(w.rayleigh_cdf(v, mean), abs=1e-14)
    assert w.weibull_pdf(v, scale, 2.0) == pytest.approx(w.rayleigh_pdf(v, mean), abs=1e-14)


@pytest.mark.parametrize(("scale", "shape"), [(6.0, 2.0), (4.0, 1.5), (8.0, 3.2)])
def test_weibull_pdf_integrates_to_one_and_mean(scale, shape):
    """∫ f dv = 1 and ∫ v f dv = A Γ(1 + 1/k), the inverse of weibull_scale_from_mean."""
    total, _ = integrate.quad(w.weibull_pdf, 0, np.inf, args=(scale, shape))
    mean, _ = integrate.quad(lambda v: v * w.weibull_pdf(v, scale, shape), 0, np.inf)
    assert total == pytest.approx(1.0, abs=1e-9)
    assert w.weibull_scale_from_mean(mean, shape) == pytest.approx(scale, rel=1e-8)


def test_rayleigh_pdf_integrates_to_one_with_its_mean():
    """∫ f = 1 and ∫ v f dv = V_ave: the IEC form is parametrised by its mean."""
    total, _ = integrate.quad(w.rayleigh_pdf, 0, np.inf, args=(7.0,))
    mean, _ = integrate.quad(lambda v: v * w.rayleigh_pdf(v, 7.0), 0, np.inf)
    assert total == pytest.approx(1.0, abs=1e-9)
    assert mean == pytest.approx(7.0, rel=1e-8)


@pytest.mark.parametrize(
    ("cdf", "pdf"),
    [(lambda v: w.weibull_cdf(v, 6.0, 2.3), lambda v: w.weibull_pdf(v, 6.0, 2.3)),
     (lambda v: w.rayleigh_cdf(v, 5.0), lambda v: w.rayleigh_pdf(v, 5.0))],
)
def test_pdf_is_derivative_of_cdf(cdf, pdf):
    """f = dF/dv: central differences on numpy, exact CasADi jacobian on the same points."""
    v = np.array([0.5, 3.0, 6.0, 11.0, 20.0])
    h = 1e-5
    assert (cdf(v + h) - cdf(v - h)) / (2 * h) == pytest.approx(pdf(v), rel=1e-6, abs=1e-10)
    jac = ca.Function("j", [X], [ca.jacobian(cdf(X), X)])
    assert np.array([float(jac(s)) for s in v]) == pytest.approx(pdf(v), rel=1e-12, abs=1e-15)
    assert _eval(pdf(X), X, 6.0) == pytest.approx(pdf(6.0), rel=1e-12)


def test_distribution_with_symbolic_parameter_and_numeric_speeds():
    """F(v; A) with A symbolic and v a numpy vector: a CasADi column equal to the numeric values."""
    v = np.array([1.0, 4.0, 9.0])
    expr = w.weibull_cdf(v, X, 2.0)
    assert expr.shape == (3, 1)
    assert _eval(expr, X, 6.0) == pytest.approx(w.weibull_cdf(v, 6.0, 2.0), rel=1e-12)


def test_distribution_rejects_bad_input():
    with pytest.raises(ValueError, match="v_m_s"):
        w.weibull_cdf(-1.0, 6.0, 2.0)
    with pytest.raises(ValueError, match="shape"):
        w.weibull_pdf(1.0, 6.0, 0.0)
    with pytest.raises(ValueError, match="mean_m_s"):
        w.rayleigh_cdf(1.0, -2.0)
    with pytest.raises(ValueError, match="numeric"):
        w.weibull_scale_from_mean(X, 2.0)


# --- method of bins ---------------------------------------------------------------------------

_J_PER_HOUR_W = 3600.0


def test_bins_are_iec_half_metre_bins():
    edges = w.bin_edges_m_s(0.0, 2.0)
    assert edges == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0])
    assert w.bin_centres_m_s(0.0, 2.0) == pytest.approx([0.25, 0.75, 1.25, 1.75])
    assert w.bin_edges_m_s(0.0, 1.2) == pytest.approx([0.0, 0.5, 1.0, 1.5])


def test_aep_constant_power_curve():
    """P_i = P for all bins, P_0 = 0 at V_0 = V_1 − ΔV: trapezoids give
    AEP = N_h·3600·P·[(F(V_N) − F(V_1)) + ½(F(V_1) − F(V_0))]."""
    v = w.bin_centres_m_s(2.0, 12.0)  # V_1 = 2.25, ΔV = 0.5, V_0 = 1.75, V_N = 11.75
    def cdf(s):
        return w.rayleigh_cdf(s, 6.0)
    p = 800.0
    expected = 8760 * _J_PER_HOUR_W * p * (
        cdf(11.75) - cdf(2.25) + 0.5 * (cdf(2.25) - cdf(1.75)))
    assert w.aep_method_of_bins_J(v, np.full(v.size, p), cdf) == pytest.approx(expected, rel=1e-12)


def test_aep_linear_power_on_uniform_distribution():
    """P = c·v on a uniform law F = v/U over [0, U]: trapezoids are exact for linear P, and
    V_0 = V_1 − ΔV = 0 where P_0 = 0 = c·V_0, so
    AEP = N_h·3600·∫_0^{V_N} c v/U dv = N_h·3600·c V_N²/(2U)."""
    u_max, c = 20.0, 50.0
    v = 0.5 * np.arange(1, 31)  # 0.5 ... 15 m/s
    aep = w.aep_method_of_bins_J(v, c * v, lambda s: s / u_max, hours_per_year=1000.0)
    assert aep == pytest.approx(1000.0 * _J_PER_HOUR_W * c * 15.0**2 / (2 * u_max), rel=1e-12)


def test_aep_symbolic_power_matches_numeric_and_is_linear():
    """AEP is linear in P: the CasADi gradient is the AEP of unit power curves, and the CasADi
    value at P equals the numpy value; a symbolic site mean gives the same number too."""
    v = w.bin_centres_m_s(0.0, 20.0)
    p_num = 1000.0 * np.clip((v - 2.0) / 8.0, 0.0, 1.0) ** 3
    def cdf(s):
        return w.weibull_cdf(s, 6.5, 2.1)
    p_sym = ca.SX.sym("p", v.size)
    expr = w.aep_method_of_bins_J(v, p_sym, cdf)
    value = float(ca.Function("a", [p_sym], [expr])(p_num))
    assert value == pytest.approx(w.aep_method_of_bins_J(v, p_num, cdf), rel=1e-12)
    grad = np.asarray(ca.Function("g", [p_sym], [ca.gradient(expr, p_sym)])(p_num)).ravel()
    assert grad[7] == pytest.approx(w.aep_method_of_bins_J(v, np.eye(v.size)[7], cdf), rel=1e-12)
    expr_scale = w.aep_method_of_bins_J(v, p_num, lambda s: w.weibull_cdf(s, X, 2.1))
    assert _eval(expr_scale, X, 6.5) == pytest.approx(w.aep_method_of_bins_J(v, p_num, cdf))


def test_capacity_factor_of_always_rated_curve():
    """P ≡ P_r from 0.25 to 59.75 m/s: CF = F(V_N) − F(V_1) + ½ F(V_1) (V_0 = 0, P_0 = 0)."""
    v = w.bin_centres_m_s(0.0, 60.0)
    def cdf(s):
        return w.rayleigh_cdf(s, 5.0)
    cf = w.power_curve_capacity_factor(v, np.full(v.size, 2000.0), cdf, rated_power_W=2000.0)
    assert cf == pytest.approx(cdf(59.75) - 0.5 * cdf(0.25), rel=1e-12)


def test_aep_rejects_bad_bins():
    with pytest.raises(ValueError, match="bin_speeds_m_s"):
        w.aep_method_of_bins_J([3.0, 2.0, 4.0], [1.0, 1.0, 1.0], lambda s: s / 10)
    with pytest.raises(ValueError, match="power_W"):
        w.aep_method_of_bins_J([1.0, 2.0, 3.0], [1.0, 1.0], lambda s: s / 10)


# --- IEC 61400-2 ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "v_ref"), [("I", 50.0), ("II", 42.5), ("III", 37.5), ("IV", 30.0)])
def test_iec61400_2_class_table(name, v_ref):
    """Table 1: V_ref by class, V_ave = 0.2 V_ref, I_15 = 0.18, a = 2."""
    cls = iec_wind.iec61400_2_class(name)
    assert (cls.v_ref_m_s, cls.v_ave_m_s, cls.turbulence_I15, cls.turbulence_a) == pytest.approx(
        (v_ref, 0.2 * v_ref, 0.18, 2.0))


def test_iec61400_2_unknown_class_and_custom_class():
    with pytest.raises(ValueError, match=r"\['I', 'II', 'III', 'IV'\]"):
        iec_wind.iec61400_2_class("V")
    site = iec_wind.IEC61400_2Class(name="S", v_ref_m_s=35.0, v_ave_m_s=5.0, turbulence_I15=0.2)
    assert site.turbulence_a == 2.0
    with pytest.raises(ValueError, match="v_ave_m_s"):
        iec_wind.IEC61400_2Class(name="S", v_ref_m_s=35.0, v_ave_m_s=40.0)
    with pytest.raises(ValueError, match="turbulence_I15"):
        iec_wind.IEC61400_2Class(name="S", v_ref_m_s=35.0, v_ave_m_s=5.0, turbulence_I15=-0.1)


def test_extreme_winds_iec61400_2():
    """V_e50 = 1.4 V_ref (z/z_hub)^0.11: 70 m/s at hub for class I, ×2^0.11 at twice the height;
    V_e1 = 0.75 V_e50."""
    cls = iec_wind.iec61400_2_class("I")
    assert iec_wind.extreme_wind_ve50_m_s(cls, 12.0, 12.0) == pytest.approx(70.0)
    assert iec_wind.extreme_wind_ve50_m_s(cls, 24.0, 12.0) == pytest.approx(70.0 * 2**0.11)
    assert iec_wind.extreme_wind_ve1_m_s(cls, 24.0, 12.0) == pytest.approx(52.5 * 2**0.11)
    assert _eval(iec_wind.extreme_wind_ve50_m_s(cls, X, 12.0), X, 24.0) == pytest.approx(70.0 * 2**0.11)


def test_sigma1_at_worked_points():
    """61400-2: 0.18·(15 + 2·10)/3 = 2.1 m/s at 10 m/s; at 15 m/s it is I_15·15 by construction.
    61400-1: class B, 0.14·(0.75·10 + 5.6) = 1.834 m/s."""
    assert iec_wind.normal_turbulence_sigma1_iec61400_2(10.0) == pytest.approx(2.1)
    assert iec_wind.normal_turbulence_sigma1_iec61400_2(15.0, I15=0.2, a=3.0) == pytest.approx(3.0)
    iref = iec_wind.turbulence_category_iref("B")
    assert iref == 0.14
    assert iec_wind.normal_turbulence_sigma1_iec61400_1(10.0, iref) == pytest.approx(1.834)
    assert [iec_wind.turbulence_category_iref(c) for c in ("A+", "A", "C")] == [0.18, 0.16, 0.12]
    with pytest.raises(ValueError, match="category"):
        iec_wind.turbulence_category_iref("D")


# --- IEC 61400-1 turbulence -------------------------------------------------------------------


def test_turbulence_scale_and_kaimal_components():
    """Λ_1 = 0.7 min(z, 60): 7 m at 10 m, 42 m above 60 m; σ_2,3 = 0.8, 0.5 σ_1;
    L_1,2,3 = 8.1, 2.7, 0.66 Λ_1."""
    assert iec_wind.turbulence_scale_m(10.0) == pytest.approx(7.0)
    assert iec_wind.turbulence_scale_m(90.0) == pytest.approx(42.0)
    assert _eval(iec_wind.turbulence_scale_m(X), X, 30.0) == pytest.approx(21.0)
    assert [iec_wind.kaimal_sigma_m_s(2.0, c) for c in "uvw"] == pytest.approx([2.0, 1.6, 1.0])
    assert [iec_wind.kaimal_length_scale_m(10.0, c) for c in "uvw"] == pytest.approx([56.7, 18.9, 4.62])


@pytest.mark.parametrize(("v_hub", "sigma", "length"), [(10.0, 1.834, 56.7), (3.0, 0.9, 340.2)])
def test_kaimal_psd_integrates_to_variance(v_hub, sigma, length):
    """∫_0^∞ (4σ²L/V)/(1 + 6fL/V)^{5/3} df = (4σ²L/V)·(V/6L)·(3/2) = σ²."""
    total, _ = integrate.quad(iec_wind.kaimal_psd, 0, np.inf, args=(v_hub, sigma, length), limit=200)
    assert total == pytest.approx(sigma**2, rel=1e-6)
    assert _eval(iec_wind.kaimal_psd(X, v_hub, sigma, length), X, 0.1) == pytest.approx(
        iec_wind.kaimal_psd(0.1, v_hub, sigma, length), rel=1e-12)


_TS = dict(duration_s=3600.0, dt_s=0.1, v_hub_m_s=10.0, sigma_m_s=1.834, length_scale_m=56.7)


def test_kaimal_series_std_matches_sigma_and_parseval():
    """Deterministic amplitudes: by Parseval var(u) = Σ S(f_k)Δf exactly; for an hour-long record
    that misses only ≈ 2L/(VT) + (6 f_N L/V)^{-2/3} of σ², so std ≈ σ within 2 %."""
    t, u = iec_wind.kaimal_time_series(seed=3, **_TS)
    n = t.size
    f = np.arange(1, (n - 1) // 2 + 1) / (n * _TS["dt_s"])
    resolved = np.sum(iec_wind.kaimal_psd(f, 10.0, 1.834, 56.7)) / (n * _TS["dt_s"])
    assert n == 36000 and t[1] - t[0] == pytest.approx(0.1)
    assert np.mean(u) == pytest.approx(10.0, abs=1e-9)
    assert np.var(u) == pytest.approx(resolved, rel=1e-9)
    assert np.std(u) == pytest.approx(1.834, rel=0.02)


def test_kaimal_series_periodogram_follows_kaimal():
    """One-sided periodogram 2|X_k|²Δt/N of u − V equals S(f_k) bin by bin (normalisation), and a
    Welch estimate (an independent estimator), averaged over octave bands from 0.01 to 2 Hz,
    stays within 15 % of S: the -5/3 roll-off and the low-frequency plateau both show."""
    from scipy import signal

    t, u = iec_wind.kaimal_time_series(seed=11, **_TS)
    n, dt = t.size, _TS["dt_s"]
    spectrum = np.fft.rfft(u - 10.0)
    k = np.arange(1, (n - 1) // 2 + 1)
    periodogram = 2.0 * np.abs(spectrum[k]) ** 2 * dt / n
    assert periodogram == pytest.approx(iec_wind.kaimal_psd(k / (n * dt), 10.0, 1.834, 56.7), rel=1e-8)
    f, pxx = signal.welch(u, fs=1 / dt, nperseg=4096)
    band = (f > 0.01) & (f < 2.0)
    ratio = pxx[band] / iec_wind.kaimal_psd(f[band], 10.0, 1.834, 56.7)
    octave = np.floor(np.log2(f[band] / 0.01))
    band_means = np.array([np.mean(ratio[octave == j]) for j in np.unique(octave)])
    assert band_means.size == 8
    assert np.all(np.abs(band_means - 1.0) < 0.15)


def test_kaimal_series_seed_reproducible():
    _, a = iec_wind.kaimal_time_series(seed=5, **_TS)
    _, b = iec_wind.kaimal_time_series(seed=5, **_TS)
    _, c = iec_wind.kaimal_time_series(seed=6, **_TS)
    assert np.array_equal(a, b)
    assert np.max(np.abs(a - c)) > 0.5
    with pytest.raises(ValueError, match="seed"):
        iec_wind.kaimal_time_series(seed=-1, **_TS)


# --- gusts and pulsation ----------------------------------------------------------------------


def test_eog_amplitude_picks_the_smaller_term():
    """V_gust = min{1.35(V_e1 − V); 3.3σ/(1 + 0.1D/Λ)}: D = 10, Λ = 7 →
    3.3·1.834/(1 + 1/7) = 5.2958; near V_e1 the first term wins: 1.35·(47.6 − 45) = 3.51."""
    assert iec_wind.extreme_operating_gust_amplitude_m_s(10.0, 1.834, 47.6, 10.0, 7.0) == pytest.approx(
        3.3 * 1.834 * 7.0 / 8.0)
    assert iec_wind.extreme_operating_gust_amplitude_m_s(45.0, 1.834, 47.6, 10.0, 7.0) == pytest.approx(
        1.35 * 2.6)


def test_eog_shape_at_hand_times():
    """V − 0.37 V_g sin(3πτ)(1 − cos 2πτ), τ = t/T: τ = 1/6 → V − 0.185 V_g; τ = 1/4 →
    V − 0.37·(√2/2)V_g; τ = 1/3, 2/3 → V; τ = 1/2 → V + 0.74 V_g (the maximum); V outside [0, T]."""
    args = (10.0, 1.834, 47.6, 10.0, 7.0)
    gust = iec_wind.extreme_operating_gust_amplitude_m_s(*args)
    period = 10.5
    tau = np.array([-1.0, 0.0, 1 / 6, 0.25, 1 / 3, 0.5, 2 / 3, 1.0, 1.5])
    v = iec_wind.extreme_operating_gust(tau * period, *args)
    expected = 10.0 + gust * np.array(
        [0.0, 0.0, -0.185, -0.37 * math.sqrt(0.5), 0.0, 0.74, 0.0, 0.0, 0.0])
    assert v == pytest.approx(expected, abs=1e-12)
    fine = np.linspace(0.0, period, 2101)
    v_fine = iec_wind.extreme_operating_gust(fine, *args)
    assert np.max(v_fine) == pytest.approx(10.0 + 0.74 * gust, abs=1e-12)
    assert v_fine == pytest.approx(v_fine[::-1], abs=1e-12)  # symmetric about T/2


def test_eog_continuous_at_ends_and_symbolic():
    """Shape and slope vanish at τ = 0 and 1: V(±δ) − V = O(δ²) at both switches; CasADi = numpy."""
    args = (8.0, 1.5, 40.0, 12.0, 10.0)
    d = 1e-4
    for t_switch in (0.0, 10.5):
        v = iec_wind.extreme_operating_gust(np.array([t_switch - d, t_switch + d]), *args)
        assert np.all(np.abs(v - 8.0) < 1e-6)
    t = np.array([-2.0, 1.3, 4.0, 5.25, 9.9, 12.0])
    sym = np.array([_eval(iec_wind.extreme_operating_gust(X, *args), X, s)[0] for s in t])
    assert sym == pytest.approx(iec_wind.extreme_operating_gust(t, *args), abs=1e-12)
    expr_d = iec_wind.extreme_operating_gust(t, 8.0, 1.5, 40.0, X, 10.0)  # symbolic sail diameter
    assert _eval(expr_d, X, 12.0) == pytest.approx(iec_wind.extreme_operating_gust(t, *args), abs=1e-12)


def test_pulsating_wind():
    """V̄ + ΔV sin(2πt/T): V̄ at t = 0 and T/2, V̄ + ΔV at T/4, period T, cycle mean V̄."""
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
    v = iec_wind.pulsating_wind(t, 3.0, 0.5, 4.0)
    assert v == pytest.approx([3.0, 3.5, 3.0, 2.5, 3.0, 3.5], abs=1e-12)
    cycle = np.linspace(0.0, 4.0, 400, endpoint=False)
    assert np.mean(iec_wind.pulsating_wind(cycle, 3.0, 0.5, 4.0)) == pytest.approx(3.0, abs=1e-12)
    assert _eval(iec_wind.pulsating_wind(X, 3.0, 0.5, 4.0), X, 1.0) == pytest.approx(3.5)
    with pytest.raises(ValueError, match="period_s"):
        iec_wind.pulsating_wind(t, 3.0, 0.5, 0.0)
