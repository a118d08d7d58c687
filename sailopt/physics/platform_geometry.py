"""Six-leg parallel manipulator (SHOLKOR) carrying the mast: geometry and inverse kinematics.

Seed 000 §3.2–3.3 (eqs. 12–18) and the project's manipulator reference. Conventions:

* **Base frame**: origin at the LOWER triangle's centroid, Z0 up. Lower side b, upper side a,
  home height H (upper centroid at (0, 0, H) at home); circumradii b/√3 and a/√3. The seeds put
  the origin at node C1 with C1A1 along Y0; shifting to the centroid keeps the axes, so the seeds'
  lower centroid (b√3/6, b/2, 0) is our origin.
* **Nodes** (seed 000 eq. 12): upper local nodes about the upper centroid at home yaw 0 are
  A2 = (−a√3/6, −a/2, 0) at 240°, B2 = (a√3/3, 0, 0) at 0°, C2 = (−a√3/6, a/2, 0) at 120°;
  lower nodes B1 at 0°, A1 at 120°, C1 = (−b√3/6, −b/2, 0) at 240°. Node arrays are 3×n, columns
  in the order (A1, B1, C1) and (A2, B2, C2).
* **Home yaw** ψ0 rotates the upper nodes about Z. The default ψ0 = π/3 gives the octahedral 3-3
  platform in its symmetric (central) pose: each lower node joins its two nearest upper nodes.
  Default incidence, legs "3".."8" (list index 0..5), pairs (lower index, upper index):
  3: B1–B2, 4: A1–B2, 5: A1–C2, 6: C1–C2, 7: C1–A2, 8: B1–A2.
* **Pose** (p, R): p (m) is the upper centroid in the base frame, R = Rz(yaw)·Ry(pitch)·Rx(roll)
  acts on the home-yawed local nodes: P_i = p + R·p_i^U.
* **Legs**: d_i = P_i − B_i, L_i = |d_i|, u_i = d_i/L_i; the components of u_i are the direction
  cosines of seed 000 eq. 16. Leg force f_i > 0 in COMPRESSION: leg i pushes the upper platform
  along +u_i.
* **Statics** (seed 000 eq. 18): external wrench w = [F (N); M (N·m)] on the upper platform, M
  about the upper centroid p, both in the base frame: Jᵀ f + w = 0 with J's rows
  [u_iᵀ, ((R p_i^U) × u_i)ᵀ]; kinematics L̇ = J·[v_p; ω] (v_p the centroid velocity, ω the
  angular velocity, both in the base frame).
* **Twists**: small displacements δx = [δp; δθ] move the pose to (p + δp, exp(skew δθ)·R).

Every function works on floats/numpy and on CasADi SX/MX except the SVD-based conditioning
measures, the workspace sampler and the singular-pose check, which are numpy-only by nature. An
octahedral platform's sides and height may themselves be CasADi symbols (the design NLP's
variables): :meth:`PlatformGeometry.octahedral` then validates nothing numeric and every
kinematic function returns CasADi expressions.
Vectors come back 1-D (numpy) or as columns (CasADi); per-leg quantities are ordered like
``geom.legs``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from sailopt.backend import arccos, is_symbolic
from sailopt.physics.inputs import as_casadi, finite_vector, positive_number
from sailopt.physics.rotations import check_rotation_matrix, rot_z

LOWER_LABELS = ("A1", "B1", "C1")
UPPER_LABELS = ("A2", "B2", "C2")
DEFAULT_LEGS: tuple[tuple[int, int], ...] = ((1, 1), (0, 1), (0, 2), (2, 2), (2, 0), (1, 0))
DEFAULT_LEG_NAMES = ("3", "4", "5", "6", "7", "8")
DEFAULT_HOME_YAW_RAD = math.pi / 3
# unit-circumradius node directions of the octahedral platform (before the home yaw): a platform
# with symbolic sides scales these by its sides, side × (R · unit), the order of operations the
# design NLP's graph was built with (its shipped optimum reproduces bit for bit)
_LOWER_UNIT = np.vstack([np.cos(np.radians([120.0, 0.0, 240.0])),
                         np.sin(np.radians([120.0, 0.0, 240.0])), np.zeros(3)]) / math.sqrt(3.0)
_UPPER_UNIT = np.vstack([np.cos(np.radians([240.0, 0.0, 120.0])),
                         np.sin(np.radians([240.0, 0.0, 120.0])), np.zeros(3)]) / math.sqrt(3.0)


class SingularPoseError(ValueError):
    """The pose is (numerically) singular: Jᵀ f = −w has no unique solution.

    Parameters
    ----------
    condition_number : float
        κ of the homogenised Jacobian at the pose (dimensionless).
    message : str
        The error message.
    """

    def __init__(self, condition_number: float, message: str):
        super().__init__(message)
        self.condition_number = condition_number


def _node_array(name: str, nodes) -> np.ndarray:
    arr = np.array(nodes, dtype=float)
    if arr.ndim != 2 or arr.shape[0] != 3 or arr.shape[1] < 1:
        raise ValueError(f"{name} must be a 3×n array (one column per node), got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {arr!r}")
    arr.setflags(write=False)
    return arr


def _leg_pairs(legs, n_lower: int, n_upper: int) -> tuple[tuple[int, int], ...]:
    try:
        pairs = tuple((int(lo), int(up)) for lo, up in legs)
        raw = [tuple(leg) for leg in legs]
    except (TypeError, ValueError) as exc:
        raise ValueError(f"legs must be 6 pairs (lower index, upper index), got {legs!r}") from exc
    if len(pairs) != 6 or any(len(r) != 2 or any(x != int(x) for x in r) for r in raw):
        raise ValueError(f"legs must be exactly 6 integer pairs (lower, upper), got {legs!r}")
    if len(set(pairs)) != 6:
        raise ValueError(f"legs must be 6 distinct pairs, got {legs!r}")
    for lo, up in pairs:
        if not (0 <= lo < n_lower and 0 <= up < n_upper):
            raise ValueError(
                f"legs entry {(lo, up)} out of range: lower index in [0, {n_lower}), "
                f"upper index in [0, {n_upper})"
            )
    return pairs


@dataclass(frozen=True, eq=False)
class PlatformGeometry:
    """Node coordinates (m) and leg incidence of a six-leg platform.

    Sides and height may be CasADi symbols (:attr:`symbolic`, octahedral platforms only).

    Parameters
    ----------
    lower_nodes_m : numpy.ndarray
        Lower nodes (3×n, m) in the base frame.
    upper_nodes_local_m : numpy.ndarray
        Upper nodes (3×m, m) about the upper centroid with the home yaw already applied.
    legs : tuple of (int, int)
        Six (lower, upper) index pairs.
    height_m : float or SX/MX
        Home height of the upper centroid in m.
    leg_names : tuple of str, optional
        Six distinct leg names (default "3".."8").
    home_yaw_rad, upper_side_m, lower_side_m : float, optional
        Home yaw (rad) and sides (m); set for octahedral platforms, ``None`` for general ones.
    """

    lower_nodes_m: np.ndarray
    upper_nodes_local_m: np.ndarray
    legs: tuple[tuple[int, int], ...]
    height_m: float
    leg_names: tuple[str, ...] = DEFAULT_LEG_NAMES
    home_yaw_rad: float | None = None
    upper_side_m: float | None = None
    lower_side_m: float | None = None

    def __post_init__(self):
        if self.symbolic:  # design variables: only the incidence is checked
            object.__setattr__(self, "legs", _leg_pairs(self.legs, 3, 3))
            return
        lower = _node_array("lower_nodes_m", self.lower_nodes_m)
        upper = _node_array("upper_nodes_local_m", self.upper_nodes_local_m)
        object.__setattr__(self, "lower_nodes_m", lower)
        object.__setattr__(self, "upper_nodes_local_m", upper)
        object.__setattr__(self, "legs", _leg_pairs(self.legs, lower.shape[1], upper.shape[1]))
        object.__setattr__(self, "height_m", positive_number("height_m", self.height_m))
        names = tuple(str(n) for n in self.leg_names)
        if len(names) != 6 or len(set(names)) != 6:
            raise ValueError(f"leg_names must be 6 distinct names, got {self.leg_names!r}")
        object.__setattr__(self, "leg_names", names)
        if np.min(self.home_leg_lengths_m) <= 1e-12 * max(1.0, self.height_m):
            raise ValueError(
                f"legs {self.legs!r} give a zero-length leg at home: {self.home_leg_lengths_m!r}"
            )

    @classmethod
    def octahedral(
        cls,
        a_m: float,
        b_m: float,
        height_m: float,
        home_yaw_rad: float = DEFAULT_HOME_YAW_RAD,
        legs: Sequence[tuple[int, int]] = DEFAULT_LEGS,
    ) -> PlatformGeometry:
        """Octahedral 3-3 platform from its two equilateral triangles.

        Equilateral upper (side ``a_m``) and lower (side ``b_m``) triangles, labelled as in
        seed 000 eq. 12, upper nodes turned by ``home_yaw_rad`` about Z (default π/3: the
        octahedral 3-3 platform in its central pose), home height ``height_m``. Sides and
        height may be CasADi symbols (nodes are then CasADi matrices; nothing numeric is
        validated but the home yaw and the legs).

        Parameters
        ----------
        a_m, b_m, height_m : float or SX/MX
            Upper side a, lower side b and home height H in m.
        home_yaw_rad : float, optional
            Home yaw ψ0 in rad (default π/3).
        legs : sequence of (int, int), optional
            The leg incidence (default :data:`DEFAULT_LEGS`).

        Returns
        -------
        PlatformGeometry
            The platform.
        """
        if is_symbolic(a_m, b_m, height_m):
            psi0 = float(home_yaw_rad)
            upper = ca.DM(rot_z(psi0) @ _UPPER_UNIT)
            return cls(b_m * ca.DM(_LOWER_UNIT), a_m * upper, tuple(legs), height_m,
                       DEFAULT_LEG_NAMES, psi0, a_m, b_m)
        a = positive_number("a_m", a_m)
        b = positive_number("b_m", b_m)
        psi0 = float(home_yaw_rad)
        if not math.isfinite(psi0):
            raise ValueError(f"home_yaw_rad must be finite, got {home_yaw_rad!r}")
        lower = _triangle(b / math.sqrt(3.0), (120.0, 0.0, 240.0))
        upper = rot_z(psi0) @ _triangle(a / math.sqrt(3.0), (240.0, 0.0, 120.0))
        return cls(lower, upper, tuple(legs), height_m, DEFAULT_LEG_NAMES, psi0, a, b)

    @classmethod
    def general(
        cls,
        lower_nodes_m,
        upper_nodes_local_m,
        legs: Sequence[tuple[int, int]],
        height_m: float,
        leg_names: Sequence[str] = DEFAULT_LEG_NAMES,
    ) -> PlatformGeometry:
        """General 6-6 (Stewart–Gough) platform from any nodes and six leg pairs.

        Parameters
        ----------
        lower_nodes_m : array_like
            Lower nodes (3×n, base frame, m).
        upper_nodes_local_m : array_like
            Upper nodes (3×m, about the upper centroid, m).
        legs : sequence of (int, int)
            Six leg pairs (lower index, upper index).
        height_m : float
            Home height of the upper centroid in m.
        leg_names : sequence of str, optional
            Six distinct leg names.

        Returns
        -------
        PlatformGeometry
            The platform.
        """
        return cls(lower_nodes_m, upper_nodes_local_m, tuple(legs), height_m, tuple(leg_names))

    @property
    def symbolic(self) -> bool:
        """True when the sides or the height are CasADi symbols."""
        return is_symbolic(self.height_m, self.upper_side_m, self.lower_side_m)

    @property
    def home_position_m(self):
        """Upper centroid at home, (0, 0, H) in m (a CasADi column when H is a symbol)."""
        if is_symbolic(self.height_m):
            return ca.vertcat(0.0, 0.0, self.height_m)
        return np.array([0.0, 0.0, self.height_m])

    @property
    def home_rotation(self) -> np.ndarray:
        """Orientation at home: the identity (the home yaw lives in the local nodes)."""
        return np.eye(3)

    @property
    def home_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(p_m, R) at home."""
        return self.home_position_m, self.home_rotation

    @cached_property
    def home_leg_lengths_m(self) -> np.ndarray:
        """Leg lengths at home (m): the free / nominal lengths L_home of seed 000 eq. 17."""
        out = leg_lengths_m(self, *self.home_pose)
        out.setflags(write=False)
        return out

    @property
    def upper_circumradius_m(self) -> float:
        """Largest distance of an upper node from the upper centroid (a/√3 when octahedral)."""
        return float(np.max(np.linalg.norm(self.upper_nodes_local_m, axis=0)))

    @property
    def lower_circumradius_m(self) -> float:
        """Largest distance of a lower node from the base origin (b/√3 when octahedral)."""
        return float(np.max(np.linalg.norm(self.lower_nodes_m, axis=0)))

    @property
    def leg_labels(self) -> tuple[str, ...]:
        """Node labels of each leg, e.g. "B1–B2" (only for 3-3 platforms labelled as the seeds)."""
        if self.lower_nodes_m.shape[1] != 3 or self.upper_nodes_local_m.shape[1] != 3:
            return tuple(f"L{lo}–U{up}" for lo, up in self.legs)
        return tuple(f"{LOWER_LABELS[lo]}–{UPPER_LABELS[up]}" for lo, up in self.legs)


