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


# Another CPU, emulated on this one: glibc picks FMA/AVX2 variants of exp, log, sin, atan, pow …
# by CPU (ifunc), so a CPU without them rounds the model's functions differently in the last
# bits. GLIBC_TUNABLES switches those kernels off (ignored where glibc lacks them); measured
# here, it changes CasADi's sin/cos/exp/log/atan/pow/tanh results, and it moved the coupled
# orbit stage of the shipped periodic study from 64.09 to 69.26 kWh. Two BLAS/OpenMP threads
# change the summation order of MUMPS too.
OTHER_CPU = {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX",
             "OPENBLAS_NUM_THREADS": "2", "OMP_NUM_THREADS": "2"}


def _periodic_small_kept(tmp_path, env_extra: dict, tag: str, start_factor: float = 1.0
                         ) -> dict:
    import yaml

    from sailopt.config.design import DesignStart
    from tests.integration.test_design_periodic import SMALL_STUDY

    start = {k: float(v) * start_factor for k, v in DesignStart().model_dump().items()}
    study = dict(SMALL_STUDY, name=f"periodic_small_{tag}", n_starts=2, start=start)
    path = tmp_path / f"{tag}.yaml"
    path.write_text(yaml.safe_dump(study))
    out = tmp_path / f"out_{tag}"
    env = dict(os.environ, **env_extra)
    proc = subprocess.run([sys.executable, "-m", "sailopt.cli", "run", str(path), "--out",
                           str(out), "--quiet"], env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads((out / "result.json").read_text())


def test_periodic_design_is_the_same_on_another_cpu(tmp_path):
    """Rounding-level changes (other libm kernels, other thread counts, and every start value
    moved by 1e-13 relative, all at once) leave the kept periodic design the same: objective to
    1e-9 and every design value to 1e-6 relative. Before the orbit stage was solved bin by bin,
    the shipped study's kept design moved from 80.14 to 74.49 kWh between two CPUs."""
    import math

    here = _periodic_small_kept(tmp_path, {}, "here")
    other = _periodic_small_kept(tmp_path, OTHER_CPU, "other", start_factor=1.0 + 1e-13)
    a, b = here["kpis"]["aep_J"], other["kpis"]["aep_J"]
    assert math.isclose(a, b, rel_tol=1e-9), (a, b)
    for name, q in here["design"].items():
        if isinstance(q, dict) and "value" in q:
            assert math.isclose(q["value"], other["design"][name]["value"], rel_tol=1e-6,
                                abs_tol=1e-9), name
