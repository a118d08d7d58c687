"""Named aerodynamic scenarios of the sail's fitted model (issue 19, item 4): the spread between
the shipped data sets and the disc-wing fit's confidence band, as sets of the attached-flow
constants of :class:`~sailopt.physics.aero.FittedAeroConstants`.

Every scenario changes only the attached-flow constants (lift-slope factor k_L, vortex lift
K_v, zero-lift drag C_D0, span efficiency e); the post-stall normal force, the stall onset and
its width stay the study's (named assumptions: with the data stall model the design cycle never
reaches the stall blend). The values are derived from the shipped fits and re-derived by
``tests/unit/test_aero_scenarios.py``:

- ``disc_wing``: the Potts & Crowther disc-wing fit, the fitted model's nominal constants;
- ``ring_ar1p0`` and ``ring_ar1p5``: Fletcher's ring-wing fits at the aspect ratios that
  bracket the sail's (the shipped sail has AR 1.275): a ring's higher lift slope, its edge
  vortices and its low drag (C_D0 and e at their bounds: the data do not determine them);
- ``disc_band_low_ld`` and ``disc_band_high_ld``: the disc fit moved to the edge of its
  linearised confidence band, ∓2 standard deviations of the lift-to-drag ratio at 10°
  incidence (the sail's working incidence) for the sail's aspect ratio 1.275
  (:func:`~sailopt.physics.aero_data.confidence_band_constants`): mainly C_D0 ± 0.026, k_L and
  K_v along their −0.92 correlation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import MappingProxyType

from .aero import FITTED_CONSTANTS, FittedAeroConstants

SCENARIO_CONSTANTS = ("lift_slope_factor", "vortex_lift_coefficient",
                      "zero_lift_drag_coefficient", "oswald_efficiency")
"""The constants a scenario sets (the attached-flow ones)."""

BAND_SIGMAS = 2.0
"""Standard deviations of the confidence-band scenarios (-): about the 95 % band."""
BAND_INCIDENCE_RAD = math.radians(10.0)
"""Incidence (rad) at which the band scenarios move the lift-to-drag ratio: the sail's working
incidence (the tilt limit of the shipped studies)."""
BAND_ASPECT_RATIO = 1.275
"""Aspect ratio (-) at which the band scenarios are derived: the shipped sail's D²/planform."""


def _fit(name: str) -> MappingProxyType:
    return MappingProxyType({k: FITTED_CONSTANTS[name][k] for k in SCENARIO_CONSTANTS})


SCENARIOS = MappingProxyType({
    "disc_wing": _fit("potts_crowther_2002_frisbee"),
    "ring_ar1p0": _fit("fletcher_1957_ring_ar1p0"),
    "ring_ar1p5": _fit("fletcher_1957_ring_ar1p5"),
    # aero_data.confidence_band_constants("potts_crowther_2002_frisbee", ∓BAND_SIGMAS,
    # BAND_INCIDENCE_RAD, BAND_ASPECT_RATIO); the test re-derives them
    "disc_band_low_ld": MappingProxyType({
        "lift_slope_factor": 1.16949, "vortex_lift_coefficient": 3.26200,
        "zero_lift_drag_coefficient": 0.129496, "oswald_efficiency": 0.867227}),
    "disc_band_high_ld": MappingProxyType({
        "lift_slope_factor": 1.25757, "vortex_lift_coefficient": 3.00601,
        "zero_lift_drag_coefficient": 0.0778938, "oswald_efficiency": 0.803914}),
})
"""Scenario name → the attached-flow constants it sets (-)."""

SCENARIO_NAMES = tuple(SCENARIOS)
NOMINAL_SCENARIO = "disc_wing"
"""The scenario whose constants are the fitted model's defaults."""

DESCRIPTIONS = MappingProxyType({
    "disc_wing": "disc-wing fit (Potts & Crowther 2002): the nominal constants",
    "ring_ar1p0": "ring-wing fit, AR 1 (Fletcher 1957, NACA TN 4117)",
    "ring_ar1p5": "ring-wing fit, AR 1.5 (Fletcher 1957, NACA TN 4117)",
    "disc_band_low_ld": "disc-wing fit at -2 sigma of its lift-to-drag ratio at 10 deg",
    "disc_band_high_ld": "disc-wing fit at +2 sigma of its lift-to-drag ratio at 10 deg",
})


@dataclass(frozen=True)
class AeroScenario:
    """A named scenario: its name, what it is, and the constants it sets (name → value, -)."""

    name: str
    description: str
    constants: MappingProxyType

    def applied(self, base: FittedAeroConstants) -> FittedAeroConstants:
        """``base`` with this scenario's constants (the rest, stall and post-stall, kept)."""
        return replace(base, **dict(self.constants))


def scenario(name: str) -> AeroScenario:
    """The scenario ``name`` (one of :data:`SCENARIO_NAMES`); ValueError naming it otherwise."""
    if name not in SCENARIOS:
        raise ValueError(f"no aerodynamic scenario {name!r}; known: {', '.join(SCENARIO_NAMES)}")
    return AeroScenario(name, DESCRIPTIONS[name], SCENARIOS[name])
