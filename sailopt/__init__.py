"""sailopt: optimisation-based design of a swaying toroidal-sail wind power station on a six-leg
parallel manipulator (SHOLKOR).  Layers, bottom to top: ``backend`` → ``physics`` → ``problems`` →
``config`` → ``studies`` → ``reports`` → ``cli`` and ``api``; see ARCHITECTURE.md.

The Python API (:mod:`sailopt.api`) is available from the package itself, loaded on first use so
that ``import sailopt`` stays fast: :func:`load_study`, :func:`run` (→ :class:`Result`),
:class:`DesignProblem` (``.from_study(...).solve()`` → :class:`DesignSolution`), :class:`Design`,
:class:`Site`, :class:`StationModel`, :class:`Quantity`."""

import os as _os

from ._version import BLAS_THREAD_VARIABLES, __version__

# IPOPT's MUMPS calls the OpenBLAS that CasADi bundles, which by default runs one thread per core.
# Another thread count sums in another order, and the periodic design NLP is sensitive enough to
# end at another optimum (measured from one start design: 74.29 kWh with 2 threads, 80.14 kWh
# with 1). One thread, set before CasADi loads its solvers, gives the same numbers on every
# machine (Dask's workers use one too); a variable the user has set is kept and result.json
# records the values in "versions".
for _name in BLAS_THREAD_VARIABLES:
    _os.environ.setdefault(_name, "1")

_API_NAMES = ("Constraint", "Design", "DesignProblem", "DesignSolution", "ModelConstants",
              "Quantity", "Result", "Sensitivity", "Site", "StationModel", "TiltTerms",
              "VerificationReport", "design_station", "load_study", "run", "verify")
__all__ = ["BLAS_THREAD_VARIABLES", "__version__", *_API_NAMES]


def __getattr__(name: str):
    # the API pulls in CasADi and the studies: loaded when first asked for, after the BLAS pinning
    if name in _API_NAMES:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'sailopt' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_API_NAMES))
