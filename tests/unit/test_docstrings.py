"""numpydoc on the public API and the physics layer (issue 14): every public function, method,
property and class of the modules listed below has a docstring with a summary line, a
"Parameters" section naming every parameter it takes (a class: its constructor's) and a
"Returns" section when it returns a value. The check is numpydoc's own validator
(``numpydoc.validate``, error codes GL08, SS01, PR01, PR02, RT01); units are a matter of review.

The list is explicit: a module joins it once its docstrings are converted (``physics.seed_models``
only re-exports seed000's and seed001's names, checked there). ``physics.tilt``,
``physics.aero``, ``problems.design`` and ``studies.verification`` are not converted yet; the
names ``sailopt`` re-exports from them are listed in ``EXPORTS_NOT_CONVERTED``."""

from __future__ import annotations

import importlib
import inspect

import pytest

validate = pytest.importorskip("numpydoc.validate").validate
from numpydoc.docscrape import get_doc_object  # noqa: E402

import sailopt  # noqa: E402

CONVERTED = (
    "sailopt.api", "sailopt.backend", "sailopt.errors",
    "sailopt.physics.body", "sailopt.physics.dynamics", "sailopt.physics.energy",
    "sailopt.physics.iec_wind",
    "sailopt.physics.inputs", "sailopt.physics.legs", "sailopt.physics.platform_geometry",
    "sailopt.physics.limits", "sailopt.physics.planar", "sailopt.physics.platform",
    "sailopt.physics.platform_symmetry", "sailopt.physics.rotations", "sailopt.physics.sail",
    "sailopt.physics.seed000", "sailopt.physics.seed000_fig4",
    "sailopt.physics.seed000_reactions", "sailopt.physics.seed001",
    "sailopt.physics.seed001_elastic", "sailopt.physics.seed_chain",
    "sailopt.physics.springs", "sailopt.physics.station",
    "sailopt.physics.wind",
    "sailopt.problems.audit", "sailopt.problems.jit", "sailopt.problems.linearize",
    "sailopt.problems.pareto", "sailopt.problems.portable", "sailopt.problems.run_stream",
    "sailopt.problems.simulation", "sailopt.problems.simulation_result",
    "sailopt.problems.step_functions", "sailopt.problems.windage_laws",
    "sailopt.problems.collocation.floquet", "sailopt.problems.collocation.periodic",
    "sailopt.problems.collocation.station_cycle",
    "sailopt.problems.preload.active_set", "sailopt.problems.preload.cvxpy_solver",
    "sailopt.problems.preload.formulation",
)

# names sailopt re-exports from modules whose docstrings are not converted yet (owned elsewhere)
EXPORTS_NOT_CONVERTED = {
    "ModelConstants": "sailopt.physics.tilt",
    "Site": "sailopt.problems.design.spec",
    "VerificationReport": "sailopt.studies.verification",
    "design_station": "sailopt.studies.verification",
}

CODES = {"GL08": "no docstring", "SS01": "no summary", "PR01": "parameter not documented",
         "PR02": "documented parameter that does not exist", "RT01": "no Returns section"}


def _members(cls) -> list[str]:
    """Public methods and properties a class defines itself (inherited ones are checked where
    they are defined)."""
    names = []
    for name, attr in vars(cls).items():
        if name.startswith("_"):
            continue
        fn = attr.__func__ if isinstance(attr, staticmethod | classmethod) else attr
        if inspect.isfunction(fn) or isinstance(attr, property):
            names.append(name)
    return names


def _public_names(module_name: str) -> list[str]:
    """Dotted names of the module's public functions and classes (``__all__`` where it has one)
    that it defines itself, and of their public methods and properties."""
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", [n for n in vars(module) if not n.startswith("_")])
    out = []
    for name in names:
        obj = getattr(module, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if obj.__module__ != module_name:
            continue  # re-exported: checked in its own module
        out.append(f"{module_name}.{obj.__qualname__}")
        if inspect.isclass(obj):
            out += [f"{module_name}.{obj.__qualname__}.{m}" for m in _members(obj)]
    return out


def _problems(dotted: str) -> list[str]:
    return [f"{dotted}: {code} {message}" for code, message in validate(dotted)["errors"]
            if code in CODES]


@pytest.mark.parametrize("module_name", CONVERTED)
def test_public_names_have_numpydoc_sections(module_name):
    names = _public_names(module_name)
    assert names, f"{module_name} has no public function or class to check"
    problems = [p for name in names for p in _problems(name)]
    assert not problems, "\n".join(problems)


def test_every_export_of_sailopt_is_checked_or_listed():
    """Each name ``sailopt`` exports is defined in a converted module (so the test above checks
    it) or listed as not converted, with the module it comes from."""
    unchecked = {}
    for name in sailopt.__all__:
        obj = getattr(sailopt, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if obj.__module__ not in CONVERTED:
            unchecked[name] = obj.__module__
    assert unchecked == EXPORTS_NOT_CONVERTED


def test_the_validator_finds_a_missing_section():
    """The check can fail: a function with an undocumented parameter and no Returns section is
    reported as PR01 and RT01."""
    codes = {code for code, _ in validate(get_doc_object(_undocumented))["errors"]}
    assert {"PR01", "RT01"} <= codes


def _undocumented(x_m):
    """A length doubled."""
    return 2.0 * x_m
