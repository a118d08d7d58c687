"""A small Pareto study for the tests of points, resume, locks and tampering: the shipped
pareto_aep_cost study with a few points, one cold start, six wind directions and 1 m/s bins
(about 15 s on a loaded 2-core machine, against 55-95 s for the shipped one), without the 3-D
run (``verification: none``) where the 3-D model is not what a test is about."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def small_pareto_study(folder: Path, n_points: int = 4, verification: str = "none",
                       name: str = "pareto_small.yaml") -> Path:
    """The study file, written into ``folder``."""
    text = (ROOT / "studies" / "pareto_aep_cost.yaml").read_text()
    for old, new in (("n_points: 16", f"n_points: {n_points}"),
                     ("\nn_starts: 4 ", "\nn_starts: 1 "),
                     ("\nn_wind_directions: 12", "\nn_wind_directions: 6"),
                     ("width_m_s: 0.5}", "width_m_s: 1.0}")):
        assert old in text, old  # the shipped study changed: update this helper
        text = text.replace(old, new)
    path = folder / name
    path.write_text(text + f"\nverification: {verification}\n")
    return path
