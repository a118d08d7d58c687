"""Force-coefficient models of the torus sail (sailopt.physics.aero)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pytest

from sailopt.physics import aero, polar_table
from sailopt.physics.aero import RingWingAero, SeedConstantAero
from sailopt.physics.polar_table import PolarTable
from sailopt.physics.sail import TUNNEL_MODELS

BETA = math.radians(10.0)


def test_helmbold_slope_by_hand_and_limits():
    """AR = 4/π: 2π·(4/π) = 8, √(16/π² + 4) = 2.37088, so C_Lα = 8/4.37088 = 1.8303 /rad, inside
    physics.md's 1.8–1.9.  Limits: AR → ∞ gives 2π (2-D aerofoil), AR → 0 gives πAR/2 (slender)."""
    slope = aero.helmbold_lift_slope_per_rad(4 / math.pi)
    assert slope == pytest.approx(1.8303, abs=1e-4)
    assert 1.8 < slope < 1.9
    assert aero.helmbold_lift_slope_per_rad(1e6) == pytest.approx(2 * math.pi, rel=1e-5)
    assert aero.helmbold_lift_slope_per_rad(1e-4) == pytest.approx(math.pi * 1e-4 / 2, rel=1e-4)


def test_lift_odd_drag_even():
    """A torus of revolution is symmetric under θ → −θ: lift reverses, drag does not."""
    model = RingWingAero()
    theta = np.linspace(0.0, math.pi / 2, 301)
    lift_p, drag_p = model.coefficients(theta)
    lift_m, drag_m = model.coefficients(-theta)
    np.testing.assert_allclose(lift_m, -lift_p, rtol=0, atol=1e-15)
    np.testing.assert_allclose(drag_m, drag_p, rtol=0, atol=1e-15)


def test_small_incidence_is_the_lifting_line():
    """Far below stall (sharp stall, w = 0.005 rad) dC_L/dθ at 0 equals Helmbold's slope and the
    drag rise is the induced drag C_L²/(π e AR).  With the default width the slope is within 0.1 %."""
    sharp = RingWingAero(stall_width_rad=0.005)
    step = 1e-6
    slope = (sharp.coefficients(step)[0] - sharp.coefficients(-step)[0]) / (2 * step)
    assert slope == pytest.approx(sharp.lift_slope_per_rad, rel=1e-9)
    theta = math.radians(3.0)
    lift, drag = sharp.coefficients(theta)
    induced = lift**2 / (math.pi * sharp.oswald_efficiency * sharp.aspect_ratio)
    assert drag - sharp.zero_lift_drag_coefficient == pytest.approx(induced, rel=1e-9)
    model = RingWingAero()
    slope = (model.coefficients(step)[0] - model.coefficients(-step)[0]) / (2 * step)
    assert slope == pytest.approx(model.lift_slope_per_rad, rel=1e-3)


def test_stall_lift_peaks_near_breakdown_and_drag_rises():
    """Lift has a local maximum within 3 widths below β_M and has fallen ≥ 15 % by β_M + 3w; drag
    more than doubles across the stall.  (Far past stall the flat-plate lift ∝ sin 2θ rises again
    toward 45°, so the peak is local.)"""
    model = RingWingAero()
    w = model.stall_width_rad
    theta = np.linspace(0.0, BETA + 3 * w, 4001)
    lift, _ = model.coefficients(theta)
    peak = theta[np.argmax(lift)]
    assert BETA - 3 * w <= peak <= BETA
    after_lift, after_drag = model.coefficients(BETA + 3 * w)
    _, before_drag = model.coefficients(BETA - 5 * w)
    assert after_lift < 0.85 * lift.max()
    assert after_drag > 2 * before_drag


def test_normal_incidence_is_a_flat_plate():
    """At θ = 90° the separated flow dominates: no lift (sin 2θ = 0) and the normal-plate drag."""
    model = RingWingAero()
    lift, drag = model.coefficients(math.pi / 2)
    assert lift == pytest.approx(0.0, abs=1e-12)
    expected = (model.zero_lift_drag_coefficient + model.post_stall_base_drag_coefficient
                + aero.FLAT_PLATE_NORMAL_DRAG)
    assert drag == pytest.approx(expected, rel=1e-12)


