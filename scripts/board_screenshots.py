"""The screenshots of the web board, retaken from the shipped entries: the board sorted by its
first column that tests correspondence (VC-R2R, docs/figures/leaderboard-main.png), the morphology and
the reach's viewpoint dials in the ranked track (leaderboard-dials.png, leaderboard-dial-reach.png;
docs/dials.md), then xDIO's entry page
(leaderboard-entry.png). Needs the test extras (playwright) and
Debian's chromium (scripts/setup.sh); about 20 s: `python scripts/board_screenshots.py`."""

import shutil
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

from xdio_bench.leaderboard import collect
from xdio_bench.leaderboard.site import write_site

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
# the dials shot, and their files: the morphology dial, and the reach's (where breaking points differ)
DIALS = {"morphology": "leaderboard-dials.png", "viewpoint-reach": "leaderboard-dial-reach.png"}
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--disable-sync",
]

with tempfile.TemporaryDirectory() as tmp:
    index = write_site(collect(ROOT / "leaderboard"), Path(tmp) / "site")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1500, "height": 950})
            page.goto(index.as_uri())
            headers = page.eval_on_selector_all("#board thead th", "ths => ths.map(t => t.textContent.trim())")
            column = next(i for i, h in enumerate(headers) if h.startswith("VC-R2R"))
            page.click(f"#board thead th:nth-child({column + 1})")
            page.screenshot(path=str(FIGURES / "leaderboard-main.png"))
            for name, file in DIALS.items():
                dial = page.locator("h3", has_text=f"{name} (anonymous track)").first
                top = dial.bounding_box()["y"] + page.evaluate("window.scrollY") - 10
                page.evaluate("y => window.scrollTo(0, y)", top)
                page.screenshot(path=str(FIGURES / file))
            page.evaluate("window.scrollTo(0, 0)")
            page.click("a[href='entries/xdio.html']")
            page.wait_for_load_state()
            page.screenshot(path=str(FIGURES / "leaderboard-entry.png"))
        finally:
            browser.close()
print(
    "wrote " + ", ".join(str(FIGURES / f) for f in ("leaderboard-main.png", *DIALS.values(), "leaderboard-entry.png"))
)
