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
from xdio_bench.leaderboard.figures import probability_of_improvement
from xdio_bench.leaderboard.site import write_site

ROOT = Path(__file__).resolve().parents[1]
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
    from xdio_bench.leaderboard.figures import comparable

    drawn = [suffix for protocol, suffix in (("anonymous", ""), ("named", "-named")) if comparable(board, protocol)[1]]
    assert drawn
    for suffix in drawn:
        for name in ("profile", "improvement"):
            assert (out / "figures" / f"{name}{suffix}.svg").stat().st_size > 1000, name + suffix
    rows = list(csv.DictReader((out / "leaderboard.csv").open()))
    assert rows == [
        {k: str(v) if v is not None else "" for k, v in r.items()}
        for r in json.loads((out / "leaderboard.json").read_text())
    ]
    xdio = {r["task"]: r for r in rows if r["entry"] == "xdio-named"}
    # M-A2A fails the headroom rule: the task's reason comes before the entry's own (8 seeds)
    assert xdio["xDIO/M-A2A-v0"]["ranked"] == "False"
    assert xdio["xDIO/M-A2A-v0"]["not_ranked_because"] == "the task does not test correspondence (headroom < 0.3)"
    assert (out / "media" / "xdio-named" / "render.png").exists() and not (
        out / "media" / "xdio-named" / "notes.txt"
    ).exists()
    html = index.read_text()
    assert "http://" not in html.replace('href="http', "") and '<script src="board.js">' in html
    # an entry's page shows its runs on the dials' own levels too, after the board's tasks, unranked
    page = (out / "entries" / "xdio.html").read_text()
    assert page.index("<td>M-A2C-v1</td>") < page.index("<td>M-R2R-N4-v0</td>") < page.index("<h3>M-R2R-N4-v0</h3>")
    assert "no: a dial level" in page and page.count("no: a dial level") == len(
        [t for t in board.entries["xdio"].summary if "-N" in t or "-L" in t]
    )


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
        "#board tbody tr:not([hidden])", f"rows => rows.map(r => r.cells[{index}].getAttribute('data-value'))"
    )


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
            col = [h.split()[0] for h in headers].index("M-R2R-v0")  # a † column's header names its tracks
            page.click(f"#board thead th:nth-child({col + 1})")
            values = _column(page, col)
            numbers = [float(v) for v in values if v]
            assert numbers == sorted(numbers, reverse=True) and len(numbers) >= 5
            assert all(not v for v in values[len(numbers) :]), "empty cells sort last"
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


# --- the outputs are inert, ties share a rank, one mark per reason -------------------------------

HYPERLINK = '=HYPERLINK("http://evil.example/?x="&A1,"click me")'
CALC = "+cmd|' /c calc'!A0"
SCRIPT = '<script>alert("{}")</script>'
# What the edited board needs: the ceiling and the anonymous learning-free maps (for the verdicts),
# the entries that tie on VC-R2W, and xdio-named (8 seeds on M-A2A, a † column of the named track).
EDITED = ("ground-truth", "random", "identity", "moment-matching", "cca", "if", "xdio", "xdio-named", "xdio-no-mi")


def _runs_without(results: dict, task: str, seed: int) -> None:
    results["runs"] = [r for r in results["runs"] if (r["task"], r["seed"]) != (task, seed)]


def _fail(results: dict, task: str, seed: int, error: str) -> None:
    (run,) = [r for r in results["runs"] if (r["task"], r["seed"]) == (task, seed)]
    run.update(status="failed", error=error)


@pytest.fixture(scope="module")
def edited(tmp_path_factory):
    """A board of shipped entries copied and edited by hand: cca's V-R2R lacks seed 9 (‡), its
    V-R2W has a failed run (¶), its D-R2R both; its card and the failure's error carry markup; an
    invalid entry's method spec is a script; then, in memory, methods named like spreadsheet
    formulas and a setting carrying markup. Rendered once: the Markdown, the site."""
    import matplotlib

    matplotlib.use("Agg")
    import yaml

    from xdio_bench.leaderboard import render_markdown

    root = tmp_path_factory.mktemp("edited")
    for folder in ("results", "cards"):
        (root / folder).mkdir()
    for name in EDITED:
        shutil.copy(ROOT / "leaderboard" / "results" / f"{name}.json", root / "results")
        shutil.copy(ROOT / "leaderboard" / "cards" / f"{name}.yaml", root / "cards")
    cca = json.loads((root / "results" / "cca.json").read_text())
    _runs_without(cca, "xDIO/V-R2R-v0", 9)
    _fail(cca, "xDIO/V-R2W-v0", 3, "<img src=x onerror=alert(1)>")
    _runs_without(cca, "xDIO/D-R2R-v0", 9)
    _fail(cca, "xDIO/D-R2R-v0", 3, "diverged")
    del cca["summary"]  # the board recomputes it
    (root / "results" / "cca.json").write_text(json.dumps(cca))
    card = yaml.safe_load((root / "cards" / "cca.yaml").read_text())
    (root / "cards" / "cca.yaml").write_text(json.dumps({**card, "description": SCRIPT.format("card")}))
    evil = json.loads((root / "results" / "random.json").read_text())
    evil["method_spec"] = SCRIPT.format("spec") + ":X"
    (root / "results" / "evil.json").write_text(json.dumps(evil))
    board = collect(root)
    assert set(board.entries) == set(EDITED) and set(board.invalid) == {"evil"}, board.invalid
    # a method's name is whatever its code says: as if these methods were named so
    for name, method in (("xdio", HYPERLINK), ("if", CALC), ("cca", SCRIPT.format("method"))):
        entry = board.entries[name]
        entry.results["method"] = method
        entry.card = entry.card.model_copy(update={"method": method})
    board.entries["xdio-no-mi"].settings["overrides"] = {"lr": SCRIPT.format("setting")}
    markdown = render_markdown(board)
    index = write_site(board, root / "site")
    return board, markdown, index


