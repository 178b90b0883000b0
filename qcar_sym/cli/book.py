"""``book``: execute every notebook in a fresh kernel and write the static HTML book.

``--stored`` builds the pages from the notebooks' stored outputs instead (strict nbval
checks those outputs); ``--execute NAME`` (repeatable, with ``--stored``) still executes
the named notebooks.
"""

from __future__ import annotations

from ..errors import InputError
from .common import check_writable

ORDER = 90
HELP = "execute every notebook and write the HTML book"
DESCRIPTION = (
    "Execute every course notebook in order, each in a fresh kernel, and write a static HTML "
    "book: OUT/index.html (notebook sequence, reproduction table, links) and one page per notebook. "
    "A failing notebook fails the command with its name and cell. With --stored the pages show "
    "the outputs stored in the notebooks (the ones strict nbval checks) and only the notebooks "
    "named by --execute are run."
)
EPILOG = "example: python -m qcar_sym book --out build/book"


def _notebook_name(text: str) -> str:
    """``--execute``: a course notebook, as its file name or its stem (``02-modes-and-poles``)."""
    import argparse

    from qcar_sym.course.toc import COURSE

    names = [name for name, _ in COURSE]
    key = text.strip()
    key = key if key.endswith(".ipynb") else key + ".ipynb"
    if key not in names:
        raise argparse.ArgumentTypeError(
            f"--execute {text!r} is not a course notebook: --execute must be one of {', '.join(names)}"
        )
    return key


def _check_notebook_files(folder) -> None:
    """Every course notebook present in ``--notebooks`` is a regular file (a FIFO or a device
    would block or never end the read): refused before any notebook runs."""
    from qcar_sym.course.toc import COURSE

    from ..io import check_regular

    for name, _ in COURSE:
        path = folder / name
        if path.exists():
            try:
                check_regular(path)
            except OSError as exc:
                raise InputError(f"--notebooks: cannot read {path.as_posix()}: {exc.strerror}") from None


def run(args) -> int:
    """Run ``qcar_sym book``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    import sys
    from pathlib import Path

    from qcar_sym.course.book import NotebookFailed, build
    from qcar_sym.course.toc import COURSE

    if args.execute and not args.stored:
        raise InputError("--execute applies with --stored only (without --stored every notebook is executed)")
    if not Path(args.notebooks).is_dir():
        raise InputError(
            f"--notebooks {args.notebooks!r} is not a folder: --notebooks must be an existing folder"
        )
    _check_notebook_files(Path(args.notebooks))
    if Path(args.out).exists() and not Path(args.out).is_dir():
        raise InputError(f"--out {args.out!r} is a file: --out must be a folder (created if missing)")
    check_writable(Path(args.out) / "index.html")  # before any notebook runs
    try:
        index = build(args.out, args.notebooks, use_stored=args.stored, execute_names=tuple(args.execute))
    except NotebookFailed as exc:
        sys.stderr.write(f"qcar_sym: error: {exc}\n")
        return 1
    except FileNotFoundError as exc:  # a notebook missing from --notebooks: bad input, exit 2
        raise InputError(
            f"--notebooks: {exc}; --notebooks must hold every course notebook ({COURSE[0][0]} .. {COURSE[-1][0]})"
        ) from None
    print(f"wrote {index.as_posix()}")
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``book`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument("--out", default="build/book", metavar="DIR", help="output folder (default: build/book)")
    p.add_argument(
        "--notebooks", default="notebooks", metavar="DIR", help="folder of the notebooks (default: notebooks)"
    )
    p.add_argument(
        "--stored",
        action="store_true",
        help="build the pages from the notebooks' stored outputs instead of executing them; a stored "
        "error output or a never-run cell fails the build",
    )
    p.add_argument(
        "--execute",
        type=_notebook_name,
        action="append",
        default=[],
        metavar="NAME",
        help="with --stored: execute this notebook anyway (file name or stem; repeatable)",
    )
