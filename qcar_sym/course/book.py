"""The executed HTML book: every course notebook run in a fresh kernel, plus an index.

``python -m qcar_sym book`` writes ``build/book/index.html`` (the notebook sequence, the
reproduction table and links) and one HTML page per notebook, atomically (:func:`build`;
``--stored``: the outputs stored in the notebooks, which strict nbval compares).
"""

from __future__ import annotations

import html
import re
from pathlib import Path

from qcar_sym.course.toc import COURSE
from qcar_sym.io import write_text_atomic

from .notebooks import NotebookFailed, _error_output, execute
from .offline import offline_page

__all__ = ["NotebookFailed", "build", "evidence_link", "reference_page", "section_anchors"]

#: ``02-modes-and-poles.ipynb sec. 5``, ``notebooks/07-....ipynb section 1-2``: the forms
#: the reproduction table's evidence column uses.
_EVIDENCE = re.compile(
    r"(?:notebooks/)?(\d\d-[a-z0-9-]+)\.ipynb\s+(?:sec\.|section)\s+(\d+)(?:\s*-\s*(\d+))?"
)
_NAV = '<nav class="qcar-nav" style="{style}"><a href="index.html">&larr; qcar_sym course: index</a>{links}</nav>'
_NAV_STYLE = "font-family: system-ui, sans-serif; padding: 0.5rem 1rem; border-bottom: 1px solid #ccc"

