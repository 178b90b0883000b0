"""The book works offline: no network script or stylesheet, mathematics as MathML laid out by
Chromium with the network blocked, no console error, no mid-word wrapping of output text.

A probe script (added to a copy of the page, not to the book) measures in the browser
that every ``<math>`` has a size and that each fraction's numerator sits above its
denominator, which only a MathML layout engine does.
"""

import json
import re
import subprocess

import nbformat
from test_book import CHROMIUM, ROOT, dom

from qcar_sym.course.book import _page

PROBE = """<script>window.addEventListener("load", () => {
  const maths = [...document.querySelectorAll("math")];
  const fracs = [...document.querySelectorAll("mfrac")];
  const above = fracs.filter((f) => f.children.length === 2 &&
    f.children[0].getBoundingClientRect().bottom <= f.children[1].getBoundingClientRect().top + 1);
  const pres = [...document.querySelectorAll("pre")].map((p) => getComputedStyle(p).wordBreak);
  const links = [...document.querySelectorAll("a.anchor-link")];
  const found = links.filter((a) => document.getElementById(decodeURIComponent(a.getAttribute("href").slice(1))));
  const heads = [...document.querySelectorAll("h1 math, h2 math, h3 math")];
  document.body.setAttribute("data-probe", JSON.stringify({
    math: maths.length, sized: maths.filter((m) => m.getBoundingClientRect().width > 0).length,
    fracs: fracs.length, above: above.length, breakAll: pres.filter((w) => w === "break-all").length,
    links: links.length, found: found.length,
    headingMath: heads.filter((m) => m.getBoundingClientRect().width > 0).length}));
});</script>"""
OFFLINE = [
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=http://127.0.0.1:9",
    "--enable-logging=stderr",
    "--v=0",
]


#: A heading with inline mathematics; its anchor id must be TeX-free and depend on it alone.
HEADING = r"## 2. The body, $m_1 \ddot z_k$, on $k_1$"
HEADING_ID = "2.-The-body,-m_1-ddot-z_k,-on-k_1"


def _probe(page: str, tmp_path) -> tuple[dict, str]:
    """Open ``page`` (HTML text) offline in headless Chromium: (probe result, console lines)."""
    if CHROMIUM is None:
        dom(tmp_path / "none.html", tmp_path)  # skips, or fails in CI, as the other book tests
    path = tmp_path / "page.html"
    path.write_text(page.replace("</body>", PROBE + "</body>", 1))
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-sync",
        "--disable-background-networking",
        "--disable-component-update",
        *OFFLINE,
        f"--user-data-dir={tmp_path / 'profile'}",
        "--virtual-time-budget=3000",
        "--dump-dom",
    ]
    res = subprocess.run([CHROMIUM, *flags, path.as_uri()], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    m = re.search(r'data-probe="([^"]*)"', res.stdout)
    assert m, "the probe did not run"
    console = [ln for ln in res.stderr.splitlines() if ":CONSOLE" in ln]
    return json.loads(m.group(1).replace("&quot;", '"')), "\n".join(console)


def _equations_notebook():
    import sympy as sp

    from qcar_sym.derivation.model import equations_of_motion

    nb = nbformat.v4.new_notebook()
    nb.cells.append(nbformat.v4.new_markdown_cell(HEADING))
    nb.cells.append(
        nbformat.v4.new_markdown_cell(
            r"Body: $$m_1 \ddot z_k = -k_1 (z_k - z_p) - c_s (\dot z_k - \dot z_p)$$ with "
            r"$\omega_1 = \sqrt{k_1 / m_1}$ and $\zeta = \frac{c_s}{2 \sqrt{k_1 m_1}}$."
        )
    )
    cell = nbformat.v4.new_code_cell("eom", execution_count=1)
    for e in equations_of_motion("quarter"):
        cell.outputs.append(
            nbformat.v4.new_output(
                "display_data",
                data={"text/plain": str(e), "text/latex": f"$\\displaystyle {sp.latex(e)} = 0$"},
            )
        )
    cell.outputs.append(nbformat.v4.new_output("stream", text="a_rather_long_identifier_" * 12 + "\n"))
    nb.cells.append(cell)
    return nb


def test_mathml_renders_offline_without_console_errors(tmp_path):
    page = _page("eq.ipynb", _equations_notebook())
    assert "<math" in page and "tex-fallback" not in page
    ids = re.findall(r'<h2 id="([^"]*)"', page)
    assert ids == [HEADING_ID], ids  # TeX-free, made from the heading alone
    alone = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(HEADING)])
    assert f'href="#{HEADING_ID}"' in page and f'<h2 id="{HEADING_ID}"' in _page("h.ipynb", alone)
    probe, console = _probe(page, tmp_path)
    assert probe["math"] == 7 and probe["sized"] == probe["math"]  # 2 in the heading, 3 in prose, 2 EOM
    assert probe["headingMath"] == 2 and probe["links"] == probe["found"] == 1
    assert probe["fracs"] >= 1 and probe["above"] == probe["fracs"]
    assert probe["breakAll"] == 0
    assert console == ""


