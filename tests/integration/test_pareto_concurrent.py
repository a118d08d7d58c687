"""Two Pareto runs into the same folder at once (issue 16, "Why": a plain run and a --resume
run kept 9 of 16 points): the second is refused by the folder's lock while the first computes,
with exit 2 and one line, within seconds, and touches nothing; the first run's points are all
there, each sealed, and the certificate re-evaluates every one of them."""

import json
import subprocess
import sys
import time

from sailopt.studies.certificate import certify
from sailopt.studies.points import read_sealed
from sailopt.studies.results import points_folder
from tests.pareto_small import small_pareto_study

N_POINTS = 4


def _cli(*args):
    return [sys.executable, "-m", "sailopt.cli", *args]


def test_second_pareto_run_into_the_same_folder_is_refused_and_no_point_is_lost(tmp_path):
    study = small_pareto_study(tmp_path, n_points=N_POINTS)
    out = tmp_path / "front"
    first = subprocess.Popen(_cli("run", str(study), "--out", str(out), "--quiet"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    store = points_folder(out)
    deadline = time.time() + 120
    while time.time() < deadline and first.poll() is None:
        if store.is_dir() and list(store.glob("pareto-*.json")):
            break
        time.sleep(0.05)
    assert first.poll() is None, "the first run should still be computing"
    t0 = time.time()
    second = subprocess.run(_cli("run", str(study), "--out", str(out), "--quiet", "--resume"),
                            capture_output=True, text=True, timeout=60)
    waited = time.time() - t0
    still_running = first.poll() is None
    assert second.returncode == 2, second.stderr
    assert "another sailopt run is writing" in second.stderr and "Traceback" not in second.stderr
    assert len(second.stderr.strip().splitlines()) == 1 and waited < 15
    assert still_running, "the refusal must come while the first run holds the folder"
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err

    # every point of the front is there, sealed, and re-evaluated by the certificate
    names = sorted(p.name for p in (out / "points").glob("*.json"))
    assert names == [f"pareto-n2-{i:03d}.json" for i in range(N_POINTS)]
    assert all(read_sealed(out / "points" / n) is not None for n in names)
    assert not store.exists()
    checks, _ = certify(out)
    failing = [c.name for c in checks if not c.ok]
    # verification: none is never certified (the study opts out of the 3-D run); nothing else
    assert failing == ['not verified in the 3-D model (the study\'s verification is "none")']
    assert any(c.ok and c.name.startswith(f"points/: {N_POINTS} point files, each hash matches")
               for c in checks)
    assert any(c.ok and c.name.startswith("points: every figure recomputed at the stored x")
               for c in checks)

    # the lock is gone with the first run: a resume now reuses every point and changes nothing
    before = json.loads((out / "result.json").read_text())
    subprocess.run(_cli("run", str(study), "--out", str(out), "--quiet", "--resume"),
                   check=True, capture_output=True)
    after = json.loads((out / "result.json").read_text())
    assert after["run"]["pareto_points_reused"] == N_POINTS
    before.pop("run"), after.pop("run")
    assert after == before
