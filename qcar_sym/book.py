"""The executed HTML book: every course notebook run in a fresh kernel, plus an index.

``python -m qcar_sym book`` writes ``build/book/index.html`` (the notebook sequence, the
reproduction table and links) and one HTML page per notebook, atomically.  A failing
notebook stops the build with its name and cell (:class:`NotebookFailed`).
"""

from __future__ import annotations

import html
from pathlib import Path

from .course import COURSE
from .io import write_text_atomic
from .notebooks import NotebookFailed, execute

__all__ = ["NotebookFailed", "build"]

_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 70rem; margin: 2rem auto; padding: 0 1rem; }
table { border-collapse: collapse; font-size: 0.85rem; }
td, th { border: 1px solid #ccc; padding: 0.2rem 0.4rem; vertical-align: top; }
.reproduced { background: #e8f5e9; } .paper-error { background: #ffebee; } .not-reproducible { background: #fff8e1; }
"""


def _page(name: str, nb) -> str:
    from nbconvert import HTMLExporter

    body, _ = HTMLExporter(template_name="lab").from_notebook_node(nb)
    return body


def _index(pages: list[tuple[str, str, str]], rows) -> str:
    from .reproduction.report import TOLERANCE_NOTE, summary_line

    e = html.escape
    items = "\n".join(f'<li><a href="{e(href)}">{e(name)}</a>: {e(line)}</li>' for name, href, line in pages)
    fields = ("id", "where", "quantity", "paper", "ours", "status", "reason", "evidence")
    head = "".join(f"<th>{f}</th>" for f in fields)
    body = "\n".join(
        f'<tr class="{e(r["status"])}">' + "".join(f"<td>{e(str(r[f]))}</td>" for f in fields) + "</tr>"
        for r in rows
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>qcar_sym: the quarter-car course</title>
<style>{_STYLE}</style></head><body>
<h1>qcar_sym: the quarter-car course</h1>
<p>The quarter-car suspension derived once in SymPy, evaluated in NumPy, and checked number by number
against the paper <em>Optimal design and analysis of vehicle suspension system</em>.
Every page below was executed in a fresh kernel when this book was built.</p>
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


def build(out: str | Path = "build/book", notebooks: str | Path = "notebooks", log=print) -> Path:
    """Execute every notebook of :data:`qcar_sym.course.COURSE` and write the book.

    Returns the path of ``index.html``.  Raises :class:`NotebookFailed` (naming the
    notebook and cell) if a notebook fails, and ``FileNotFoundError`` if one is missing.
    """
    from .reproduction.report import rows_in_paper_order, write

    out, notebooks = Path(out), Path(notebooks)
    pages = []
    for name, line in COURSE:
        path = notebooks / name
        if not path.exists():
            raise FileNotFoundError(f"notebook {name} is missing from {notebooks.as_posix()}")
        nb = execute(path)
        href = name.replace(".ipynb", ".html")
        write_text_atomic(out / href, _page(name, nb))
        pages.append((name, href, line))
        log(f"executed {name}")
    rows = rows_in_paper_order()
    write(rows, out)
    return write_text_atomic(out / "index.html", _index(pages, rows))
