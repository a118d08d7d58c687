"""A multi-start's ends by basin (issue 18, item 2) and the live stage hook (item 3), on a small
quasi-static study: space-filling starts through the study's own path, the basins recorded in
result.json and the report, a start that IPOPT fails reported as failed and never kept."""

import math
from dataclasses import replace

import pytest
import yaml

from sailopt.cli import main
from sailopt.problems import design as dn
from sailopt.problems.design.starts import basin_summary
from sailopt.problems.design.strategy import SAME_OPTIMUM_REL
from sailopt.reports.document import report_markdown
from tests.integration.test_design import BOUNDS, LIMITS, START  # test_design's small design

SMALL = dn.DesignSpec(n_sails=1, bin_speeds_m_s=(2.0, 4.0, 6.0, 8.0),
                      tilt_limit_rad=math.radians(10), n_alpha=3)

PARAMS = dn.Site(1.225, 3.5, 0.0, 42.0, 1.35, 0.5)


STUDY = {"name": "tiny_space_filling", "kind": "design", "n_wind_directions": 3,
         "bins": {"first_m_s": 2.0, "last_m_s": 8.0, "width_m_s": 2.0},
         "verification": "none", "n_starts": 4, "start_sampling": "space_filling",
         "start_seed": 11}


@pytest.fixture(scope="module")
def space_filling():
    """The small study's NLP from its 4 space-filling starts (the study's own inputs)."""
    from sailopt.config.loader import parse_study_dict
    from sailopt.studies.design import problem_inputs

    study = parse_study_dict(STUDY)
    specs, site, limits, bounds, start = problem_inputs(study)
    return dn.solve_design(specs[0], site, limits, bounds, start, n_starts=4,
                           start_sampling="space_filling", seed=11)


def test_space_filling_starts_are_recorded_by_basin(space_filling):
    starts = space_filling.starts
    assert [s["start"] for s in starts] == [1, 2, 3, 4]
    kept = [s for s in starts if s["kept"]]
    assert len(kept) == 1 and kept[0]["basin"] == 1
    good = [s for s in starts if s["objective"] is not None]
    # the best end, or an earlier one tied with it within SAME_OPTIMUM_REL (keep_best_start)
    best = max(s["objective"] for s in good)
    assert kept[0]["objective"] >= best * (1 - SAME_OPTIMUM_REL)
    assert space_filling.objective_value == kept[0]["objective"]
    assert all((s["basin"] is None) == (s["objective"] is None) for s in starts)
    # the kept end is the earliest start within the tie tolerance of the best
    first = min(s["start"] for s in good
                if s["objective"] >= kept[0]["objective"] * (1 - SAME_OPTIMUM_REL))
    assert kept[0]["start"] == first
    # basins are numbered best first, and ends of one basin share their objective
    for s in good:
        assert s["objective"] <= kept[0]["objective"] * (1 + SAME_OPTIMUM_REL)
        if s["basin"] == 1:
            assert s["objective"] == pytest.approx(kept[0]["objective"], rel=1e-6)
    by_basin = sorted({s["basin"] for s in good})
    assert by_basin == list(range(1, len(by_basin) + 1))
    summary = basin_summary(starts)
    assert summary["best"]["n_starts"] == sum(s["basin"] == 1 for s in starts)
    assert summary["n_starts"] == 4


def test_the_report_says_how_many_starts_reached_the_best_basin(space_filling):
    result = {"kind": "design", "status": "feasible", "starts": space_filling.starts}
    text = report_markdown(result, {})
    summary = basin_summary(space_filling.starts)
    assert f"{summary['best']['n_starts']} of 4 reached the best basin" in text
    assert summary["summary"] in text
    assert "| basin |" in text


def test_a_study_run_prints_live_stage_lines_and_the_basin_line(tmp_path, capsys):
    """``sailopt run`` of the study: each start's stages printed as they end (on_stage), then
    the start's result on a line of its own; the summary names the basins; --quiet prints no
    progress."""
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(STUDY))
    assert main(["run", str(path), "--out", str(tmp_path / "a")]) in (0, 1)
    captured = capsys.readouterr()
    lines = [ln for ln in captured.err.splitlines() if "design:" in ln or ln.startswith("      ")]
    for k in range(1, 5):
        head = next(i for i, ln in enumerate(lines) if f"start {k} of 4 …" in ln)
        result = next(i for i, ln in enumerate(lines) if f"start {k} of 4:" in ln)
        assert result > head + 1
        assert all(ln.startswith("      ") for ln in lines[head + 1:result])
        assert "cold start:" in lines[head + 1]
    assert "reached the best basin" in captured.out
    assert main(["run", str(path), "--out", str(tmp_path / "b"), "--quiet"]) in (0, 1)
    assert "design:" not in capsys.readouterr().err


def test_on_stage_gets_every_stage_as_it_ends():
    calls = []
    sol = dn.solve_start(SMALL, PARAMS, LIMITS, BOUNDS, START,
                         on_stage=lambda name, row: calls.append((name, row)))
    assert [name for name, _ in calls] == [st["stage"] for st in sol.stages]
    assert [row for _, row in calls] == sol.stages
    assert calls[0][1]["status"] == sol.stages[0]["status"]


def test_a_start_ipopt_fails_is_reported_failed_and_never_kept():
    """Start 2 stopped by IPOPT's iteration limit (a real IPOPT failure, through map_starts as
    the Dask path runs starts): its record has IPOPT's status, no objective and no basin, the
    summary counts it as failed, and another start is kept."""
    stopped = replace(SMALL, max_iterations=3)

    def map_starts(designs):
        return [dn.solve_start(stopped if k == 1 else SMALL, PARAMS, LIMITS, BOUNDS, d)
                for k, d in enumerate(designs)]

    sol = dn.solve_design(SMALL, PARAMS, LIMITS, BOUNDS, START, n_starts=3,
                          map_starts=map_starts, start_sampling="space_filling", seed=5)
    failed = sol.starts[1]
    assert failed["status"] not in dn.SUCCESS and failed["objective"] is None
    assert failed["basin"] is None and not failed["kept"]
    assert sol.ok and any(s["kept"] for s in sol.starts if s["start"] != 2)
    summary = basin_summary(sol.starts)
    assert summary["failed"] == [{"start": 2, "status": failed["status"]}]
    assert summary["summary"].endswith("1 failed")