_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 70rem; margin: 2rem auto; padding: 0 1rem; }
table { border-collapse: collapse; font-size: 0.85rem; }
td, th { border: 1px solid #ccc; padding: 0.2rem 0.4rem; vertical-align: top; }
.reproduced { background: #e8f5e9; } .paper-error { background: #ffebee; } .not-reproducible { background: #fff8e1; }
"""


#: What a page shows in place of a live widget (the book has no kernel and no widget manager).
WIDGET_NOTE = "Interactive widget: open this notebook in Jupyter to move its sliders (the book is static)."
_WIDGET = "application/vnd.jupyter.widget-view+json"


def _static(nb):
    """``(copy of nb, alt texts)`` for a static page: widget outputs become :data:`WIDGET_NOTE`
    (one per cell) and the saved widget state is dropped (offline, a widget would render as
    an empty box); each figure, in order, gets "Figure in section <heading>" as its
    alternative text (the lab template writes nbconvert's "No description has been provided")."""
    import copy

    import nbformat

    nb = copy.deepcopy(nb)
    nb.metadata.pop("widgets", None)
    heading, alts = "", []
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            found = re.findall(r"^#+\s+(.+)$", cell.source, re.M)
            # the heading's words without TeX or Markdown marks (an attribute is never typeset)
            heading = re.sub(r"[$\\{}`*_]", "", found[-1]).strip() if found else heading
        outs = cell.get("outputs", [])
        if any(_WIDGET in o.get("data", {}) for o in outs):
            note = nbformat.v4.new_output(
                "display_data", {"text/html": f"<p><em>{html.escape(WIDGET_NOTE)}</em></p>"}
            )
            cell.outputs = outs = [note] + [o for o in outs if _WIDGET not in o.get("data", {})]
        alts += [
            f"Figure in section {heading}"
            for o in outs
            if {"image/png", "image/jpeg"} & set(o.get("data", {}))
        ]
    return nb, alts


def _page(name: str, nb, prev: str | None = None, nxt: str | None = None) -> str:
    """The notebook as HTML (offline: :func:`offline_page`), with links to the index and its neighbours."""
    from nbconvert import HTMLExporter

    nb, alts = _static(nb)
    body, _ = HTMLExporter(template_name="lab").from_notebook_node(nb)
    alt = iter(alts)
    body = re.sub(
        r'alt="No description has been provided for this image"',
        lambda m: f'alt="{html.escape(next(alt, "Figure"))}"',
        body,
    )
    e = html.escape
    links = "".join(
        f' &middot; <a href="{e(href)}">{label} {e(href.removesuffix(".html"))}</a>'
        for label, href in (("previous:", prev), ("next:", nxt))
        if href
    )
    nav = _NAV.format(style=_NAV_STYLE, links=links)
    return offline_page(re.sub(r"(<body[^>]*>)", lambda m: m.group(1) + nav, body, count=1))


def section_anchors(page_html: str) -> dict[str, str]:
    """Section number -> element id of each numbered heading of a page.

    Headings are numbered ``## 5. ...`` in the course, ``## Section 5: ...`` in the errata
    notebook (which follows the paper's sections).

    Parameters
    ----------
    page_html : str
    """
    out = {}
    for anchor in re.findall(r'<h[23][^>]*\sid="([^"]+)"', page_html):
        m = re.match(r"(?:Section-)?(\d+)[.:]", html.unescape(anchor))
        if m and m.group(1) not in out:
            out[m.group(1)] = html.unescape(anchor)
    return out


def evidence_link(evidence: str, anchors: dict[str, dict[str, str]]) -> str:
    """The evidence cell as HTML in one format, ``NN-name, sec. N``, linking to that section.

    ``anchors``: notebook stem -> :func:`section_anchors` of its page.  Text that names no
    notebook section is shown as it is.

    Parameters
    ----------
    evidence : str
    anchors : dict
        Notebook stem -> section anchors.
    """
    e = html.escape
    m = _EVIDENCE.search(str(evidence))
    if not m:
        return e(str(evidence))
    stem, first, last = m.groups()
    label = f"{stem}, sec. {first}" + (f"-{last}" if last else "")
    anchor = anchors.get(stem, {}).get(first)
    href = f"{stem}.html" + (f"#{anchor}" if anchor else "")
    return f'<a href="{e(href)}">{e(label)}</a>'


def _read_stored(path: str | Path):
    """The notebook with its stored outputs, as a run top to bottom left them.

    Raises :class:`NotebookFailed` (naming the notebook and cell) when a code cell holds an
    error output or was never executed: such a notebook is not a page of the book.
    """
    import nbformat

    path = Path(path)
    nb = nbformat.read(path, as_version=4)
    for i, c in enumerate(nb.cells):
        if c.cell_type != "code":
            continue
        err = _error_output(c)
        if err is not None:
            raise NotebookFailed(
                f"{path.name}: cell {i} failed: {err.get('ename', 'Error')}: {err.get('evalue', '')} "
                "(stored output; refresh with scripts/refresh_notebooks.py)"
            )
        if c.get("execution_count") is None and c.source.strip():
            raise NotebookFailed(
                f"{path.name}: cell {i} has no stored outputs (never executed): "
                "refresh with scripts/refresh_notebooks.py"
            )
    return nb


def reference_page(markdown: str) -> str:
    """The book's reference page: ``docs/reference.md`` (commands, JSON, models, check) as offline HTML.

    Parameters
    ----------
    markdown : str
        The reference's markdown.

    Examples
    --------
    >>> page = reference_page("# Reference\\n## Command line\\n`qcar_sym report`\\n")
    >>> "<code>qcar_sym report</code>" in page, '<h2 id="command-line">Command line</h2>' in page
    (True, True)
    """
    import mistune

    body, contents = _heading_ids(mistune.html(markdown))
    nav = _NAV.format(style=_NAV_STYLE, links="")
    return offline_page(
        f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>qcar_sym: reference</title>
<style>{_STYLE}</style></head><body>{nav}
<nav><ul>{contents}</ul></nav>
{body}
</body></html>
"""
    )


def _heading_ids(body: str) -> tuple[str, str]:
    """Headings given GitHub's ids (``docs/reference.md#command-line`` links the same
    section on GitHub and in the book) and a contents list of the ``h2`` headings."""
    seen: dict[str, int] = {}
    contents = []

    def one(m):
        text = re.sub(r"<[^>]+>", "", m.group(2))
        slug = re.sub(r"[^\w\- ]", "", html.unescape(text).lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        slug = f"{slug}-{n}" if n else slug
        if m.group(1) == "2":
            contents.append(f'<li><a href="#{slug}">{text}</a></li>')
        return f'<h{m.group(1)} id="{slug}">{m.group(2)}</h{m.group(1)}>'

    body = re.sub(r"<h([1-6])>(.*?)</h\1>", one, body)
    return body, "".join(contents)


def _index(pages: list[tuple[str, str, str]], rows, anchors=None, executed=None) -> str:
    from qcar_sym.paper.reproduction.report import TOLERANCE_NOTE, summary_line

    e = html.escape
    anchors = anchors or {}
    executed = {name for name, _, _ in pages} if executed is None else set(executed)
    mark = {name: "" if name in executed else " <em>(stored outputs)</em>" for name, _, _ in pages}
    items = "\n".join(
        f'<li><a href="{e(href)}">{e(name)}</a>: {e(line)}{mark[name]}</li>' for name, href, line in pages
    )
    if len(executed) == len(pages):
        how = "Every page below was executed in a fresh kernel when this book was built."
    else:
        how = (
            "Pages marked <em>(stored outputs)</em> show the outputs stored in the notebook, which "
            "strict nbval re-executes and compares cell by cell; the others were executed in a "
            "fresh kernel when this book was built."
        )
    fields = ("id", "where", "quantity", "paper", "ours", "status", "reason", "evidence")
    head = "".join(f"<th>{f}</th>" for f in fields)

    def cell(r, f):
        return evidence_link(r[f], anchors) if f == "evidence" else e(str(r[f]))

    body = "\n".join(
        f'<tr class="{e(r["status"])}">' + "".join(f"<td>{cell(r, f)}</td>" for f in fields) + "</tr>"
        for r in rows
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>qcar_sym: the quarter-car course</title>
<style>{_STYLE}</style></head><body>
<h1>qcar_sym: the quarter-car course</h1>
<p>The quarter-car suspension derived once in SymPy, evaluated in NumPy, and checked number by number
against the paper <em>Optimal design and analysis of vehicle suspension system</em>.
{how}</p>
<p><a href="00-overview.html#Glossary">Glossary</a> &middot; <a href="00-overview.html#References">References</a>
(in notebook 00) &middot; <a href="reference.html">Reference: commands, JSON, models, check</a></p>
<h2>Notebooks</h2>
<ol start="0">
{items}
</ol>
<h2 id="reproduction">Paper reproduction table</h2>
<p>{e(summary_line(rows))}. {e(TOLERANCE_NOTE)}</p>
<table><thead><tr>{head}</tr></thead><tbody>
{body}
</tbody></table>
</body></html>
"""


def build(
    out: str | Path = "build/book",
    notebooks: str | Path = "notebooks",
    log=print,
    *,
    use_stored: bool = False,
    execute_names=(),
) -> Path:
    """Execute every notebook of :data:`qcar_sym.course.toc.COURSE` and write the book.

    With ``use_stored`` the pages show the notebooks' stored outputs (:func:`_read_stored`),
    except the notebooks named in ``execute_names`` (file names of ``COURSE``), which are
    executed.  Returns the path of ``index.html``.  Raises :class:`NotebookFailed`
    (naming the notebook and cell) if a notebook fails, and ``FileNotFoundError`` if one
    is missing.

    Parameters
    ----------
    out : str or pathlib.Path
        Output folder.
    notebooks : str or pathlib.Path
        Folder of the notebooks.
    log : callable
        Progress printer.
    use_stored : bool
        Show stored outputs instead of executing.
    execute_names : sequence of str
        Notebooks executed even with ``use_stored``.
    """
    from qcar_sym.paper.reproduction.report import rows_in_paper_order, write

    known = [name for name, _ in COURSE]
    unknown = [n for n in execute_names if n not in known]
    if unknown:
        raise ValueError(f"not course notebooks: {', '.join(unknown)}")
    out, notebooks = Path(out), Path(notebooks)
    pages, anchors, executed = [], {}, []
    hrefs = [name.replace(".ipynb", ".html") for name in known]
    for i, (name, line) in enumerate(COURSE):
        path = notebooks / name
        if not path.exists():
            raise FileNotFoundError(f"notebook {name} is missing from {notebooks.as_posix()}")
        run = not use_stored or name in execute_names
        nb = execute(path) if run else _read_stored(path)
        href = hrefs[i]
        page = _page(name, nb, hrefs[i - 1] if i else None, hrefs[i + 1] if i + 1 < len(hrefs) else None)
        write_text_atomic(out / href, page)
        anchors[href.removesuffix(".html")] = section_anchors(page)
        pages.append((name, href, line))
        if run:
            executed.append(name)
        log(f"executed {name}" if run else f"stored outputs of {name}")
    reference = notebooks.parent / "docs" / "reference.md"
    if reference.exists():
        write_text_atomic(out / "reference.html", reference_page(reference.read_text()))
    rows = rows_in_paper_order()
    write(rows, out)
    return write_text_atomic(out / "index.html", _index(pages, rows, anchors, executed))