def _triangle(radius_m: float, angles_deg: Sequence[float]) -> np.ndarray:
    ang = np.radians(np.asarray(angles_deg, dtype=float))
    return radius_m * np.vstack([np.cos(ang), np.sin(ang), np.zeros_like(ang)])


# --- pose handling --------------------------------------------------------------------------


def _pose(p_m, R):
    """Validated pose; symbolic if either part is, with numeric parts turned into DM."""
    R = check_rotation_matrix("R", R)
    if is_symbolic(p_m, R):
        if is_symbolic(p_m):
            if p_m.numel() != 3:
                raise ValueError(f"p_m must have 3 entries, got shape {p_m.shape}")
            p = ca.reshape(p_m, 3, 1)
        else:
            p = ca.DM(finite_vector("p_m", p_m, 3))
        return p, (R if is_symbolic(R) else ca.DM(R)), True
    return finite_vector("p_m", p_m, 3), R, False


def leg_geometry(geom: PlatformGeometry, p_m, R):
    """(r, d, symbolic): r 3×6 node offsets R·p_i^U, d 3×6 leg vectors P_i − B_i (m).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    r, d : numpy.ndarray or casadi.SX/MX
        Node offsets and leg vectors (3×6 each) in m.
    symbolic : bool
        Whether they are CasADi expressions.
    """
    p, R, sym = _pose(p_m, R)
    lo = [leg[0] for leg in geom.legs]
    up = [leg[1] for leg in geom.legs]
    if geom.symbolic:
        upper = (rot_z(geom.home_yaw_rad) @ _UPPER_UNIT)[:, up]
        r = geom.upper_side_m * ca.mtimes(as_casadi(R), ca.DM(upper))
        p = p if is_symbolic(p) else ca.DM(np.asarray(p, dtype=float))
        return r, r + ca.repmat(p, 1, 6) - geom.lower_side_m * ca.DM(_LOWER_UNIT[:, lo]), True
    if sym:
        r = ca.mtimes(R, ca.DM(geom.upper_nodes_local_m[:, up]))
        d = r + ca.repmat(p, 1, 6) - ca.DM(geom.lower_nodes_m[:, lo])
        return r, d, True
    r = R @ geom.upper_nodes_local_m[:, up]
    return r, r + p[:, None] - geom.lower_nodes_m[:, lo], False


