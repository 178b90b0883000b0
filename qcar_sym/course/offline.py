"""Make an nbconvert page work without a network: MathML for TeX, no CDN scripts, no mid-word wraps.

nbconvert's lab template loads MathJax, require.js and mermaid from CDNs; offline the
mathematics stays raw TeX.  :func:`offline_page` drops every script or stylesheet that
names an ``http(s)://`` source and converts each ``$...$``, ``$$...$$``, ``\\(...\\)`` and
``\\[...\\]`` outside code to MathML with ``latex2mathml`` (Chromium and Firefox lay
MathML out natively).  TeX that latex2mathml cannot read stays visible as
``<code class="tex-fallback">``, so a test can find it.

A heading with inline mathematics renders it as MathML too; its anchor id (and every
``href="#..."`` to it), which nbconvert makes from the heading's source text, TeX
included, is made TeX-free first: each ``$...$`` becomes the words of its TeX joined by
``-`` (``## 2. Body $m_1 \\ddot z_k$`` -> ``2.-Body-m_1-ddot-z_k``), so the id depends on
the heading alone.
"""

from __future__ import annotations

import html
import re
from urllib.parse import unquote

__all__ = ["offline_page"]

#: Elements whose text is never mathematics.
_VERBATIM = re.compile(r"(<(pre|code|script|style|textarea)\b.*?</\2>)", re.S | re.I)
_MATH = re.compile(
    r"\$\$(?P<d1>.+?)\$\$|\\\[(?P<d2>.+?)\\\]|\\\((?P<i1>.+?)\\\)|(?<![\\$])\$(?P<i2>[^$\s](?:[^$]*?[^$\s])?)\$(?!\w)",
    re.S,
)
#: An anchor id, or a link to one, that holds TeX (nbconvert copies the heading's source).
_ANCHOR = re.compile(r'\b(id="|href="#)([^"]*\$[^"]*)"')
_ANCHOR_TEX = re.compile(r"\$\$(.+?)\$\$|\$(.+?)\$")
_NETWORK = (
    re.compile(r"<script\b[^>]*\bsrc=\"https?://[^\"]*\"[^>]*>.*?</script>", re.S | re.I),
    re.compile(r"<script type=\"text/x-mathjax-config\">.*?</script>", re.S | re.I),
    re.compile(r"<script\b[^>]*>(?:(?!</script>).)*https?://(?:(?!</script>).)*</script>", re.S | re.I),
    re.compile(r"<link\b[^>]*\bhref=\"https?://[^\"]*\"[^>]*>", re.I),
)
#: Output text wraps at spaces only; a longer word scrolls instead of breaking.
_CSS = (
    "<style>pre, .jp-OutputArea-output pre { word-break: normal !important; "
    "overflow-wrap: normal !important; word-wrap: normal !important; } "
    "math[display=block] { margin: 0.6em 0; overflow-x: auto; }</style>"
)


def _mathml(match: re.Match) -> str:
    from latex2mathml.converter import convert

    block = match.group("d1") is not None or match.group("d2") is not None
    tex = html.unescape(next(g for g in match.groups() if g is not None)).strip()
    tex = tex.replace(r"\displaystyle", "").strip()
    try:
        return convert(tex, display="block" if block else "inline")
    except Exception:  # noqa: BLE001 - latex2mathml raises many types; the TeX stays visible
        return f'<code class="tex-fallback">{html.escape(tex)}</code>'


def _tex_free(match: re.Match) -> str:
    """``id="..."`` or ``href="#..."`` with each TeX span replaced by the words of its TeX."""

    def words(m: re.Match) -> str:
        tex = unquote(html.unescape(m.group(1) or m.group(2)))
        return "-".join(re.findall(r"[A-Za-z0-9_]+", tex))

    return match.group(1) + _ANCHOR_TEX.sub(words, match.group(2)) + '"'


def offline_page(page: str) -> str:
    """``page`` with MathML for its TeX, without network scripts or stylesheets.

    Parameters
    ----------
    page : str
        An HTML page (nbconvert's output).

    Returns
    -------
    str
        The page that needs no network.

    Examples
    --------
    >>> out = offline_page('<head></head><p>$k_1$ and <code>$x$</code></p>'
    ...                    '<script src="https://cdn.example/mathjax.js"></script>')
    >>> out.count("<math"), "https://" in out, "<code>$x$</code>" in out
    (1, False, True)
    >>> out = offline_page('<h2 id="2.-Body-$m_1-%5Cddot-z_k$">2. Body $m_1 \\\\ddot z_k$</h2>')
    >>> out.split('"')[1], out.count("<math")
    ('2.-Body-m_1-ddot-z_k', 1)
    >>> offline_page("<p>(m/s$^2$)/m</p>").count("<math")  # a $ after a letter, as Jupyter reads it
    1
    """
    for pattern in _NETWORK:
        page = pattern.sub("", page)
    page = _ANCHOR.sub(_tex_free, page)
    parts = _VERBATIM.split(page)
    del parts[2::3]  # split yields (text, element, tag name) triples: text and element stay
    parts[::2] = [_MATH.sub(_mathml, text) for text in parts[::2]]
    return "".join(parts).replace("</head>", _CSS + "</head>", 1)