def test_the_csv_download_is_inert_and_the_json_raw(edited):
    board, _, index = edited
    from xdio_bench.leaderboard.site import FORMULA_STARTS

    rows = list(csv.DictReader((index.parent / "leaderboard.csv").open(newline="")))
    method = {r["entry"]: r["method"] for r in rows}
    assert method["xdio"] == "'" + HYPERLINK and method["if"] == "'" + CALC
    for row in rows:
        for _key, cell in row.items():
            if cell.startswith(FORMULA_STARTS):  # only numbers may start so
                float(cell)
    negative = [r for r in rows if r["entry"] == "cca" and r["task"] == "xDIO/VC-R2W-v0"][0]["iqm"]
    assert float(negative) < 0 and negative.startswith("-")  # a negative number stays a number
    raw = {r["entry"]: r["method"] for r in json.loads((index.parent / "leaderboard.json").read_text())}
    assert raw["xdio"] == HYPERLINK and raw["if"] == CALC


@pytest.mark.parametrize(
    "text,cell",
    [
        ("=1+1", "'=1+1"),
        ("+1", "'+1"),
        ("-1+2", "'-1+2"),
        ("@SUM(A1)", "'@SUM(A1)"),
        ("\t=1", "'\t=1"),
        ("\r=1", "'\r=1"),
        ("cca", "cca"),
        ("a=1", "a=1"),
        (-0.5, -0.5),
        (0, 0),
        (True, True),
        (None, None),
    ],
)
def test_inert_escapes_formula_text_only(text, cell):
    from xdio_bench.leaderboard.site import inert

    assert inert(text) == cell


def test_text_from_cards_and_results_is_escaped_in_html(edited):
    board, _, index = edited
    out = index.parent
    pages = {p.name: p.read_text() for p in [index, *(out / "entries").glob("*.html")]}
    for name, html in pages.items():
        assert "<script>alert" not in html and "<img src=x" not in html, name
    escaped = SCRIPT.format("{}").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&#34;")
    assert escaped.format("setting") in pages["index.html"]  # the other settings' row
    assert escaped.format("spec") in pages["index.html"]  # the invalid entry's reason
    assert escaped.format("card") in pages["cca.html"] and escaped.format("method") in pages["cca.html"]
    assert "&lt;img src=x onerror=alert(1)&gt;" in pages["cca.html"]  # the failed run's error


def test_tied_cells_share_a_rank(edited):
    """The shipped if and xdio plateau at the same VC-R2W score: both rank 1, the next is 3."""
    board, _, _ = edited
    from xdio_bench.leaderboard.site import ranks_of

    vc = "xDIO/VC-R2W-v0"
    assert board.entries["if"].summary[vc]["iqm"] == board.entries["xdio"].summary[vc]["iqm"]
    ranks = ranks_of(board)
    ranks = {n: ranks[(n, vc)] for n in ("if", "xdio", "random", "cca")}
    assert ranks == {"if": 1, "xdio": 1, "random": 3, "cca": 4}


def test_ties_are_on_the_exact_iqm_in_standard_competition_ranking():
    from xdio_bench.leaderboard import Board, Entry
    from xdio_bench.leaderboard.site import ranks_of

    task = "xDIO/M-R2R-v0"

    def entry(name: str, iqm: float) -> Entry:
        settings = {
            "num_demos": None,
            "num_proxy": None,
            "alpha_iterations": 0,
            "overrides": {},
            "protocol": "anonymous",
        }
        summary = {task: {"mean": iqm, "iqm": iqm, "n_failed": 0}}
        return Entry(
            name,
            {"method": name, "config": {"settings": settings}, "runs": []},
            None,
            False,
            summary,
            {task: {s: [iqm] for s in range(10)}},
        )

    iqms = {"a": 0.9, "b": 0.5, "c": 0.5, "d": 0.5 + 1e-9, "e": 0.1}  # d prints as 0.50 but is more
    ranks = ranks_of(Board({n: entry(n, v) for n, v in iqms.items()}))
    assert {n: ranks[(n, task)] for n in iqms} == {"a": 1, "d": 2, "b": 3, "c": 3, "e": 5}