# --- inverse kinematics (seed 000 eqs. 14–17) ----------------------------------------------


def upper_nodes_world(geom: PlatformGeometry, p_m, R):
    """Upper nodes in the base frame, P_i = p + R·p_i^U (3×m, m; seed 000 eq. 14).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        P (3×m) in m.
    """
    p, R, sym = _pose(p_m, R)
    m = geom.upper_nodes_local_m.shape[1]
    if sym:
        return ca.mtimes(R, ca.DM(geom.upper_nodes_local_m)) + ca.repmat(p, 1, m)
    return R @ geom.upper_nodes_local_m + p[:, None]


def leg_vectors(geom: PlatformGeometry, p_m, R):
    """Leg vectors d_i = P_i − B_i from lower to upper node (3×6, m).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        d (3×6) in m.
    """
    return leg_geometry(geom, p_m, R)[1]


def node_offsets_and_leg_vectors(geom: PlatformGeometry, p_m, R):
    """Upper nodes' offsets from the upper centroid and the leg vectors.

    r_i = R·p_i^U and d_i = P_i − B_i (CasADi matrices when anything is symbolic).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    r, d : numpy.ndarray or casadi.SX/MX
        Offsets r (3×6) and leg vectors d (3×6), in m.
    """
    r, d, sym = leg_geometry(geom, p_m, R)
    return (as_casadi(r), as_casadi(d)) if sym else (r, d)


