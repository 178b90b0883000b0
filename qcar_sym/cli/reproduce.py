"""``reproduce``: every number and printed equation of the paper, recomputed and judged."""

from __future__ import annotations

import json

from ..errors import InputError
from .common import check_writable

ORDER = 5
HELP = "paper-reproduction table (the main job)"
DESCRIPTION = (
    "Recompute every number and printed equation of the paper and give each a status "
    "(reproduced, given, paper-error with its kind, not-reproducible) with a reason and the notebook that shows it. "
    "Writes OUT/reproduction.json and OUT/reproduction.md atomically."
)
EPILOG = "example: python -m qcar_sym reproduce --json > reproduction.json"


def run(args) -> int:
    """Run ``qcar_sym reproduce``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    from pathlib import Path

    from qcar_sym.paper.reproduction.report import rows_in_paper_order, table_text, write

    if not str(args.out).strip():
        raise InputError("--out '' is empty: --out must name a folder (created if missing), e.g. --out build")
    if Path(args.out).exists() and not Path(args.out).is_dir():
        raise InputError(f"--out {args.out!r} is a file: --out must be a folder (created if missing)")
    check_writable(Path(args.out) / "reproduction.json")  # before the work, not after it
    rows = rows_in_paper_order()
    j, m = write(rows, args.out)
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(table_text(rows))
        print(f"wrote {j.as_posix()} and {m.as_posix()}")
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``reproduce`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument("--json", action="store_true", help="print the rows as JSON instead of the table")
    p.add_argument("--out", default="build", metavar="DIR", help="folder for the two files (default: build)")