def _md_table(markdown: str, section: str) -> dict[str, dict[str, str]]:
    """The first table under ``section`` of the Markdown board: entry -> column title -> cell."""
    lines = markdown.split(section, 1)[1].split("\n| entry |", 1)[1].split("\n\n", 1)[0].split("\n")
    table = ["| entry |" + lines[0]] + [line for line in lines[2:] if line.startswith("|")]
    cells = [[c.strip() for c in line.strip().strip("|").split("|")] for line in table]
    return {row[0]: dict(zip(cells[0], row)) for row in cells[1:]}


def test_one_mark_per_reason_with_its_legend_in_the_markdown(edited):
    _, markdown, _ = edited
    cell = _md_table(markdown, "## Anonymous track")["cca"]
    assert cell["V-R2R-v0"].endswith("n=9), 100% of the way, 0.1 cm ‡")  # too few seeds
    assert cell["V-R2W-v0"].endswith(" ¶") and "‡" not in cell["V-R2W-v0"]  # a failed run, 0..9 all run
    assert cell["D-R2R-v0"].endswith(" ‡ ¶")  # both
    assert not cell["VC-R2W-v0"].endswith(("‡", "¶"))
    cell = _md_table(markdown, "## Named track")["xdio-named"]
    assert "(1%, n=8)" in cell["M-A2A-v0 †"] and not cell["M-A2A-v0 †"].endswith(("‡", "¶"))  # † covers it
    legend = markdown.split("## Anonymous track")[0]
    for mark, start in (
        ("†", "* † on a task's column"),
        ("‡", "* ‡ on a cell: not ranked, its seeds"),
        ("¶", "* ¶ on a cell: not ranked, a run of it failed"),
    ):
        assert legend.count(mark) == 1 and start in legend, mark
    assert markdown.count("* ‡ ") == markdown.count("* ¶ ") == 1


def test_the_shipped_board_marks_no_cell_of_a_dagger_column():
    """The reviewer's probe: the 8-seed M-A2A cells sat under † and carried ‡ as well."""
    markdown = (ROOT / "leaderboard" / "README.md").read_text()  # current: test_cli checks it
    for section in ("## Anonymous track", "## Named track"):
        table = _md_table(markdown, section)
        assert table and any(title.endswith("†") for title in next(iter(table.values())))
        for name, row in table.items():
            for title, cell in row.items():
                if title.endswith("†"):
                    assert not cell.endswith(("‡", "¶")), (section, title, name)
    assert "‡" not in markdown  # every shipped cell with too few seeds is under †


def test_one_mark_per_reason_with_its_legend_on_the_web(edited):
    _, _, index = edited
    html = index.read_text().split("<h2>Dials</h2>")[0]  # the entries' table (the dials' rows link them too)
    (row,) = [r for r in html.split("<tr ") if 'href="entries/cca.html"' in r]
    marks = [
        c.split('<span class="marks">')[1].split("</span>")[0] for c in row.split("<td")[1:] if 'class="marks"' in c
    ]
    assert sorted(marks) == ["¶", "‡", "‡ ¶"]
    (row,) = [r for r in html.split("<tr ") if 'href="entries/xdio-named.html"' in r]
    assert 'class="marks"' not in row  # its unranked M-A2A cell is under † (named)
    assert 'M-A2A-v0 <span class="untested">†&nbsp;anonymous, named</span>' in html
    legend = html.split('<ul id="legend">')[1].split("</ul>")[0]
    assert [li[0] for li in legend.split("<li>")[1:]] == ["†", "‡", "¶"]
    assert html.count("‡") == 1 + 2 and html.count("¶") == 1 + 2  # the legend, then cca's cells


def test_the_web_board_s_dagger_notes_follow_the_table_s_columns(site):
    """The notes under the table name its † columns in the table's order, not alphabetically."""
    from xdio_bench.leaderboard import task_ids

    board, index = site
    html = index.read_text()
    for protocol in ("anonymous", "named"):
        noted = [
            line.split("&dagger; ", 1)[1].split(":", 1)[0]
            for line in html.splitlines()
            if line.startswith('<p class="note">&dagger;') and f"in the {protocol} track" in line
        ]
        assert len(noted) >= 2, protocol
        columns = [t.split("/", 1)[1] for t in task_ids()]
        assert noted == sorted(noted, key=columns.index), (protocol, noted)
