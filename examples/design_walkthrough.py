"""Sizing → design → Pareto front → simulation of the chosen design, through sailopt's Python API.

Run from the repository root (the shipped studies are the templates)::

    python examples/design_walkthrough.py OUT_DIR [--quick]

writes ``walkthrough.png`` (the design's power per wind bin, the Pareto front with the chosen
design, the simulated tilt of the chosen design) into OUT_DIR and prints the key figures with
their units. ``--quick`` uses a coarse wind-bin grid, one start design and a short simulation
(what the test suite runs).
"""

from __future__ import annotations

import argparse
import copy
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display

import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

import sailopt  # noqa: E402

STUDIES = Path(__file__).resolve().parents[1] / "studies"


def template(name: str) -> dict:
    """A shipped study as a mapping, to be adapted."""
    return yaml.safe_load((STUDIES / f"{name}.yaml").read_text(encoding="utf-8"))


def coarse(study: dict, quick: bool) -> dict:
    """The study on a coarser grid when ``quick``: 2 m/s bins, one sail, one start."""
    out = copy.deepcopy(study)
    if quick:
        out["bins"] = {"first_m_s": 2.0, "last_m_s": 10.0, "width_m_s": 2.0}
        out["n_sails"] = [1]
        out["n_starts"] = 1
        out["n_wind_directions"] = 6
    return out


def simulate_study(design: sailopt.Design, quick: bool) -> dict:
    """A steady-wind simulation study of ``design`` (sail, mast, platform, springs, PTO)."""
    study = template("simulate_steady")
    study["name"] = "walkthrough_simulation"
    study["sail"] = {"outer_diameter_m": design.outer_diameter_m,
                     "inner_diameter_m": design.inner_diameter_m,
                     "section_height_m": design.section_height_m, "n_sails": design.n_sails}
    study["working_body"] = {"mast_length_m": design.mast_length_m}
    study["platform"] |= {"a_m": design.upper_side_m, "b_m": design.lower_side_m,
                          "height_m": design.platform_height_m, "leg_length_min_m": 0.5,
                          "leg_length_max_m": 3.0,
                          "leg_force_rating_N": design.leg_force_design_N}
    study["legs"] |= {"stiffness_N_m": design.stiffness_N_m,
                      "damping_N_s_m": design.damping_N_s_m}
    if quick:
        study["simulation"] |= {"duration_s": 4.0}
    return study


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", help="folder for walkthrough.png")
    parser.add_argument("--quick", action="store_true", help="coarse grids, short simulation")
    args = parser.parse_args(argv)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)

    # 1. sizing: the seeds' sail area for the rated power, the platform checked
    sizing = sailopt.run(template("seed_1kw_sizing"))
    print(f"sizing: {sizing.status}, largest leg force {sizing.kpis['max_leg_force_N']!r}")

    # 2. design: the NLP of the design study, solved in-process
    problem = sailopt.DesignProblem.from_study(coarse(template("seed_1kw_design"), args.quick))
    solution = problem.solve()
    design = solution.design
    print(f"design: {solution.status}, AEP {solution.kpis['aep_kWh']!r}, "
          f"D = {design.outer_diameter_m:.3g} m, k = {design.stiffness_N_m:.4g} N/m")

    # 3. Pareto front: the largest AEP for each cost budget
    front_study = coarse(template("pareto_aep_cost"), args.quick)
    if args.quick:
        front_study["pareto"] |= {"from_value": 2000.0, "to_value": 6000.0, "n_points": 3}
    pareto = sailopt.run(front_study)
    front = pareto.record["front"]
    chosen_point = front[pareto.record["design"]["chosen_point"]["value"]]
    chosen = pareto.record["design"]["chosen"]
    print(f"pareto: {pareto.kpis['n_pareto']!r} Pareto points, chosen AEP "
          f"{pareto.kpis['chosen_aep_kWh']!r}")

    # 4. simulate the chosen design (the Pareto study's choice) with the 12-state model
    chosen_design = sailopt.Design.from_values(chosen, n_sails=chosen_point["n_sails"])
    sim = sailopt.run(simulate_study(chosen_design, args.quick))
    print(f"simulation: {sim.status}, mean electrical power "
          f"{sim.kpis['mean_electrical_power_W']!r}")

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    speeds = [float(v) for v in problem.specs[0].bin_speeds_m_s]
    axes[0].bar(speeds, solution.kpis["power_per_bin_W"], width=0.8 * (speeds[1] - speeds[0]))
    axes[0].set(xlabel="wind speed at 10 m (m/s)", ylabel="cycle-mean power (W)",
                title="design: power per bin")
    good = [p for p in front if p["status"] == "optimal"]
    axes[1].plot([p["cost"] for p in good], [p["aep_J"] / 3.6e6 for p in good], "o-")
    axes[1].plot([pareto.kpis["chosen_cost"]], [pareto.kpis["chosen_aep_kWh"]], "r*", ms=14)
    axes[1].set(xlabel="cost proxy (cost units)", ylabel="AEP (kWh)", title="Pareto front")
    header, rows = sim.tables["timeseries"]
    t = [float(r[header.index("time_s")]) for r in rows]
    tilt = [math.degrees(float(r[header.index("tilt_rad")])) for r in rows]
    axes[2].plot(t, tilt)
    axes[2].set(xlabel="time (s)", ylabel="tilt (deg)", title="chosen design, steady wind")
    path = out / "walkthrough.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print(f"figure written to {path}")
    return 0 if all(math.isfinite(float(v)) for v in solution.kpis["power_per_bin_W"]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
