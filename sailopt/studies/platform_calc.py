"""``sailopt platform``: the six-leg platform calculator an engineer uses on its own.

Inverse kinematics, Jacobian conditioning and the leg forces under a wrench at one pose, as a
table or JSON. A singular pose is reported as singular (``"singular": true``, forces null, exit 1),
never as huge numbers."""

from __future__ import annotations

import json
import math

import numpy as np

from ..errors import StudyInputError
from ..physics.platform import (
    SINGULAR_CONDITION_LIMIT,
    condition_number,
    leg_forces_N,
    translational_and_rotational_condition,
)
from ..physics.platform_geometry import (
    LOWER_LABELS,
    UPPER_LABELS,
    PlatformGeometry,
    SingularPoseError,
    direction_cosine_angles_rad,
    leg_lengths_m,
    leg_unit_vectors,
    upper_nodes_world,
)
from ..physics.rotations import rotation_from_rpy


def _finite(name: str, values) -> list[float]:
    vals = [float(v) for v in values]
    if not all(math.isfinite(v) for v in vals):
        raise StudyInputError(f"{name}: every value must be a finite number, got {vals}")
    return vals


def platform_report(a_m: float, b_m: float, height_m: float, home_yaw_deg: float = 60.0,
                    pose=None, wrench=None) -> dict:
    """Everything the calculator prints, as a JSON-ready dict (SI units; angles in degrees where the
    key says ``_deg``). ``pose`` = (x, y, z [m], roll, pitch, yaw [deg]); default home (0, 0, H)."""
    for name, v in (("--a", a_m), ("--b", b_m), ("--height", height_m)):
        if not (math.isfinite(v) and v > 0):
            raise StudyInputError(f"{name}: must be a positive length in m, got {v}")
    if not math.isfinite(home_yaw_deg):
        raise StudyInputError(f"--home-yaw: must be a finite angle in degrees, got {home_yaw_deg}")
    try:
        geom = PlatformGeometry.octahedral(a_m, b_m, height_m, math.radians(home_yaw_deg))
    except ValueError as exc:
        raise StudyInputError(f"platform: {exc}") from None
    x, y, z, roll, pitch, yaw = _finite("--pose", pose or (0, 0, height_m, 0, 0, 0))
    w = np.array(_finite("--wrench", wrench or (0, 0, 0, 0, 0, 0)))
    p = np.array([x, y, z])
    R = rotation_from_rpy(math.radians(roll), math.radians(pitch), math.radians(yaw))
    lengths = leg_lengths_m(geom, p, R)
    units = leg_unit_vectors(geom, p, R)
    kappa = condition_number(geom, p, R)
    singular = not kappa <= SINGULAR_CONDITION_LIMIT
    forces = None
    if not singular:
        try:
            forces = leg_forces_N(geom, p, R, w).tolist()
        except SingularPoseError:
            singular = True
    kt, kr = (None, None) if singular else translational_and_rotational_condition(geom, p, R)
    angles = np.degrees(direction_cosine_angles_rad(geom, p, R))
    return {
        "a_m": a_m, "b_m": b_m, "height_m": height_m, "home_yaw_deg": home_yaw_deg,
        "pose": {"position_m": p.tolist(), "roll_deg": roll, "pitch_deg": pitch, "yaw_deg": yaw},
        "wrench_N_Nm": w.tolist(),
        "nodes_lower_m": geom.lower_nodes_m.T.tolist(),
        "nodes_upper_m": np.asarray(upper_nodes_world(geom, p, R)).T.tolist(),
        "node_labels_lower": list(LOWER_LABELS), "node_labels_upper": list(UPPER_LABELS),
        "legs": [list(pair) for pair in geom.legs],
        "leg_names": list(geom.leg_names),
        "leg_lengths_m": lengths.tolist(),
        "leg_length_changes_m": (lengths - geom.home_leg_lengths_m).tolist(),
        "leg_unit_vectors": np.asarray(units).T.tolist() if units.shape[0] == 3 else units.tolist(),
        "leg_direction_angles_deg": np.asarray(angles).T.tolist() if angles.shape[0] == 3
        else angles.tolist(),
        "leg_forces_N": forces,
        "force_sign": "positive = compression",
        "condition_number": None if singular else kappa,
        "condition_translational": kt, "condition_rotational": kr,
        "singular": singular,
    }


def format_report(rep: dict) -> str:
    pos = rep["pose"]["position_m"]
    lines = [f"platform a = {rep['a_m']:g} m, b = {rep['b_m']:g} m, H = {rep['height_m']:g} m, "
             f"home yaw {rep['home_yaw_deg']:g}°",
             f"pose: p = ({pos[0]:.4g}, {pos[1]:.4g}, {pos[2]:.4g}) m, roll/pitch/yaw = "
             f"{rep['pose']['roll_deg']:g}/{rep['pose']['pitch_deg']:g}/{rep['pose']['yaw_deg']:g}°",
             f"{'leg':>4} {'nodes':>8} {'L m':>9} {'ΔL m':>9} {'force N':>12}"]
    for i, name in enumerate(rep["leg_names"]):
        lo, up = rep["legs"][i]
        nodes = f"{rep['node_labels_lower'][lo]}-{rep['node_labels_upper'][up]}"
        f = rep["leg_forces_N"]
        force = "singular" if f is None else f"{f[i]:12.2f}"
        lines.append(f"{name:>4} {nodes:>8} {rep['leg_lengths_m'][i]:9.4f} "
                     f"{rep['leg_length_changes_m'][i]:9.4f} {force:>12}")
    if rep["singular"]:
        lines.append("SINGULAR POSE: the Jacobian is (numerically) rank-deficient; leg forces "
                     "are not unique")
    else:
        lines.append(f"condition number {rep['condition_number']:.4g} (translational "
                     f"{rep['condition_translational']:.4g}, rotational "
                     f"{rep['condition_rotational']:.4g}); leg force > 0 = compression")
    return "\n".join(lines)


def run_platform_calculator(args) -> int:
    rep = platform_report(args.a, args.b, args.height, args.home_yaw, args.pose, args.wrench)
    print(json.dumps(rep, indent=2) if args.json else format_report(rep))
    return 1 if rep["singular"] else 0