def _lengths(d, sym: bool):
    return ca.sqrt(ca.sum1(d * d)).T if sym else np.linalg.norm(d, axis=0)


def leg_lengths_m(geom: PlatformGeometry, p_m, R):
    """Leg lengths L_i = |P_i − B_i| (6, m; seed 000 eq. 15).

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        L (6) in m.
    """
    _, d, sym = leg_geometry(geom, p_m, R)
    return _lengths(d, sym)


def unit_vectors_and_lengths(d, sym: bool):
    """Leg axes u_i = d_i / L_i and lengths L_i of leg vectors d (3×6, m).

    Parameters
    ----------
    d : numpy.ndarray or casadi.SX/MX
        Leg vectors (3×6) in m.
    sym : bool
        Whether ``d`` is a CasADi expression.

    Returns
    -------
    u : numpy.ndarray or casadi.SX/MX
        Unit vectors (3×6).
    L : numpy.ndarray or casadi.SX/MX
        Lengths (6) in m.
    """
    L = _lengths(d, sym)
    return (d / ca.repmat(L.T, 3, 1), L) if sym else (d / L[None, :], L)


def leg_unit_vectors(geom: PlatformGeometry, p_m, R):
    """Leg axes u_i = d_i / L_i (3×6, dimensionless).

    The direction of a compressive leg force on the upper platform; the entries are the
    direction cosines of seed 000 eq. 16.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        u (3×6), dimensionless.
    """
    _, d, sym = leg_geometry(geom, p_m, R)
    return unit_vectors_and_lengths(d, sym)[0]


def direction_cosine_angles_rad(geom: PlatformGeometry, p_m, R):
    """Angles (rad) of each leg axis with X0, Y0, Z0 (seed 000 eq. 16).

    α_i = arccos(x/l), β_i = arccos(y/l), γ_i = arccos(z/l); 3×6, rows (α, β, γ), columns the legs.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Angles (3×6) in rad.
    """
    u = leg_unit_vectors(geom, p_m, R)
    return arccos(u) if is_symbolic(u) else np.arccos(np.clip(u, -1.0, 1.0))


def leg_length_changes_m(geom: PlatformGeometry, p_m, R):
    """Δl_i = L_i − L_home,i (6, m; seed 000 eq. 17): > 0 when the leg is longer than at home.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    p_m, R : array_like or SX/MX
        The pose: upper centroid p (3, m, base frame) and rotation R (3×3).

    Returns
    -------
    numpy.ndarray or casadi.SX/MX
        Δl (6) in m.
    """
    L = leg_lengths_m(geom, p_m, R)
    home = geom.home_leg_lengths_m
    return L - ca.DM(home) if is_symbolic(L) else L - home