def test_casadi_matches_numpy_and_jacobian_matches_fd_across_stall():
    """SX evaluation equals numpy; dC/dθ and d²C/dθ² from CasADi equal central differences on
    [β − 4w, β + 4w], where the blend changes fastest."""
    model = RingWingAero()
    x = ca.SX.sym("theta")
    lift, drag = model.coefficients(x)
    out = ca.vertcat(lift, drag)
    jac = ca.jacobian(out, x)
    f = ca.Function("f", [x], [out, jac, ca.jacobian(jac, x)])
    w = model.stall_width_rad
    step = 1e-6
    for theta in np.linspace(BETA - 4 * w, BETA + 4 * w, 17):
        value, d1, d2 = (np.asarray(v).ravel() for v in f(theta))
        np.testing.assert_allclose(value, model.coefficients(theta), rtol=1e-14, atol=1e-15)
        up, down = np.array(model.coefficients(theta + step)), np.array(
            model.coefficients(theta - step))
        np.testing.assert_allclose(d1, (up - down) / (2 * step), rtol=1e-7, atol=1e-8)
        d1_up, d1_down = (np.asarray(f(t)[1]).ravel() for t in (theta + step, theta - step))
        np.testing.assert_allclose(d2, (d1_up - d1_down) / (2 * step), rtol=1e-5, atol=1e-5)


def test_for_sail_uses_the_sails_geometry():
    """The 500 mm tunnel torus: AR = 0.25/0.18388 = 1.3596, stall at its β_M = 10.23°."""
    torus = TUNNEL_MODELS["tunnel_500mm"]
    model = RingWingAero.for_sail(torus, oswald_efficiency=0.7)
    assert model.aspect_ratio == pytest.approx(1.3596, abs=1e-4)
    assert math.degrees(model.stall_angle_rad) == pytest.approx(10.23, abs=0.01)
    assert model.oswald_efficiency == 0.7
    with pytest.raises(ValueError, match="sail"):
        RingWingAero.for_sail("tunnel_500mm")


def test_seed_constant_model():
    """The seeds' c_A, c_W do not depend on incidence (seed 000 eq. 4); shapes follow the input."""
    model = SeedConstantAero(0.8, 0.5)
    assert model.reference_area_kind == "seed"
    assert model.coefficients(0.1) == (0.8, 0.5)
    lift, drag = model.coefficients(np.zeros((2, 3)))
    assert lift.shape == (2, 3) and np.all(lift == 0.8) and np.all(drag == 0.5)
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], list(model.coefficients(x)))
    assert [float(v) for v in f(0.3)] == [0.8, 0.5]
    with pytest.raises(ValueError, match="c_W"):
        SeedConstantAero(0.8, -0.1)
    with pytest.raises(ValueError, match="reference_area_kind"):
        SeedConstantAero(0.8, 0.5, reference="wetted")


def test_every_model_follows_the_protocol():
    table = polar_table.example_polar()
    for model in (RingWingAero(), SeedConstantAero(1.0, 0.3), table):
        assert isinstance(model, aero.AeroModel)
        assert model.reference_area_kind in aero.REFERENCE_AREA_KINDS


def test_ring_wing_rejects_bad_parameters_and_incidence():
    with pytest.raises(ValueError, match="stall_angle_rad"):
        RingWingAero(stall_angle_rad=1.0)
    with pytest.raises(ValueError, match="oswald_efficiency"):
        RingWingAero(oswald_efficiency=1.5)
    with pytest.raises(ValueError, match="zero_lift_drag_coefficient"):
        RingWingAero(zero_lift_drag_coefficient=-0.01)
    with pytest.raises(ValueError, match="incidence_rad"):
        RingWingAero().coefficients(2.0)
    with pytest.raises(ValueError, match="incidence_rad"):
        RingWingAero().coefficients(math.nan)


# --- polar tables -----------------------------------------------------------------------------