def test_no_page_shows_raw_tex(book):
    """Every ``$...$`` of the prose became MathML, also where the ``$`` follows a letter or a
    slash (``m/s$^2$``, as Jupyter renders it): no dollar sign is left in a page's text
    outside code, outputs and scripts."""
    from qcar_sym.course.offline import _VERBATIM

    for path in sorted(book.glob("*.html")):
        text = re.sub(r"<[^>]+>", "", _VERBATIM.sub("", path.read_text()))
        left = re.findall(r".{0,30}\$.{0,30}", text)
        assert not left, (path.name, left[:3])


def test_book_pages_need_no_network(book, tmp_path):
    pages = sorted(book.glob("*.html"))
    assert len(pages) >= 14
    for path in pages:
        text = path.read_text()
        assert not re.search(r"<script[^>]*\bsrc=\"https?://", text), path.name
        assert not re.search(r"<link[^>]*\bhref=\"https?://", text), path.name
        assert not re.search(r"import\(\"https?://", text), path.name
        assert "tex-fallback" not in text, path.name
    with_math = [p for p in pages if "<math" in p.read_text()]
    for path in with_math[:3]:  # the browser lays their mathematics out, offline, quietly
        (tmp_path / path.stem).mkdir()
        probe, console = _probe(path.read_text(), tmp_path / path.stem)
        assert probe["sized"] == probe["math"] > 0 and probe["above"] == probe["fracs"], path.name
        assert probe["breakAll"] == 0 and console == "", (path.name, console)


def test_glossary_and_references_are_a_page_of_the_book(book):
    index, page = (book / "index.html").read_text(), (book / "00-overview.html").read_text()
    assert 'href="00-overview.html#Glossary"' in index and 'href="00-overview.html#References"' in index
    assert 'id="Glossary"' in page and 'id="References"' in page and "Karnopp" in page


def test_reference_page_is_docs_reference(book):
    page = (book / "reference.html").read_text()
    reference = (ROOT / "docs" / "reference.md").read_text()
    headings = re.findall(r"^## (.+)$", reference, re.M)
    assert len(headings) >= 8
    for heading in headings:  # every section of docs/reference.md, as the book renders it
        shown = heading.replace("`", "").replace("&", "&amp;")
        assert re.search(rf"<h2 id=\"[\w-]+\">{re.escape(shown)}</h2>", re.sub(r"</?code>", "", page)), (
            heading
        )
    assert "python -m qcar_sym check" in page and 'href="reference.html"' in (book / "index.html").read_text()
    assert "errata:start" in page and "<table>" in page  # the generated errata, the tables as tables
    assert not re.search(r"<script[^>]*\bsrc=\"https?://", page)
