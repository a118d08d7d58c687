"""Multi-point execution: points stored atomically as they finish, resume recomputes only what is
missing, a SIGKILLed run resumed equals an uninterrupted one, and Dask workers give the serial
answer."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from sailopt.studies.points import Execution, point_key, run_points
from sailopt.studies.results import points_folder

ROOT = Path(__file__).resolve().parents[2]


def square(payload: dict) -> dict:
    return {"x": payload["x"], "y": payload["x"] ** 2}


def test_points_stored_and_resume_computes_only_missing(tmp_path):
    out = tmp_path / "res"
    payloads = [{"x": float(i)} for i in range(5)]
    first = run_points("sq", payloads, square, Execution(out_dir=out, quiet=True))
    assert first.computed == 5 and [r["y"] for r in first.results] == [0, 1, 4, 9, 16]
    store = points_folder(out)
    assert sorted(p.name for p in store.glob("*.json")) == sorted(f"{k}.json" for k in first.keys)
    (store / f"{point_key('sq', payloads[2])}.json").unlink()
    again = run_points("sq", payloads, square, Execution(out_dir=out, resume=True, quiet=True))
    assert again.computed == 1 and again.reused == 4 and again.results == first.results


def test_stored_point_with_other_input_is_not_reused(tmp_path):
    out = tmp_path / "res"
    run_points("sq", [{"x": 2.0}], square, Execution(out_dir=out, quiet=True))
    other = run_points("sq", [{"x": 3.0}], square, Execution(out_dir=out, resume=True, quiet=True))
    assert other.computed == 1 and other.results[0]["y"] == 9.0


def test_dask_local_cluster_of_two_workers_matches_serial(tmp_path):
    payloads = [{"x": float(i)} for i in range(6)]
    serial = run_points("sq", payloads, square, Execution(quiet=True))
    dask_run = run_points("sq", payloads, square, Execution(workers=2, quiet=True))
    assert dask_run.results == serial.results and dask_run.computed == 6


SMALL = """
simulation: {duration_s: 1.0, step_s: 0.005, output_every: 10, tilt_limit_deg: 10.5}
sweep: {wind_speeds_m_s: [4.0, 6.0, 8.0, 10.0, 12.0], duration_s: 1.5, min_tilt_swing_deg: 0.0}
"""


def _small_study(tmp_path) -> Path:
    text = (ROOT / "studies" / "control_turbulent.yaml").read_text()
    keep = []
    skipping = False
    for ln in text.splitlines():
        if ln.startswith(("simulation:", "sweep:")):
            skipping = ln.startswith("sweep:")
            continue
        if skipping and ln.startswith("  "):
            continue
        skipping = False
        keep.append(ln)
    path = tmp_path / "small.yaml"
    path.write_text("\n".join(keep) + SMALL)
    return path


def _result_without_run(out: Path) -> dict:
    res = json.loads((out / "result.json").read_text())
    res.pop("run")
    return res


def _cli(*args):
    return [sys.executable, "-m", "sailopt.cli", *args]


def test_sigkill_then_resume_equals_uninterrupted_run(tmp_path):
    """Kill the run with SIGKILL once some sweep points are stored, resume it: nothing is lost or
    recomputed twice, and result.json equals the uninterrupted run's (apart from the run block)."""
    study = _small_study(tmp_path)
    ref = tmp_path / "ref"
    subprocess.run(_cli("run", str(study), "--out", str(ref), "--quiet"), check=True)
    out = tmp_path / "killed"
    proc = subprocess.Popen(_cli("run", str(study), "--out", str(out), "--quiet"))
    store = points_folder(out)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if store.is_dir() and len(list(store.glob("*.json"))) >= 2:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    stored = len(list(store.glob("*.json")))
    assert 2 <= stored < 5, "the kill should land in the middle of the sweep"
    assert not (out / "result.json").exists()
    subprocess.run(_cli("run", str(study), "--out", str(out), "--quiet", "--resume"), check=True)
    run_block = json.loads((out / "result.json").read_text())["run"]
    assert run_block["sweep_points_reused"] == stored
    assert run_block["sweep_points_computed"] == 5 - stored
    assert _result_without_run(out) == _result_without_run(ref)
    assert not store.exists() and len(list((out / "points").glob("*.json"))) == 5


def test_same_study_twice_serial_and_two_workers_byte_identical(tmp_path):
    """Determinism: result.json of the same study run twice serially and once on two Dask
    workers is byte-identical once the 'run' block (time stamp, timing, counts) is removed."""
    from sailopt.studies.results import to_json_text

    study = _small_study(tmp_path)
    texts = []
    for name, extra in (("a", []), ("b", []), ("dask", ["--workers", "2"])):
        out = tmp_path / name
        subprocess.run(_cli("run", str(study), "--out", str(out), "--quiet", *extra), check=True)
        texts.append(to_json_text(_result_without_run(out)))
    assert texts[0] == texts[1] == texts[2]


def test_existing_scheduler_address_matches_serial():
    """--scheduler: points sent to an already running Dask scheduler (a real local cluster
    started here, reached by its address) give the serial answer."""
    from dask.distributed import LocalCluster

    payloads = [{"x": float(i)} for i in range(5)]
    serial = run_points("sq", payloads, square, Execution(quiet=True))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        remote = run_points("sq", payloads, square,
                            Execution(scheduler=cluster.scheduler_address, quiet=True))
    assert remote.results == serial.results


def test_unreachable_scheduler_is_a_clear_input_error():
    import pytest

    from sailopt.errors import StudyInputError

    with pytest.raises(StudyInputError, match="--scheduler: cannot reach"):
        run_points("sq", [{"x": 1.0}], square,
                   Execution(scheduler="tcp://127.0.0.1:9", quiet=True))


def test_pareto_sigkill_at_random_moments_then_resume(tmp_path):
    """SIGKILL a Pareto run after a random number of stored points (seeded, so the test is
    reproducible), resume it — twice: nothing lost, nothing repeated, the front equals the
    uninterrupted run's."""
    import random

    from tests.pareto_small import small_pareto_study

    rng = random.Random(20261213)
    # points and resume are tested here, not the model: a small front of 5 points, one cold
    # start, no 3-D run (about 3x cheaper than the shipped study's 7-point cut)
    study = small_pareto_study(tmp_path, n_points=5)
    ref = tmp_path / "ref"
    subprocess.run(_cli("run", str(study), "--out", str(ref), "--quiet"), check=True)
    out = tmp_path / "killed"
    store = points_folder(out)
    stored_before = 0
    for _ in range(2):
        target = rng.randint(stored_before + 1, 4)
        args = ["run", str(study), "--out", str(out), "--quiet"]
        proc = subprocess.Popen(_cli(*args, *(["--resume"] if stored_before else [])))
        deadline = time.time() + 180
        while time.time() < deadline and proc.poll() is None:
            if store.is_dir() and len(list(store.glob("pareto-*.json"))) >= target:
                break
            time.sleep(0.02)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        stored = len(list(store.glob("pareto-*.json")))
        assert stored >= stored_before  # nothing lost
        stored_before = stored
    assert not (out / "result.json").exists()
    subprocess.run(_cli("run", str(study), "--out", str(out), "--quiet", "--resume"), check=True)
    res = json.loads((out / "result.json").read_text())
    assert res["run"]["pareto_points_reused"] == stored_before  # nothing repeated
    assert _result_without_run(out) == _result_without_run(ref)