@dataclass(frozen=True)
class SmoothPolar:
    """A known analytic polar: c_A = 0.9 sin 2θ + 0.1 sin θ, c_W = 0.05 + 0.6 sin²θ."""

    reference_area_kind: str = "frontal"

    def coefficients(self, theta):
        return 0.9 * np.sin(2 * theta) + 0.1 * np.sin(theta), 0.05 + 0.6 * np.sin(theta) ** 2


def write(tmp_path, text, name="polar.csv", mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_polar_round_trip(tmp_path):
    """A table sampled every degree from SmoothPolar is reproduced at the nodes to 1e-10 and between
    them within 2e-7 (cubic spline error ≈ (5/384) h⁴ max|f⁗| ≈ 3e-8 at h = 1°, larger at the
    ends); its derivative is continuous across the nodes and equals the analytic one to 1e-4."""
    degrees = np.arange(-20.0, 20.5, 1.0)
    path = write(tmp_path, polar_table.polar_csv_text(SmoothPolar(), degrees, note="test"))
    table = PolarTable.from_csv(path)
    assert table.reference_area_kind == "frontal"
    nodes = np.radians(degrees)
    exact = SmoothPolar().coefficients(nodes)
    got = table.coefficients(nodes)
    for k in range(2):
        np.testing.assert_allclose(got[k], exact[k], rtol=0, atol=1e-10)
    between = np.linspace(nodes[0], nodes[-1], 997)
    exact = SmoothPolar().coefficients(between)
    got = table.coefficients(between)
    for k in range(2):
        np.testing.assert_allclose(got[k], exact[k], rtol=0, atol=2e-7)
    x = ca.SX.sym("x")
    lift, drag = table.coefficients(x)
    slope = ca.Function("slope", [x], [ca.jacobian(ca.vertcat(lift, drag), x)])
    delta = 1e-9
    for node in nodes[1:-1]:
        left, right = (np.asarray(slope(node + s)).ravel() for s in (-delta, delta))
        np.testing.assert_allclose(left, right, rtol=0, atol=1e-6)
        analytic = [1.8 * math.cos(2 * node) + 0.1 * math.cos(node), 0.6 * math.sin(2 * node)]
        np.testing.assert_allclose(left, analytic, rtol=0, atol=1e-4)


def test_polar_symbolic_matches_float_and_vector_symbols(tmp_path):
    table = polar_table.example_polar()
    x = ca.SX.sym("x", 3)
    lift, drag = table.coefficients(x)
    assert lift.shape == (3, 1)
    points = [-0.3, 0.05, 0.2]
    f = ca.Function("f", [x], [lift, drag])
    np.testing.assert_allclose(np.asarray(f(points)[0]).ravel(), table.coefficients(
        np.array(points))[0], rtol=1e-14, atol=1e-15)
    with pytest.raises(ValueError, match="incidence_rad"):
        table.coefficients(math.radians(31.0))


def test_example_polar_is_the_smooth_model():
    """The shipped CSV is RingWingAero() sampled every degree (its header says so)."""
    table = polar_table.example_polar()
    assert table.reference_area_kind == "planform"
    lift, drag = RingWingAero().coefficients(table.incidence_rad)
    np.testing.assert_allclose(table.c_lift, lift, rtol=0, atol=1e-13)
    np.testing.assert_allclose(table.c_drag, drag, rtol=0, atol=1e-13)


GOOD_ROWS = "incidence_deg,c_A,c_W\n0,0,0.05\n5,0.3,0.06\n10,0.5,0.1\n15,0.4,0.3\n"


@pytest.mark.parametrize("text, where", [
    ("# reference_area: planform\nincidence_deg,c_A\n0,0\n1,1\n2,2\n3,3\n", "line 2"),
    ("# reference_area: planform\nincidence_deg,c_A,c_W,extra\n0,0,0,0\n", "line 2"),
    ("# reference_area: planform\nincidence_deg,c_A,c_A\n0,0,0\n", "line 2"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "nan,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "inf,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "1e999,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("10,0.5", "4,0.5"), "line 5"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("10,0.5", "5,0.5"), "line 5"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "0.3x,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "1_000,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "0.3,0.06,7"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "0.3,-0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("0.3,0.06", "300,0.06"), "line 4"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("15,", "190,"), "line 6"),
    ("# reference_area: planform\nincidence_deg,c_A,c_W\n0,0,0.05\n5,0.3,0.06\n", "2 data rows"),
    ("# reference_area: planform\n# just comments\n", "no header"),
    ("# reference_area: wetted\n" + GOOD_ROWS, "line 1"),
    ("# a note first\n# reference_area: planform\n" + GOOD_ROWS, "line 2"),
    (GOOD_ROWS, "no reference area"),
    ("# reference_area: planform\n" + GOOD_ROWS.replace("5,0.3", "5\x1b[2J,0.3"), "line 4"),
])
def test_bad_polar_csv_is_rejected_naming_file_and_line(tmp_path, text, where):
    path = write(tmp_path, text, name="bad_polar.csv")
    with pytest.raises(ValueError) as info:
        PolarTable.from_csv(path)
    message = str(info.value)
    assert "bad_polar.csv" in message
    assert where in message
    assert "\x1b" not in message  # hostile bytes are escaped, never echoed


def test_binary_garbage_and_oversize_files_are_rejected(tmp_path):
    rng = np.random.default_rng(0)
    garbage = write(tmp_path, rng.bytes(4096), name="garbage.csv", mode="wb")
    with pytest.raises(ValueError, match="garbage.csv.*line"):
        PolarTable.from_csv(garbage, reference_area_kind="planform")
    nul = write(tmp_path, b"incidence_deg,c_A,c_W\n0,0\x00,0\n", name="nul.csv", mode="wb")
    with pytest.raises(ValueError, match="nul.csv: line 2"):
        PolarTable.from_csv(nul, reference_area_kind="planform")
    big = write(tmp_path, "#" * (polar_table.POLAR_MAX_BYTES + 1), name="big.csv")
    with pytest.raises(ValueError, match="big.csv.*bytes"):
        PolarTable.from_csv(big, reference_area_kind="planform")
    many = "incidence_deg,c_A,c_W\n" + "".join(f"{k * 0.01},0,0\n" for k in range(10_001))
    with pytest.raises(ValueError, match="many.csv: line 10002: more than 10000"):
        PolarTable.from_csv(write(tmp_path, many, name="many.csv"), reference_area_kind="seed")
    with pytest.raises(ValueError, match="missing.csv"):
        PolarTable.from_csv(tmp_path / "missing.csv", reference_area_kind="seed")


def test_reference_area_argument_and_statement(tmp_path):
    """The argument supplies a missing statement; a conflicting one is an error."""
    bare = write(tmp_path, GOOD_ROWS, name="bare.csv")
    assert PolarTable.from_csv(bare, reference_area_kind="seed").reference_area_kind == "seed"
    stated = write(tmp_path, "# reference_area: frontal\n" + GOOD_ROWS, name="stated.csv")
    assert PolarTable.from_csv(stated, "frontal").reference_area_kind == "frontal"
    with pytest.raises(ValueError, match="stated.csv: line 1 states reference_area 'frontal'"):
        PolarTable.from_csv(stated, "planform")
    with pytest.raises(ValueError, match="reference_area_kind"):
        PolarTable.from_csv(stated, "wetted")


def test_polar_arrays_are_validated():
    theta = np.radians([0.0, 5.0, 10.0, 15.0])
    with pytest.raises(ValueError, match="incidence_rad"):
        PolarTable(theta[::-1], np.zeros(4), np.zeros(4), "planform")
    with pytest.raises(ValueError, match="c_drag"):
        PolarTable(theta, np.zeros(4), -np.ones(4), "planform")
    with pytest.raises(ValueError, match="4 to 10000"):
        PolarTable(theta[:3], np.zeros(3), np.zeros(3), "planform")
    with pytest.raises(ValueError, match="reference_area_kind"):
        PolarTable(theta, np.zeros(4), np.zeros(4), "area")
