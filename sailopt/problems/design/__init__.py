"""The design NLP of the station (IPOPT, exact derivatives), both power models.

``spec`` what fixes the graph (:class:`DesignSpec`) and the site parameter (:class:`Site`);
``layout`` the decision vector by name; ``rows`` the named constraint rows; ``quasi_static`` and
``periodic`` the two power models' per-bin rows; ``nlp`` the model and IPOPT
(:class:`DesignNLP`, :func:`design_nlp`); ``solution`` a solve's record and the post-solve
settling; ``strategy`` start heuristics, the homotopy, multi-start and the best sail count.
"""

from .layout import VariableLayout, base_name, bin_parts
from .nlp import DesignNLP, build_expressions, design_nlp, tilt_terms_of
from .solution import (
    DesignSolution,
    objective_of,
    require_converged,
    settle_flat_directions,
    tighten_design_force_bound,
    tighten_leg_rate_bound,
    tighten_static_force_bound,
    trim_windage,
)
from .spec import (
    AEP_SCALE_J,
    BIN_VARIABLES,
    COST_SCALE,
    DESIGN_NAMES,
    DESIGN_VARIABLES,
    FORCE_SCALE_N,
    LIMITS,
    OBJECTIVE_UNITS,
    OBJECTIVES,
    PARAMETERS,
    POWER_MODELS,
    SUCCESS,
    DesignSpec,
    Site,
    qs_spec,
    status_of,
)
from .strategy import (
    best_over_sail_counts,
    initial_guess,
    keep_best_start,
    periodic_start,
    perturbed_designs,
    solve_design,
    solve_start,
    start_designs,
)

__all__ = [
    "AEP_SCALE_J", "BIN_VARIABLES", "COST_SCALE", "DESIGN_NAMES", "DESIGN_VARIABLES",
    "FORCE_SCALE_N", "LIMITS", "OBJECTIVES", "OBJECTIVE_UNITS", "PARAMETERS", "POWER_MODELS",
    "SUCCESS", "DesignNLP", "DesignSolution", "DesignSpec", "Site", "VariableLayout",
    "base_name", "best_over_sail_counts", "bin_parts", "build_expressions", "design_nlp",
    "initial_guess", "keep_best_start", "objective_of", "periodic_start",
    "perturbed_designs", "qs_spec", "require_converged", "solve_design", "solve_start",
    "start_designs", "status_of", "settle_flat_directions", "tighten_design_force_bound",
    "tighten_leg_rate_bound", "tighten_static_force_bound", "tilt_terms_of", "trim_windage",
]
