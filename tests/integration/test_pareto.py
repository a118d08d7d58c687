"""ε-constraint Pareto fronts: dominance marking, warm starts, per-point resume."""

import json
import shutil
from pathlib import Path

import pytest

from sailopt.cli import main
from sailopt.problems.pareto import FrontPoint, mark_front

ROOT = Path(__file__).resolve().parents[2]


def _pt(aep, cost, status="optimal"):
    return FrontPoint(0.0, 1, status, "Solve_Succeeded", aep, cost, 0.0, 1, False, [], [], [], {})


def test_mark_front_dominance_and_failures():
    """(cost, AEP): (1, 1) and (2, 3) are Pareto; (2, 2) is dominated by (2, 3); equal points
    within the solver tolerance do not dominate each other; a failed point stays, marked."""
    pts = [_pt(1.0, 1.0), _pt(2.0, 2.0), _pt(3.0, 2.0), _pt(3.0, 2.0 * (1 + 1e-9)),
           _pt(9.0, 0.5, "not_converged")]
    assert mark_front(pts) == ["pareto", "dominated", "pareto", "pareto", "failed"]


def _small(tmp_path, n_points=6, warm=True):
    text = (ROOT / "studies" / "pareto_aep_cost.yaml").read_text()
    edits = [("n_points: 16", f"n_points: {n_points}"),
             ("warm_start: true", f"warm_start: {'true' if warm else 'false'}"),
             # a fast actuator: with the shipped 0.5 /s the landscape has several local optima
             # and cold and warm chains may end in different ones (the bench reports the shipped
             # front)
             ("windage_rate_max_per_s: 0.5 ", "windage_rate_max_per_s: 1000.0 "),
             # the chain's mechanics are tested here, with whole-m/s bins and two cold starts:
             # with the shipped half-m/s bins and four starts the cold chain alone took 183 s
             ("width_m_s: 0.5", "width_m_s: 1.0"), ("n_starts: 4 ", "n_starts: 2 ")]
    for old, new in edits:
        if old not in text:
            raise AssertionError(f"the shipped Pareto study no longer has {old!r}")
        text = text.replace(old, new)
    # the 3-D verification of a chosen design has its own tests
    text += "\nverification: none\n"
    path = tmp_path / f"p{n_points}{warm}.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def warm_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pareto")
    out = tmp / "warm"
    assert main(["run", str(_small(tmp)), "--out", str(out), "--quiet"]) == 0
    return tmp, out, json.loads((out / "result.json").read_text())


def test_front_is_monotone_and_budgets_respected(warm_run):
    """Raising the cost budget can only raise the best AEP (the feasible set grows), and each
    converged point's cost is within its budget."""
    _, _, res = warm_run
    front = [p for p in res["front"] if p["status"] == "optimal"]
    assert len(front) == len(res["front"])
    for a, b in zip(front, front[1:], strict=False):
        assert b["aep_J"] >= a["aep_J"] * (1 - 1e-6)
    for p in front:
        assert p["cost"] <= p["epsilon"] * (1 + 1e-6)


def test_warm_start_takes_fewer_iterations_than_cold(warm_run, tmp_path):
    _, _, warm = warm_run
    out = tmp_path / "cold"
    assert main(["run", str(_small(tmp_path, warm=False)), "--out", str(out), "--quiet"]) == 0
    cold = json.loads((out / "result.json").read_text())
    # iterations are the search log's (log/solves.csv, not certified), not result.json's
    def iterations(folder):
        lines = (folder / "log" / "solves.csv").read_text().splitlines()
        col = lines[0].split(",").index("iterations")
        return sum(int(ln.split(",")[col]) for ln in lines[1:])

    assert "total_iterations" not in warm["kpis"]
    assert iterations(warm_run[1]) < iterations(out)
    # the NLP is not convex: warm and cold starts may end in different local optima; the warm
    # chain, started from its neighbour's optimum, is never worse than a cold solve by more than
    # 2 % (measured with the harmonic-cycle model: one cold point ends at 80 MJ where the warm
    # chain keeps 187 MJ; with the previous model they agreed within 0.6 %)
    for a, b in zip(warm["front"], cold["front"], strict=True):
        assert a["aep_J"] >= b["aep_J"] * (1 - 2e-2)


def test_resume_recomputes_only_missing_points(warm_run, tmp_path):
    tmp, out, res = warm_run
    study = _small(tmp)
    copy = tmp_path / "resumed"
    shutil.copytree(out, copy)
    files = sorted((copy / "points").glob("pareto-*.json"))
    for f in files[-2:]:
        f.unlink()
    (copy / "result.json").unlink()
    assert main(["run", str(study), "--out", str(copy), "--quiet", "--resume"]) == 0
    again = json.loads((copy / "result.json").read_text())
    assert again["run"]["pareto_points_reused"] == len(files) - 2
    again.pop("run")
    res = dict(res)
    res.pop("run")
    assert again == res


def test_cold_point_runs_every_start_and_keeps_the_best(tmp_path):
    """n_starts applies to a chain's cold solves: the first point with three start designs
    counts the iterations of all three and is at least as good as the single-start point (its
    first start is that very solve)."""
    from sailopt.config.loader import load_study
    from sailopt.problems import design as dn
    from sailopt.problems.pareto import epsilon_chain
    from sailopt.studies.design import problem_inputs

    study = load_study(_small(tmp_path, n_points=2))
    specs, params, limits, bounds, start = problem_inputs(study)
    spec = max(specs, key=lambda s: s.n_sails)
    one = epsilon_chain(spec, params, limits, bounds, start, [3000.0])[0]
    three = epsilon_chain(spec, params, limits, bounds, start, [3000.0], n_starts=3)[0]
    assert one.ok and three.ok and not three.warm
    assert three.aep_J >= one.aep_J * (1 - 1e-9)
    single = dn.solve_design(spec, params, limits | {"cost_budget": 3000.0}, bounds, start)
    assert three.iterations > one.iterations == sum(st["iterations"] for st in single.stages)
