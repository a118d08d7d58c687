"""The report leads with the answer: status in the first line (words and colour), the headline
block before the figures and the folded tables, and none of the defects of issue 17."""

from sailopt.reports.document import (
    constraint_state,
    report_html,
    report_markdown,
    status_line,
)
from sailopt.reports.front import front_groups


def _c(name, value, lower, upper, satisfied=True):
    margins = [x for x in (None if lower is None else value - lower,
                           None if upper is None else upper - value) if x is not None]
    return {"name": name, "value": value, "lower": lower, "upper": upper, "unit": "J",
            "satisfied": satisfied, "margin": min(margins)}


def _design(**extra):
    result = {"kind": "design", "status": "feasible", "study": {"name": "t"},
              "kpis": {"aep_J": 3.6e8, "power_per_bin_W": [10.0, 100.0], "cost_proxy": 1.0},
              "design": {"n_sails": {"value": 2, "unit": "-"},
                         "outer_diameter_m": {"value": 8.0, "unit": "m"}},
              "constraints": [_c("work within wind work", 5.55e-17, None, 0.0),
                              _c("amplitude within breakdown", -0.17, None, 0.0),
                              _c("leg length", 2.0, 0.5, 3.0)],
              "sensitivities": [{"constraint": "work within wind work",
                                 "d_objective_d_limit": 3.6e6, "unit": "J per J"}],
              "audit": {"verdict": "pass", "flagged_consistent": 0, "flagged_seed_figures": 0,
                        "lines": []},
              "solver": {"status": "Solve_Succeeded", "stages": [
                  {"iterations": 45, "stage": "start 1: cold start", "status": "Solve_Succeeded"}]}}
    result.update(extra)
    return result


def test_satisfied_row_at_its_limit_is_binding_not_minus_one():
    """A g(x) ≤ 0 row met within tolerance (value 5.6e-17 above 0) is binding, margin 0; it never
    reads "relative margin −1"."""
    assert constraint_state(_c("g", 5.55e-17, None, 0.0)) == ("binding", 0.0)
    state, rel = constraint_state(_c("g", -0.17, None, 0.0))
    assert state == "ok" and rel is None  # a zero limit has no relative margin
    assert constraint_state(_c("L", 2.0, 0.5, 3.0)) == ("ok", 1.0 / 3.0)
    text = report_markdown(_design(), {})
    assert "| -1 |" not in text and "0 (at the limit)" in text


def test_first_line_is_the_status_and_headline_precedes_tables():
    text = report_markdown(_design(), {})
    # a design not run in the 3-D model is flagged, in amber, from the first line on
    assert text.splitlines()[0] == "**⚠ FEASIBLE, WITH FLAGS — not verified in the consistent " \
        "3-D model**"
    assert text.index("AEP, design model") < text.index("Binding constraints") \
        < text.index("<details>")
    assert "100 kWh" in text  # 3.6e8 J
    assert "not verified in 3-D yet" in text
    # the solver stages are words, not a raw Python dict
    assert "start 1: cold start: Solve_Succeeded, 45 iterations" in text
    assert "{'iterations'" not in text
    # a sensitivity in J per unit is shown in kWh, the headline's unit
    assert "1 kWh per J" in text


def test_failed_result_says_so_in_words_and_colour():
    bad = _design(constraints=[_c("leg force", 3e5, None, 2e5, satisfied=False)])
    level, line = status_line(bad)
    assert level == "failed" and "FAILED" in line and "leg force" in line
    html = report_html(bad, {})
    assert "<p class='status failed' id='status'>FEASIBLE — FAILED" in html
    assert report_markdown(bad, {}).splitlines()[0].startswith("**✗ FEASIBLE — FAILED")


def test_flagged_seed_figures_are_named_in_the_first_line():
    """A pass verdict with flagged seed figures is 'with flags', in amber, never a bare pass."""
    res = _design(audit={"verdict": "pass", "flagged_consistent": 0, "flagged_seed_figures": 6,
                         "lines": []})
    level, line = status_line(res)
    assert level == "flagged" and "6 of the seeds' figures break" in line
    assert "class='status flagged'" in report_html(res, {})


def test_verified_aep_slot_shows_the_3d_figure():
    res = _design(verification={"aep_3d_kWh": 81.25, "holds": True})
    assert "81.25 kWh" in report_markdown(res, {})
    res = _design(verification={"aep_3d_kWh": 81.25, "holds": False, "reasons": ["tilt"]})
    assert status_line(res)[0] == "failed"


def test_no_negative_zero():
    res = _design(kpis={"aep_J": -1e-9, "power_per_bin_W": [0.0, 0.0], "cost_proxy": -0.0})
    text = report_markdown(res, {})
    assert "-0 kWh" not in text and "| -0 |" not in text


def test_front_duplicates_fold_into_one_design():
    """Budgets past the saturation give the same design: one group, counted."""
    front = [{"label": "pareto", "aep_J": 1.0e8, "cost": 1000.0, "epsilon": 1000.0},
             {"label": "pareto", "aep_J": 2.0e8, "cost": 2000.0, "epsilon": 2000.0},
             {"label": "pareto", "aep_J": 2.0e8, "cost": 2000.0, "epsilon": 3000.0},
             {"label": "pareto", "aep_J": 2.0e8 * (1 + 1e-9), "cost": 2000.0, "epsilon": 4000.0},
             {"label": "failed", "aep_J": None, "cost": None, "epsilon": 5000.0}]
    assert front_groups(front) == [[0], [1, 2, 3], [4]]


