"""The seeds' working-body models, as printed and in consistent form: one import point.

Seed 000 (Sholanov et al. 2020, IJRER) §3.1 eqs. 2–11 live in :mod:`sailopt.physics.seed000`
(the reactions, eqs. 6 and 8–11, in :mod:`sailopt.physics.seed000_reactions`), its Fig. 4 and
swing-power claim in :mod:`sailopt.physics.seed000_fig4`; seed 001 (Sholanov et
al. 2018, EAI Energy Web) §4 eqs. 3–9 and the cyclogram in :mod:`sailopt.physics.seed001`.
Their module docstrings list the frame, the sign conventions and every place where the printed
equations disagree with themselves or with physics.

Conventions in brief: SI units; y downwind, z up in the wind plane Q; φ > 0 tilts the mast top
downwind (rotation about −X1, as :mod:`sailopt.physics.rotations`); R_Y, R_Z, M_R are the loads
of the working body on the platform at O1.  "printed" functions reproduce the papers' equations
literally (with the typo readings stated); "consistent" ones are the derived counterparts.  Every
field of :class:`SeedWorkingBody` the papers do not give says so in its docstring.
"""

from sailopt.physics.seed000 import (
    FIG4_MASS_KG,
    FIG4_MAST_LENGTH_M,
    FIG4_POWER_W,
    FIG4_SAIL_AREA_M2,
    FIG4_WIND_SPEED_M_S,
    GRAVITY_M_S2,
    SeedWorkingBody,
    consistent_D,
    consistent_F,
    consistent_state_derivative,
    dynamic_force_N,
    rod_and_tip_mass_properties,
    seed000_D,
    seed000_F,
    seed000_state_derivative,
)
from sailopt.physics.seed000_fig4 import (
    CLAIMED_OMEGA_RAD_S,
    CLAIMED_SWING_POWER_W,
    LEVER_FIELDS,
    lever_needed_for_claim,
    seed000_fig4_grid,
    seed000_fig4_maps,
    seed000_swing_power_W,
)
from sailopt.physics.seed000_reactions import (
    consistent_reactions,
    seed000_operating_point,
    seed000_reaction_jacobian,
    seed000_reactions,
    seed000_reactions_tangent,
)
from sailopt.physics.seed001 import (
    CyclogramResult,
    FirstStageResult,
    StageResult,
    seed001_A1,
    seed001_cyclogram,
    seed001_first_stage,
    seed001_lift_N,
    seed001_stage2,
    seed001_stage2_acceleration_m_s2,
    seed001_stage2_characteristic_roots,
    seed001_stage3,
    seed001_stage4,
    seed001_velocity_increment_m_s,
)
from sailopt.physics.seed001_elastic import ElasticCoefficientResult, seed001_elastic_coefficient

__all__ = [
    "CLAIMED_OMEGA_RAD_S", "CLAIMED_SWING_POWER_W", "FIG4_MASS_KG", "FIG4_MAST_LENGTH_M",
    "FIG4_POWER_W", "FIG4_SAIL_AREA_M2", "FIG4_WIND_SPEED_M_S", "GRAVITY_M_S2", "LEVER_FIELDS",
    "SeedWorkingBody", "consistent_D", "consistent_F", "consistent_reactions",
    "consistent_state_derivative", "dynamic_force_N", "lever_needed_for_claim",
    "rod_and_tip_mass_properties", "seed000_D", "seed000_F", "seed000_fig4_grid",
    "seed000_fig4_maps", "seed000_operating_point", "seed000_reaction_jacobian",
    "seed000_reactions", "seed000_reactions_tangent", "seed000_state_derivative",
    "seed000_swing_power_W",
    "CyclogramResult", "ElasticCoefficientResult", "FirstStageResult", "StageResult",
    "seed001_A1", "seed001_cyclogram", "seed001_elastic_coefficient", "seed001_first_stage",
    "seed001_lift_N", "seed001_stage2", "seed001_stage2_acceleration_m_s2",
    "seed001_stage2_characteristic_roots", "seed001_stage3", "seed001_stage4",
    "seed001_velocity_increment_m_s",
]
