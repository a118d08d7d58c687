"""Every shipped report in a real browser (issue 17, item 6): headless Chromium at 1400 px width
loads each report.html, as shipped and as the current code renders it from the shipped result
(``sailopt report DIR --out``); every figure decodes, and the status and the headline key figures
end within the first 1,000 px. Skipped, with the reason, where no Chromium is installed. The
browser is found by the names of BROWSERS on PATH; ``.ci/run`` installs it from the
distribution's packages under the same names (Debian: chromium-headless-shell, else chromium)."""

import html
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from sailopt.reports.document import regenerate_report

ROOT = Path(__file__).resolve().parents[2]
REPORTS = sorted(p.parent for p in (ROOT / "results").glob("*/report.html"))
BROWSERS = ("chromium-headless-shell", "chromium", "chromium-browser", "google-chrome",
            "headless_shell")
"""Looked up on PATH in this order; .ci/run checks and installs the same names."""
SKIP_REASON = ("no headless Chromium on PATH (looked for " + ", ".join(BROWSERS) + "; .ci/run "
               "installs chromium-headless-shell with apt-get where it runs as root or with "
               "password-less sudo)")
FIRST_SCREEN_PX = 1000
WIDTH_PX = 1400

PROBE = """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const bottom = el => el ? el.getBoundingClientRect().bottom + window.scrollY : -1;
  const head = document.getElementById('headline');
  document.body.setAttribute('data-probe', JSON.stringify({
    images: imgs.length,
    broken: imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length,
    status_bottom: bottom(document.getElementById('status')),
    kpis_bottom: bottom(head && head.querySelector('table.kpis')),
    width: window.innerWidth}));
});
</script>"""


def _browser() -> str | None:
    return next((shutil.which(b) for b in BROWSERS if shutil.which(b)), None)


def _probe(browser: str, page: Path) -> dict:
    run = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
         f"--window-size={WIDTH_PX},{FIRST_SCREEN_PX}", "--virtual-time-budget=10000",
         "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120, check=False)
    found = re.search(r'data-probe="([^"]*)"', run.stdout)
    assert found, f"the page did not finish loading in {browser}: {run.stderr[-500:]}"
    return json.loads(html.unescape(found.group(1)))


def _check_page(browser: str, report_dir: Path, tmp_path: Path) -> None:
    page = tmp_path / "probe.html"
    text = (report_dir / "report.html").read_text(encoding="utf-8")
    page.write_text(text.replace("</body>", PROBE + "</body>"), encoding="utf-8")
    probe = _probe(browser, page)
    assert probe["width"] == WIDTH_PX
    assert probe["images"] == len(list(report_dir.glob("fig_*.png")))
    assert probe["broken"] == 0, "a figure did not load"
    assert 0 < probe["status_bottom"] <= 120, "the status is not the first line"
    assert 0 < probe["kpis_bottom"] <= FIRST_SCREEN_PX, \
        f"headline key figures end at {probe['kpis_bottom']:.0f} px"


@pytest.mark.parametrize("result_dir", REPORTS, ids=lambda p: p.name)
def test_report_loads_and_leads_with_the_answer(result_dir, tmp_path):
    browser = _browser()
    if browser is None:
        pytest.skip(SKIP_REASON)
    _check_page(browser, result_dir, tmp_path)


@pytest.mark.parametrize("result_dir", REPORTS, ids=lambda p: p.name)
def test_report_rendered_now_loads_and_leads_with_the_answer(result_dir, tmp_path):
    """The report the current code makes of the shipped result (the shipped one may predate it),
    written beside the result, never into it."""
    browser = _browser()
    if browser is None:
        pytest.skip(SKIP_REASON)
    out = tmp_path / "report"
    regenerate_report(result_dir, out)
    if result_dir.name in ("seed_1kw_design", "pareto_aep_cost"):
        # the 3-D verification is shown as figures (issue 15, item 2)
        assert {"fig_verification_power.png", "fig_verification_envelopes.png"} <= \
            {p.name for p in out.glob("fig_*.png")}
    _check_page(browser, out, tmp_path)


def test_ci_installs_a_browser_this_test_finds():
    """.ci/run checks the same names on PATH before it installs a headless Chromium, and
    installs only packages whose binary is one of them (Debian: chromium-headless-shell ships
    chromium-headless-shell, chromium ships chromium); it never fails CI."""
    text = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    found = re.search(r'^browsers="([^"]*)"', text, re.M)
    assert found and tuple(found.group(1).split()) == BROWSERS
    packages = re.search(r"for b in ([\w -]+); do\n\s+\$apt install", text)
    assert packages and set(packages.group(1).split()) <= set(BROWSERS)
    assert "install_browser || true" in text
