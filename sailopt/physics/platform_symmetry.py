"""The symmetries of a six-leg platform in the horizontal plane, and which legs' rows they make
repeat.

A horizontal orthogonal map S (a rotation about z or a mirror in a vertical plane, z kept) that
maps the lower nodes onto lower nodes and the upper nodes onto upper nodes maps each leg onto a
leg: leg i → leg π(i). The tilt of the upper platform with tilt vector τ (the horizontal
displacement direction of the mast top times the tilt angle φ, rad; rotation vector ẑ × τ) goes
to the tilt with tilt vector Sτ, and a horizontal wind load along d goes to one along Sd (the
vertical lift and the weight are kept). Leg lengths and leg forces are scalars, so

    q_π(i)(Sτ, Sd) = q_i(τ, d)    for every leg i,

and a bound on q at every leg of the image case is the same bound as at every leg of the case.
For the octahedral 3-3 platform at home yaw π/3 the group is D3 (order 6: rotations by 2π/3,
mirror lines at π/6 + kπ/3 in the wind angle α); at any other home yaw only the three rotations
remain (node layout: seed 000 eqs. 12–15).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .platform import PlatformGeometry

# candidate maps: rotations by multiples of 30° and mirror lines at multiples of 15° hold every
# symmetry of a platform whose nodes lie at multiples of 15° (the seeds' layouts); a map that
# is not a symmetry is simply not found, so a general platform gets the identity only
_ROTATION_STEP_RAD = math.pi / 6.0
_MIRROR_STEP_RAD = math.pi / 12.0


def _rotation(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s], [s, c]])


def _mirror(line_angle_rad: float) -> np.ndarray:
    c, s = math.cos(2.0 * line_angle_rad), math.sin(2.0 * line_angle_rad)
    return np.array([[c, s], [s, -c]])


def _node_map(S: np.ndarray, nodes: np.ndarray, tol: float) -> list[int] | None:
    """Index j of the node at S·node_i for every i, or None when some image is not a node."""
    images = S @ nodes[:2]
    out = []
    for i in range(nodes.shape[1]):
        dist = np.linalg.norm(nodes[:2] - images[:, [i]], axis=0)
        j = int(np.argmin(dist))
        if dist[j] > tol or abs(nodes[2, j] - nodes[2, i]) > tol:
            return None
        out.append(j)
    return out


def symmetry_group(geom: PlatformGeometry, tol: float = 1e-9
                   ) -> list[tuple[np.ndarray, tuple[int, ...]]]:
    """The horizontal symmetries of ``geom``, identity first.

    Parameters
    ----------
    geom : PlatformGeometry
        The platform.
    tol : float, optional
        Node matching tolerance (m, relative to the platform's size).

    Returns
    -------
    list of (numpy.ndarray, tuple of int)
        (S 2×2, leg permutation π with leg i → π[i]) per symmetry.
    """
    scale = max(geom.upper_circumradius_m, geom.lower_circumradius_m)
    maps = [_rotation(k * _ROTATION_STEP_RAD) for k in range(12)]
    maps += [_mirror(k * _MIRROR_STEP_RAD) for k in range(12)]
    group = []
    leg_index = {leg: i for i, leg in enumerate(geom.legs)}
    for S in maps:
        lower = _node_map(S, geom.lower_nodes_m, tol * scale)
        upper = _node_map(S, geom.upper_nodes_local_m, tol * scale)
        if lower is None or upper is None:
            continue
        images = [(lower[lo], upper[up]) for lo, up in geom.legs]
        if all(im in leg_index for im in images):
            group.append((S, tuple(leg_index[im] for im in images)))
    return group


def case_key(vectors: Sequence[np.ndarray]) -> tuple[float, ...]:
    """A load case as a hashable key: its vectors' components rounded to 1e-9.

    The cases are built from a few sampled angles, far apart at this scale.

    Parameters
    ----------
    vectors : sequence of numpy.ndarray
        The case's vectors (their own units: rad, -).

    Returns
    -------
    tuple of float
        The rounded components, in order (-0.0 made 0.0).
    """
    return tuple(round(float(c), 9) + 0.0 for v in vectors for c in np.asarray(v).ravel())


def distinct_legs(group: list[tuple[np.ndarray, tuple[int, ...]]],
                  cases: Sequence[Sequence[np.ndarray]]) -> list[list[int]]:
    """The legs whose rows are not repeats, per load case, under a symmetry group.

    For each case (a tuple of horizontal 2-vectors that determine a set of per-leg rows: a
    tilt vector (rad), a wind direction (-); an empty tuple for a quantity that depends on
    neither) the legs, in order, whose rows are not the image under ``group`` of a row kept
    earlier. Rows on the other legs repeat kept rows exactly (module docstring), so keeping
    only these legs leaves the feasible set unchanged.

    Parameters
    ----------
    group : list of (numpy.ndarray, tuple of int)
        From :func:`symmetry_group`.
    cases : sequence of sequence of numpy.ndarray
        The load cases.

    Returns
    -------
    list of list of int
        The kept legs per case.
    """
    kept: set[tuple[tuple[float, ...], int]] = set()
    out = []
    for case in cases:
        vectors = [np.asarray(v, dtype=float) for v in case]
        legs = []
        for i in range(6):
            images = {(case_key([S @ v for v in vectors]), perm[i]) for S, perm in group}
            if images.isdisjoint(kept):
                legs.append(i)
                kept.add((case_key(vectors), i))
        out.append(legs)
    return out


def symmetric_wind_direction_rad(alpha_rad: float) -> float:
    """The wind direction in [π/6, π/2] that the octahedral platform's symmetry maps α to.

    Home yaw π/3: rotations by 2π/3 and mirror lines at π/6 + kπ/3, the dihedral group D3.
    A tilt of ±φ toward α with the wind from α then gives the same six leg lengths and forces,
    permuted among the legs, as at the returned direction: a constraint on every leg at α holds
    if and only if it holds at the representative.

    Parameters
    ----------
    alpha_rad : float
        Wind direction α in rad.

    Returns
    -------
    float
        The representative direction in rad.
    """
    a = math.fmod(float(alpha_rad), 2.0 * math.pi / 3.0)
    if a < 0.0:
        a += 2.0 * math.pi / 3.0
    if a < math.pi / 6.0:
        a = math.pi / 3.0 - a
    elif a > math.pi / 2.0:
        a = math.pi - a
    return a
