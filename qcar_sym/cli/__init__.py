"""Command line: ``python -m qcar_sym [COMMAND] ...`` (default: ``report``).

Each subcommand lives in its own module of this package and defines ``ORDER`` (its
place in ``--help``) and ``register(subparsers)``; commands are discovered, so adding
one touches no other file.  Errors are one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from .. import __version__
from .common import Parser

__all__ = ["build_parser", "main"]


def _command_modules():
    mods = []
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_") or info.name == "common":
            continue
        mods.append(importlib.import_module(f"{__name__}.{info.name}"))
    return sorted(mods, key=lambda m: (getattr(m, "ORDER", 100), m.__name__))


def build_parser() -> argparse.ArgumentParser:
    p = Parser(
        prog="qcar_sym",
        formatter_class=lambda prog: argparse.HelpFormatter(prog, max_help_position=24, width=100),
        description="Quarter-car suspension: symbolic derivation, analysis and paper checks.",
        epilog="Run 'python -m qcar_sym COMMAND --help' for the options and an example of each.",
    )
    p.add_argument("--version", action="version", version=f"qcar_sym {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _command_modules():
        mod.register(sub)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv or ["report"])
    if not hasattr(args, "func"):
        parser.error("no command given")
    try:
        return args.func(args)
    except (ValueError, KeyError) as exc:
        msg = exc.args[0] if exc.args else str(exc)
        sys.stderr.write(f"qcar_sym: error: {msg}\n")
        return 2
