"""The version and the BLAS thread variables, in a module of their own so that the modules that
record them (result.json's "versions", the output marker, ``--version``) import neither the
package's API facade nor anything above their layer."""

__version__ = "0.1.0"

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
"""The thread-count variables of the OpenBLAS that CasADi bundles (pinned in ``sailopt``)."""