def _verification(holds=True, fell=False):
    """A verification block as verification_record writes it (a fallen run's NaN as null)."""
    bins = []
    for v, p, p3 in ((3.0, 0.1, 0.1), (6.0, 10.0, 9.4), (9.0, 40.0, None if fell else 37.0)):
        env = {"duration_s": 60.0, "fell_over": fell and p3 is None,
               "failure": "tilt 72 deg at 39 s" if fell and p3 is None else "",
               "incidence_open_max_rad": 0.1, "leg_force_max_N": 1.2e4,
               "leg_length_max_m": 2.3, "leg_length_min_m": 2.2, "stroke_max_m": 0.05,
               "tilt_max_rad": None if fell and p3 is None else 0.12, "stalled_fraction": 0.0,
               "energy_residual_relative": 1e-9}
        bins.append({"wind_speed_m_s": v, "design_power_W": p, "electrical_power_W": p3,
                     "design_amplitude_deg": 5.0, "settled": p3 is not None, "envelope": env})
    rec = {"run": "NTM 9 m/s seed 1 at 30°", "duration_s": 600.0, "fell_over": False,
           "failure": "", "incidence_open_max_rad": 0.15, "leg_force_max_N": 1.5e4,
           "leg_length_max_m": 2.31, "leg_length_min_m": 2.16, "stroke_max_m": 0.08,
           "tilt_max_rad": 0.15, "stalled_fraction": 0.0, "energy_residual_relative": 1e-6}
    return {"source": "design", "holds": holds, "reasons": [] if holds else ["falls over"],
            "rate_limited": True, "aep_design_kWh": 100.0, "aep_3d_kWh": 95.0, "notes": [],
            "bins": bins, "records": [rec, dict(rec, run="EOG at 9 m/s")]}


def test_headline_leads_with_the_verified_aep_and_the_status():
    """Issue 15, item 5: the headline AEP is the 3-D one, the design model's beside it, then the
    verification's status; the power curve of both models is the headline figure."""
    from sailopt.reports.verification_plots import verification_figures

    res = _design(verification=_verification(), study={"name": "t", "limits": {
        "tilt_deg": 10.0, "leg_force_rating_N": 2e5, "spring_stroke_m": 0.3,
        "leg_length_min_m": 0.5, "leg_length_max_m": 3.0}})
    figs = verification_figures(res)
    assert {"fig_verification_power.png", "fig_verification_envelopes.png"} <= set(figs)
    text = report_markdown(res, figs)
    assert text.splitlines()[0] == "**FEASIBLE — holds in the consistent 3-D model**"
    head = text[text.index("## Headline"):text.index("## Design")]
    rows = [r for r in head.splitlines() if r.startswith("| ") and "quantity" not in r]
    assert rows[0].startswith("| AEP, verified in 3-D | 95 kWh | design model 100 kWh (-5.0 %)")
    assert rows[1].startswith("| AEP, design model | 100 kWh")
    assert rows[2].startswith("| 3-D verification | holds | 3 steady bins, 1 NTM and 1 EOG runs, "
                              "no fall-over, worst bin -7.5 % at 9 m/s")
    # the headline figure is the two power curves; the envelopes are among the figures
    assert head.index("fig_verification_power.png")
    assert "![3-D verification envelopes" in text
    # the runs as a folded table, NTM and EOG included
    assert "3-D verification runs (steady per bin, then NTM and EOG) (5 rows)" in text
    assert "| NTM 9 m/s seed 1 at 30° | 9 |" in text


def test_fall_over_is_shown_in_status_table_and_figure():
    from sailopt.reports.verification_plots import (
        fallen_runs,
        verification_envelopes_png,
        verification_rows,
    )

    res = _design(verification=_verification(holds=False, fell=True))
    level, line = status_line(res)
    assert level == "failed" and "3-D verification does not hold: falls over" in line
    assert fallen_runs(res["verification"]) == ["steady 9 m/s (tilt 72 deg at 39 s)"]
    rows = verification_rows(res)
    assert rows[2][0] == "steady" and rows[2][3] == "–" and rows[2][-1].startswith("YES")
    assert verification_envelopes_png(res)[:8] == b"\x89PNG\r\n\x1a\n"
    assert "does NOT hold" in report_markdown(res, {})


def test_unverified_pareto_names_the_missing_verification():
    res = {"kind": "pareto", "status": "feasible", "study": {"name": "p", "verification": "none"},
           "kpis": {"chosen_aep_kWh": 48.0, "chosen_cost": 4400.0, "n_points": 1},
           "front": [], "design": {}}
    text = report_markdown(res, {})
    assert "| chosen design's AEP, verified in 3-D | not verified in 3-D yet | the study sets " \
        "verification: none |" in text
    assert "| 3-D verification | not run |" in text
