"""A small design study on the fitted aerodynamics for the tests of its scenario records and
the robust objectives (issue 19, items 4-5): the shipped seed_1kw_design with one sail count
(2 sails), one start, six wind directions and five 2 m/s bins (2-10 m/s), verified by the
steady 3-D runs only (``verification: steady``: ``none`` is never certified). Measured on a
loaded 2-core machine: run 16 s and check 14 s (nominal objective, all five scenarios); the
expected objective over the five scenarios: run 41 s, check 22 s."""

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def small_aero_study(folder: Path, name: str = "aero_small", **aerodynamics) -> Path:
    """The study file, written into ``folder``; ``aerodynamics`` adds to (or overrides) the
    shipped study's ``{model: fitted, stall_model: data}`` (``objective``, ``scenarios``)."""
    study = yaml.safe_load((ROOT / "studies" / "seed_1kw_design.yaml").read_text())
    # the shipped study changed: update this helper
    assert study["aerodynamics"] == {"model": "fitted", "stall_model": "data"}
    study |= {"name": name, "n_sails": [2], "n_starts": 1, "n_wind_directions": 6,
              "bins": {"first_m_s": 2.0, "last_m_s": 10.0, "width_m_s": 2.0},
              "verification": "steady",
              "aerodynamics": {**study["aerodynamics"], **aerodynamics}}
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    return path


def check_failures(result_dir: Path, capsys) -> tuple[int, list[str]]:
    """(exit code of ``sailopt check`` on ``result_dir``, its FAIL lines); no traceback."""
    from sailopt.cli import main

    capsys.readouterr()
    rc = main(["check", str(result_dir)])
    cap = capsys.readouterr()
    assert "Traceback" not in cap.out + cap.err
    return rc, [ln for ln in cap.out.splitlines() if "FAIL" in ln]


def optimum_central_difference(spec, site, limits, bounds, start, name: str,
                               rel_step: float) -> float:
    """(AEP*(c + h) − AEP*(c − h)) / 2h (J per the constant's unit): the design NLP of ``spec``
    with the fitted constant ``name`` moved by ±h = ``rel_step`` · |c|, each re-solved warm
    from ``start`` (a converged solution) and asserted to converge."""
    import dataclasses

    from sailopt.problems import design as dn

    k = spec.constants
    value = getattr(k.fitted_aero, name)
    h = rel_step * abs(value)
    aeps = []
    for sign in (1.0, -1.0):
        kc = dataclasses.replace(k, fitted_aero=dataclasses.replace(
            k.fitted_aero, **{name: value + sign * h}))
        nlp = dn.design_nlp(dataclasses.replace(spec, constants=kc))
        end = nlp.solve(site, limits, bounds, start.x, start.lam_x, start.lam_g, warm=True)
        assert end.ok, end.return_status
        aeps.append(end.outputs["aep_J"])
    return (aeps[0] - aeps[1]) / (2 * h)
