"""Same config, same numbers on every machine: the BLAS thread count is pinned before CasADi
loads IPOPT and MUMPS (sailopt/__init__.py), because a different count sums in a different
order and the periodic design NLP can then end at another optimum."""

import json
import os
import subprocess
import sys


def _env_after_import(env: dict) -> dict:
    code = ("import os, sailopt, json; from sailopt.studies.results import versions; "
            "print(json.dumps({'env': {n: os.environ.get(n) for n in sailopt.BLAS_THREAD_VARIABLES},"
            " 'versions': versions()}))")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


def test_blas_threads_default_to_one_and_are_recorded():
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    got = _env_after_import(env)
    assert got["env"] == {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    assert got["versions"]["openblas_num_threads"] == "1"


def test_a_thread_count_the_user_set_is_kept_and_recorded():
    env = dict(os.environ, OPENBLAS_NUM_THREADS="3")
    got = _env_after_import(env)
    assert got["env"]["OPENBLAS_NUM_THREADS"] == "3"
    assert got["versions"]["openblas_num_threads"] == "3"
