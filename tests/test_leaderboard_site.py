"""The static web board: files, figures and downloads, and (in Debian's chromium, driven by
playwright) sorting by a header click, the filters, and an entry page with its renders."""

from __future__ import annotations

import csv
import json
import os
import shutil
from pathlib import Path

import pytest

from xdio_bench.leaderboard import collect
from xdio_bench.leaderboard.site import probability_of_improvement, write_site

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--no-first-run", "--disable-sync"]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tmp = tmp_path_factory.mktemp("site")
    media = tmp / "media"
    (media / "xdio-named").mkdir(parents=True)
    plt.imsave(media / "xdio-named" / "render.png", [[0.0, 1.0], [1.0, 0.0]])
    (media / "xdio-named" / "notes.txt").write_text("not a render")
    board = collect(ROOT / "leaderboard")
    index = write_site(board, tmp / "site", media)
    return board, index


def test_the_site_has_every_page_figure_and_download(site):
    board, index = site
    out = index.parent
    assert index.exists() and (out / "board.js").exists() and (out / "board.css").exists()
    assert {p.stem for p in (out / "entries").glob("*.html")} == set(board.entries)
    for name in ("score-vs-K", "score-vs-M", "task-M-R2R-v0"):
        assert (out / "figures" / f"{name}.svg").stat().st_size > 1000, name
    # each track's aggregate figures, where the track has entries on its comparable tasks
    from xdio_bench.leaderboard.site import comparable

    drawn = [suffix for protocol, suffix in (("anonymous", ""), ("named", "-named")) if comparable(board, protocol)[1]]
    assert drawn
    for suffix in drawn:
        for name in ("profile", "improvement"):
            assert (out / "figures" / f"{name}{suffix}.svg").stat().st_size > 1000, name + suffix
    rows = list(csv.DictReader((out / "leaderboard.csv").open()))
    assert rows == [{k: str(v) if v is not None else "" for k, v in r.items()} for r in json.loads((out / "leaderboard.json").read_text())]
    xdio = {r["task"]: r for r in rows if r["entry"] == "xdio-named"}
    # M-A2A fails the headroom rule: the task's reason comes before the entry's own (8 seeds)
    assert xdio["xDIO/M-A2A-v0"]["ranked"] == "False"
    assert xdio["xDIO/M-A2A-v0"]["not_ranked_because"] == "the task does not test correspondence (headroom < 0.3)"
    assert (out / "media" / "xdio-named" / "render.png").exists() and not (out / "media" / "xdio-named" / "notes.txt").exists()
    html = index.read_text()
    assert "http://" not in html.replace('href="http', "") and "<script src=\"board.js\">" in html


def test_probability_of_improvement():
    assert probability_of_improvement([1, 2], [0, 0]) == 1.0
    assert probability_of_improvement([1], [1]) == 0.5
    assert probability_of_improvement([0, 2], [1, 1]) == 0.5


def _browser():
    playwright = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (test extras)")
    if not os.path.exists(CHROMIUM):
        pytest.skip("Debian's chromium is not installed (scripts/setup.sh installs it as root)")
    return playwright


def _column(page, index: int) -> list[str]:
    return page.eval_on_selector_all(
        "#board tbody tr:not([hidden])", f"rows => rows.map(r => r.cells[{index}].getAttribute('data-value'))")


def test_the_board_in_a_headless_browser(site, tmp_path):
    board, index = site
    playwright = _browser()
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            errors = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(index.as_uri())
            headers = page.eval_on_selector_all("#board thead th", "ths => ths.map(t => t.textContent.trim())")
            col = headers.index("M-R2R-v0")
            page.click(f"#board thead th:nth-child({col + 1})")
            values = _column(page, col)
            numbers = [float(v) for v in values if v]
            assert numbers == sorted(numbers, reverse=True) and len(numbers) >= 5
            assert all(not v for v in values[len(numbers):]), "empty cells sort last"
            page.click(f"#board thead th:nth-child({col + 1})")
            numbers = [float(v) for v in _column(page, col) if v]
            assert numbers == sorted(numbers)
            page.click("#board thead th:nth-child(1)")
            names = _column(page, 0)
            assert names == sorted(names)
            # filters: oracles off, other settings on
            assert "self-demo-k200" in names and "xdio-k5-named" not in names
            page.uncheck("input[value=oracle]")
            page.check("input[value=other]")
            names = _column(page, 0)
            assert "self-demo-k200" not in names and "xdio-k5-named" in names
            page.screenshot(path=str(tmp_path / "main.png"))
            page.check("input[value=oracle]")
            page.click("a[href='entries/xdio-named.html']")
            page.wait_for_load_state()
            assert page.inner_text("#entry-name") == "xdio-named"
            assert page.locator("img[src='../media/xdio-named/render.png']").count() == 1
            assert "no: the task does not test correspondence (headroom < 0.3)" in page.inner_text("table.summary")
            page.screenshot(path=str(tmp_path / "entry.png"))
            assert not errors, errors
        finally:
            browser.close()
    assert (tmp_path / "main.png").stat().st_size > 10_000 and (tmp_path / "entry.png").stat().st_size > 10_000
