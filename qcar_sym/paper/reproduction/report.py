"""The reproduction table: rows in paper order, text and Markdown renderings, files.

``python -m qcar_sym reproduce`` prints :func:`table_text` and writes
``build/reproduction.json`` and ``build/reproduction.md`` atomically.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from itertools import groupby
from pathlib import Path

from qcar_sym.io import write_text_atomic

from . import _PRIMES, FIELDS, SEVERITIES, STATUSES, all_rows

__all__ = [
    "ERRATA_STATUSES",
    "TOLERANCE_NOTE",
    "errata_markdown",
    "paper_position",
    "rows_in_paper_order",
    "summary_line",
    "table_markdown",
    "table_text",
    "write",
]

TOLERANCE_NOTE = (
    "A number is 'reproduced' when ours rounds to the printed value: within half a unit of the "
    "paper's last printed digit (the paper prints 4-5 significant digits); printed equations are "
    "compared symbolically with the derivation. 'given' rows are data used as printed (not counted "
    "as reproduced); each paper-error row has a kind (derivation, arithmetic, listing, typesetting, "
    "inconsistency, claim)."
)
#: Statuses listed in the errata (the others agree with the paper or use it as given).
ERRATA_STATUSES = ("paper-error", "not-reproducible")

# Section of each numbered equation, table and figure of the paper.
_EQ_SECTION = [(9, 2), (17, 3), (19, 4), (22, 5), (25, 6), (26, 7), (27, 9), (31, 10), (33, 11), (35, 12)]
_TAB_SECTION = {1: 2, 2: 3, 3: 11}


def _fig_section(n: int) -> int:
    return 2 if n == 1 else 3 if n <= 4 else 11 if n <= 6 else 12


def paper_position(where: str) -> tuple[int, int]:
    """(section, number) of a ``where`` label such as ``"eq. 29"``, ``"Tab. 3"``, ``"sec. 4"``.

    Parameters
    ----------
    where : str
        A row's place, e.g. ``"eq. 29"``.
    """
    text = where.strip()
    m = re.match(r"(sec|eq|Tab|Fig)\.\s*(\d+)", text)
    if not m:
        raise ValueError(f"cannot place {where!r} in the paper")
    kind, n = m.group(1), int(m.group(2))
    if kind == "sec":
        sub = re.search(r"(eq|Tab|Fig)\.\s*(\d+)", text[m.end() :])
        return (n, int(sub.group(2)) if sub else 0)
    if kind == "eq":
        return (next(sec for last, sec in _EQ_SECTION if n <= last), n)
    if kind == "Tab":
        return (_TAB_SECTION[n], 0)
    return (_fig_section(n), n)


def rows_in_paper_order(rows=None) -> list[dict]:
    """All rows (computed now), sorted by their place in the paper (stable).

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (None: all, computed now).
    """
    rows = all_rows() if rows is None else rows
    return sorted(rows, key=lambda r: paper_position(r["where"]))


def summary_line(rows) -> str:
    """``"96 rows: 40 reproduced, 10 given, 33 paper-error (5 major, 20 minor, 8 cosmetic), 13 not-reproducible"``.

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (dicts with the keys of ``FIELDS``).
    """
    c = Counter(r["status"] for r in rows)
    sev = Counter(r.get("severity") for r in rows)
    bits = [f"{c.get(s, 0)} {s}" for s in STATUSES]
    bits[STATUSES.index("paper-error")] += " (" + ", ".join(f"{sev.get(k, 0)} {k}" for k in SEVERITIES) + ")"
    return f"{len(rows)} rows: " + ", ".join(bits)


_MATH = (
    *_PRIMES[:2],  # Derivative(zk(t), t) -> zk'
    (re.compile(r"\b(\w+)\(t\)"), r"\1"),
    (re.compile(r"\*\*"), "^"),
    (re.compile(r"(?<=\w)\*(?=[\w(])"), " "),
)


def _cell(x, width: int | None = None) -> str:
    text = "" if x is None else str(x).replace("\n", " ").replace("|", "/")
    for pattern, repl in _MATH:  # readable mathematics: cs (zk' - zp'), s^2
        text = pattern.sub(repl, text)
    if width is not None and len(text) > width:
        text = text[: width - 3] + "..."
    return text


def table_text(rows, width: int = 38) -> str:
    """Readable fixed-width table (id, where, status, paper, ours) and the summary line.

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (dicts with the keys of ``FIELDS``).
    width : int
        Column width [characters] (longer cells are cut).
    """
    head = f"{'id':<18} {'where':<22} {'status':<16} {'paper':<{width}} ours"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{_cell(r['id'], 18):<18} {_cell(r['where'], 22):<22} {r['status']:<16} "
            f"{_cell(r['paper'], width):<{width}} {_cell(r['ours'], width)}"
        )
    lines += ["", summary_line(rows), TOLERANCE_NOTE]
    return "\n".join(lines)


def table_markdown(rows) -> str:
    """The report a user opens first: counts by status, kind and severity, then one table per
    paper section (rows in paper order), expressions as readable mathematics, empty cells empty.

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (dicts with the keys of ``FIELDS``).
    """

    def count(key: str) -> str:
        c = Counter(r[key] for r in rows if r[key])
        order = list(SEVERITIES) if key == "severity" else [k for k, _ in c.most_common()]
        return ", ".join(f"{c[k]} {k}" for k in order)

    out = ["# Paper reproduction table", "", summary_line(rows) + ".", ""]
    out += [
        f"- by kind: {count('kind')}",
        f"- by severity: {count('severity')}",
        f"- by basis: {count('basis')}",
        f"- severity by: {count('severity_basis')} (computed: the corrected statement was run; rule: "
        "typesetting and notation; default: none can be run, the reason says why)",
    ]
    out += ["", TOLERANCE_NOTE]
    cols = [f for f in FIELDS if f != "where"]
    for section, group in groupby(rows, key=lambda r: paper_position(r["where"])[0]):
        out += [
            "",
            f"## Section {section}",
            "",
            "| " + " | ".join(["where", *cols]) + " |",
            "|" + "---|" * (len(cols) + 1),
        ]
        out += ["| " + " | ".join(_cell(r[f]) for f in ["where", *cols]) + " |" for r in group]
    return "\n".join(out) + "\n"


def errata_markdown(rows) -> str:
    """Bullet list of every paper-error row, major first, then every not-reproducible row (README errata).

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (dicts with the keys of ``FIELDS``).
    """
    out = []
    rank = {k: i for i, k in enumerate(SEVERITIES)}
    listed = [r for r in rows if r["status"] in ERRATA_STATUSES]
    for r in sorted(listed, key=lambda r: rank.get(r["severity"], len(rank))):  # stable: paper order within
        one = {k: str(r[k]).replace("\n", " ") for k in ("where", "quantity", "reason")}
        label = f"{r['status']}, {r['kind']}, {r['severity']}" if r["kind"] else r["status"]
        out.append(f"* **{one['where']}** ({label}), {one['quantity']}: {one['reason']}")
    return "\n".join(out) + "\n"


def write(rows, folder: str | Path = "build") -> tuple[Path, Path]:
    """Write ``reproduction.json`` and ``reproduction.md`` atomically into ``folder``.

    Parameters
    ----------
    rows : list of dict
        Reproduction rows (dicts with the keys of ``FIELDS``).
    folder : str or Path
        Output folder.
    """
    folder = Path(folder)
    j = write_text_atomic(folder / "reproduction.json", json.dumps(rows, indent=2) + "\n")
    m = write_text_atomic(folder / "reproduction.md", table_markdown(rows))
    return j, m
