"""The HTML book: built by the command, opened in headless Chromium, figures present.

The book (the session fixture ``book`` of ``conftest.py``, shared with
``test_book_offline.py``) is built once per test run, from the notebooks' stored outputs
(strict nbval executes every notebook and compares those outputs in the same test run),
with one notebook executed in a fresh kernel (``--execute``), so both paths of ``book``
and the browser check run without executing the course a second time.
"""

import base64
import io
import os
import re
import shutil
import subprocess
import sys
from html import escape as html_escape
from pathlib import Path

import nbformat
import pytest
from conftest import BOOK_EXECUTED, error_of

from qcar_sym.course.book import NotebookFailed, build
from qcar_sym.course.toc import COURSE

EXECUTED = BOOK_EXECUTED  # small, with a figure
ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def dom(path: Path, tmp_path: Path) -> str:
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is required in CI (.ci/run installs it)")
        pytest.skip("chromium not installed (apt-get install chromium)")
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--virtual-time-budget=3000",
        "--dump-dom",
    ]
    res = subprocess.run([CHROMIUM, *flags, path.as_uri()], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    return res.stdout


def test_index_links_every_notebook_and_shows_the_table(book, tmp_path):
    html = dom(book / "index.html", tmp_path)
    for name, _ in COURSE:
        href = name.replace(".ipynb", ".html")
        assert f'href="{href}"' in html
        assert (book / href).exists()
    assert "Paper reproduction table" in html
    rows = re.findall(r'<tr class="(reproduced|paper-error|not-reproducible)"', html)
    assert len(rows) > 50 and {"reproduced", "paper-error"} <= set(rows)
    assert (book / "reproduction.json").exists() and (book / "reproduction.md").exists()
    # the index says which pages show stored outputs and which were executed now
    for name, _ in COURSE:
        item = re.search(rf"<li><a [^>]*>{re.escape(name)}</a>.*?</li>", html, re.S).group()
        assert ("(stored outputs)" in item) == (name != EXECUTED), item
    assert "executed in a fresh kernel when this book was built" in html


def test_stored_pages_show_every_stored_figure(book):
    # independent of the HTML exporter: the PNG outputs counted in the notebook files
    for name, _ in COURSE:
        nb = nbformat.read(ROOT / "notebooks" / name, as_version=4)
        pngs = [
            o["data"]["image/png"].replace("\n", "")
            for c in nb.cells
            if c.cell_type == "code"
            for o in c.outputs
            if "image/png" in o.get("data", {})
        ]
        page = (book / name.replace(".ipynb", ".html")).read_text()
        shown = [b.replace("\n", "") for b in re.findall(r'src="data:image/png;base64,([^"]+)"', page)]
        if name == EXECUTED:
            assert len(shown) == len(pngs), name  # executed now: the same figures, not the stored bytes
        else:
            assert shown == pngs, name


def test_a_notebook_page_shows_its_figures(book, tmp_path):
    from PIL import Image

    html = dom(book / "02-modes-and-poles.html", tmp_path)
    assert "Natural frequencies, mode shapes, poles three ways" in html
    images = re.findall(r'<img[^>]+src="data:image/png;base64,([^"]+)"', html)
    assert images, "the page has no figures"
    img = Image.open(io.BytesIO(base64.b64decode(images[0])))
    assert img.size[0] > 300 and img.size[1] > 100


def test_a_failing_notebook_fails_the_build_naming_it_and_the_cell(tmp_path):
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell("x = 1"), nbformat.v4.new_code_cell("raise ValueError('boom')")]
    )
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    folder = tmp_path / "nbs"
    folder.mkdir()
    nbformat.write(nb, folder / COURSE[0][0])
    # the default path (execute every notebook), through the real command: exit 1, one line
    res = subprocess.run(
        [sys.executable, "-m", "qcar_sym", "book", "--out", str(tmp_path / "o2"), "--notebooks", str(folder)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 1, res.stderr
    assert re.fullmatch(r"qcar_sym: error: 00-overview\.ipynb: cell 1 failed: .*boom.*\n", res.stderr), (
        res.stderr
    )


def _stored_notebook(folder: Path, cells) -> None:
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    folder.mkdir()
    nbformat.write(nb, folder / COURSE[0][0])


def test_a_stored_error_output_fails_the_stored_build_naming_it_and_the_cell(tmp_path, capsys):
    ok = nbformat.v4.new_code_cell("x = 1", execution_count=1)
    bad = nbformat.v4.new_code_cell("raise ValueError('boom')", execution_count=2)
    bad.outputs = [nbformat.v4.new_output("error", ename="ValueError", evalue="boom", traceback=[])]
    _stored_notebook(tmp_path / "nbs", [nbformat.v4.new_markdown_cell("# t"), ok, bad])
    with pytest.raises(NotebookFailed, match=r"00-overview\.ipynb: cell 2 failed: ValueError: boom"):
        build(tmp_path / "out", tmp_path / "nbs", log=lambda *_: None, use_stored=True)
    argv = ["book", "--stored", "--out", str(tmp_path / "o2"), "--notebooks", str(tmp_path / "nbs")]
    code, out, err = error_of(argv, capsys)
    assert code == 1 and out == "" and len(err.strip().splitlines()) == 1
    assert err.startswith("qcar_sym: error: 00-overview.ipynb: cell 2 failed: ValueError: boom")


def test_a_never_executed_cell_fails_the_stored_build(tmp_path):
    cells = [nbformat.v4.new_code_cell("x = 1", execution_count=1), nbformat.v4.new_code_cell("y = 2")]
    _stored_notebook(tmp_path / "nbs", cells)
    with pytest.raises(NotebookFailed, match=r"00-overview\.ipynb: cell 1 has no stored outputs"):
        build(tmp_path / "out", tmp_path / "nbs", log=lambda *_: None, use_stored=True)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--execute", EXECUTED], "--execute applies with --stored only"),
        (["--stored", "--execute", "99-nothing"], "--execute '99-nothing' is not a course notebook"),
    ],
)
def test_book_flags_one_line_exit_2(argv, message, tmp_path, capsys):
    code, out, err = error_of(["book", "--out", str(tmp_path / "o"), *argv], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


def test_execute_takes_the_stem_too():
    from qcar_sym.cli.book import _notebook_name

    assert _notebook_name("02-modes-and-poles") == _notebook_name(EXECUTED) == EXECUTED


def test_index_of_an_executed_book_says_so():
    from qcar_sym.course.book import _index

    pages = [(name, name.replace(".ipynb", ".html"), line) for name, line in COURSE]
    html = _index(pages, [])
    assert "Every page below was executed in a fresh kernel" in html and "(stored outputs)" not in html


def test_every_page_links_back_to_the_index(book):
    for i, (name, _) in enumerate(COURSE):
        page = (book / name.replace(".ipynb", ".html")).read_text()
        nav = re.search(r'<nav class="qcar-nav".*?</nav>', page, re.S)
        assert nav and 'href="index.html"' in nav.group(), name
        if i + 1 < len(COURSE):
            assert COURSE[i + 1][0].replace(".ipynb", ".html") in nav.group()


def test_evidence_links_to_the_section_it_names_in_one_format(book):
    import html as H
    import json

    index = (book / "index.html").read_text()
    links = re.findall(r'<td><a href="([^"#]+)#([^"]+)">([^<]+)</a></td></tr>', index)
    named = [
        r
        for r in json.loads((book / "reproduction.json").read_text())  # the rows the book shows
        if re.search(r"\d\d-[a-z0-9-]+\.ipynb\s+(sec\.|section)", r["evidence"])
    ]
    assert named and len(links) == len(named)
    for href, anchor, label in links:
        stem = href.removesuffix(".html")
        assert re.fullmatch(rf"{stem}, sec\. \d+(-\d+)?", H.unescape(label)), label
        page = (book / href).read_text()
        assert f'id="{H.unescape(anchor)}"' in page, (href, anchor)  # the href escapes quotes
        number = H.unescape(label).split("sec. ")[1].split("-")[0]
        assert re.match(rf"(Section-)?{number}[.:]", H.unescape(anchor)), (label, anchor)


def test_evidence_link_formats():
    from qcar_sym.course.book import evidence_link, section_anchors

    anchors = {"07-design-optimisation": section_anchors('<h2 id="5.-Tab.-3-beside-ours">5. Tab. 3</h2>')}
    a = evidence_link("notebooks/07-design-optimisation.ipynb section 5", anchors)
    b = evidence_link("07-design-optimisation.ipynb sec. 5", anchors)
    assert (
        a
        == b
        == '<a href="07-design-optimisation.html#5.-Tab.-3-beside-ours">07-design-optimisation, sec. 5</a>'
    )
    assert evidence_link("02-modes-and-poles.ipynb sec. 1-2", {}) == (
        '<a href="02-modes-and-poles.html">02-modes-and-poles, sec. 1-2</a>'
    )
    assert evidence_link("the paper, sec. 3 <b>", {}) == "the paper, sec. 3 &lt;b&gt;"


def test_a_widget_shows_a_note_not_an_empty_box(book):
    """Notebook 04 stores a live slider widget; the static page says how to use it instead of
    embedding widget views that no widget manager renders offline (an empty box)."""
    from qcar_sym.course.book import WIDGET_NOTE

    nb = nbformat.read(ROOT / "notebooks" / "04-frequency-response.ipynb", as_version=4)
    widget_cells = [
        c
        for c in nb.cells
        if any("application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in c.get("outputs", []))
    ]
    page = (book / "04-frequency-response.html").read_text()
    assert widget_cells and page.count(html_escape(WIDGET_NOTE)) == len(widget_cells)
    assert "widget-view+json" not in page and "widget-state+json" not in page


def test_every_figure_has_alternative_text_naming_its_section(book):
    for name, _ in COURSE:
        page = (book / name.replace(".ipynb", ".html")).read_text()
        alts = re.findall(r'<img[^>]*\balt="([^"]*)"', page)
        assert len(alts) == len(re.findall(r"<img\b", page)), name
        assert all(a.startswith("Figure in section ") and len(a) > 20 for a in alts), (name, alts[:3])
