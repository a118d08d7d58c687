"""``sailopt report DIR --out FOLDER`` renders a result's report elsewhere (the result folder is
only read), and a design's report shows its 3-D verification as figures (issue 15, item 2)."""

import hashlib
from pathlib import Path

from sailopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
DESIGN = ROOT / "results" / "seed_1kw_design"


def _digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())
            if p.is_file()}


def test_report_out_writes_elsewhere_and_leaves_the_result_alone(tmp_path, capsys):
    before = _digests(DESIGN)
    out = tmp_path / "design_report"
    assert main(["report", str(DESIGN), "--out", str(out)]) == 0
    assert _digests(DESIGN) == before
    names = {p.name for p in out.iterdir()}
    assert {"report.md", "report.html", "fig_verification_power.png",
            "fig_verification_envelopes.png"} <= names
    assert "result.json" not in names
    md = (out / "report.md").read_text(encoding="utf-8")
    # the headline: the verified AEP first, the design model's beside it, then the status
    head = md[md.index("## Headline"):]
    assert head.index("| AEP, verified in 3-D |") < head.index("| AEP, design model |") \
        < head.index("| 3-D verification | holds |")
    assert "report written to" in capsys.readouterr().out


def test_report_out_refuses_another_result_folder(tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    (other / "result.json").write_text("{}", encoding="utf-8")
    assert main(["report", str(DESIGN), "--out", str(other)]) == 2
    assert (other / "result.json").read_text(encoding="utf-8") == "{}"
