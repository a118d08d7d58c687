"""sailopt: optimisation-based design of a swaying toroidal-sail wind power station on a six-leg
parallel manipulator (SHOLKOR).  Layers, bottom to top: ``backend`` → ``physics`` → ``problems`` →
``studies`` → ``reports`` → ``cli``; see ARCHITECTURE.md."""

import os as _os

__version__ = "0.1.0"

# IPOPT's MUMPS calls the OpenBLAS that CasADi bundles, which by default runs one thread per core.
# Another thread count sums in another order, and the periodic design NLP is sensitive enough to
# end at another optimum (measured from one start design: 74.29 kWh with 2 threads, 80.14 kWh
# with 1). One thread, set before CasADi loads its solvers, gives the same numbers on every
# machine (Dask's workers use one too); a variable the user has set is kept and result.json
# records the values in "versions".
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
for _name in BLAS_THREAD_VARIABLES:
    _os.environ.setdefault(_name, "1")
