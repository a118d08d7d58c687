"""Progress on long runs (issue 17, item 5): the bar shows only after its delay, says what is
counted, is silent with --quiet, and always ends its line (also when the run fails)."""

import io

import pytest

from sailopt.cli import build_parser
from sailopt.studies.build import ProgressBar


def test_bar_counts_and_ends_its_line_when_the_loop_fails():
    out = io.StringIO()
    bar = ProgressBar("poses", 10, "", quiet=False, after_s=0.0, stream=out)
    with pytest.raises(RuntimeError):
        try:
            for i in range(1, 11):
                bar.update(i)
                if i == 5:
                    raise RuntimeError("a pose failed")
        finally:
            bar.close()
    text = out.getvalue()
    assert "5/10 poses (50 %)" in text and text.endswith("\n")


def test_quiet_bar_prints_nothing():
    out = io.StringIO()
    bar = ProgressBar("simulated", 100.0, "s", quiet=True, after_s=0.0, stream=out)
    bar.update(50.0)
    bar.close()
    assert out.getvalue() == ""


def test_quiet_option_of_run_and_verify():
    parser = build_parser()
    assert parser.parse_args(["run", "s.yaml", "--quiet"]).quiet
    assert parser.parse_args(["verify", "r", "--quiet"]).quiet
    assert not parser.parse_args(["verify", "r"]).quiet


def test_design_start_progress_names_the_stage_and_ends_its_line_on_failure():
    """Design stages (issue 17, item 5): a line per start as it begins, ended with its status,
    AEP, iterations and time, one line per stage; a start that raises leaves no open line."""
    from types import SimpleNamespace

    from sailopt.studies.design import StartProgress

    out = io.StringIO()
    progress = StartProgress(stream=out)
    progress.begin("2 sail(s), quasi_static model, start 1 of 2")
    assert not out.getvalue().endswith("\n")
    sol = SimpleNamespace(return_status="Solve_Succeeded", outputs={"aep_J": 3.6e7}, stages=[
        {"stage": "cold start", "status": "Solve_Succeeded", "iterations": 40, "wall_time_s": 1.2},
        {"stage": "warm start", "status": "Solve_Succeeded", "iterations": 5, "wall_time_s": 0.3}])
    progress.end(sol)
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("  design: 2 sail(s), quasi_static model, start 1 of 2 … "
                               "Solve_Succeeded, AEP 10 kWh, 45 iterations (")
    assert lines[1] == "      cold start: Solve_Succeeded, 40 iterations, 1.2 s"
    assert lines[2] == "      warm start: Solve_Succeeded, 5 iterations, 0.3 s"
    progress.begin("2 sail(s), quasi_static model, start 2 of 2")
    with pytest.raises(RuntimeError):
        try:
            raise RuntimeError("IPOPT crashed")
        finally:
            progress.close()
    assert out.getvalue().endswith("start 2 of 2 …\n")


def test_quiet_design_progress_prints_nothing():
    from sailopt.studies.design import StartProgress

    out = io.StringIO()
    progress = StartProgress(quiet=True, stream=out)
    progress.begin("1 sail(s), start 1 of 1")
    progress.note("kept 1 sail(s)")
    progress.close()
    assert out.getvalue() == ""


def test_cli_error_after_an_open_progress_line_starts_a_line_of_its_own(monkeypatch, capsys):
    """A run failing while a bar is drawn: the bar's line is ended before the error message."""
    import sys

    from sailopt import cli
    from sailopt.errors import StudyInputError

    def failing(args):
        bar = ProgressBar("poses", 10, "", after_s=0.0)  # draws on stderr as cli.main sees it
        bar.update(3)
        sys.stderr.write("")  # an empty write keeps the line open
        raise StudyInputError("a pose failed", "study")

    monkeypatch.setattr(cli, "_cmd_validate", failing)
    assert cli.main(["validate", "x.yaml"]) == 2
    err = capsys.readouterr().err
    assert "3/10 poses (30 %)\nerror: " in err
    assert sys.stderr is not None and not isinstance(sys.stderr, cli._LineEnds)
