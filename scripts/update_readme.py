"""Regenerate the errata list of the reference (``docs/reference.md``, linked from the README)
from the reproduction table (never hand-written).

Usage: ``python scripts/update_readme.py`` (the name it had when the list was in the README).
Replaces the block between ``<!-- errata:start -->`` and ``<!-- errata:end -->``;
``tests/test_repo.py`` checks that the block equals what this script would write.
"""

from pathlib import Path

from qcar_sym.io import write_text_atomic
from qcar_sym.paper.reproduction.report import errata_markdown, rows_in_paper_order, summary_line

START, END = "<!-- errata:start -->", "<!-- errata:end -->"


def errata_block() -> str:
    rows = rows_in_paper_order()
    return f"{START}\n{summary_line(rows)}.\n\n{errata_markdown(rows)}{END}"


def main() -> None:
    reference = Path(__file__).resolve().parent.parent / "docs" / "reference.md"
    text = reference.read_text()
    head, _, rest = text.partition(START)
    _, _, tail = rest.partition(END)
    write_text_atomic(reference, head + errata_block() + tail)
    print("docs/reference.md errata block regenerated")


if __name__ == "__main__":
    main()
