"""Command line: ``python -m qcar_sym [COMMAND] ...`` (default: ``report``).

Each subcommand lives in its own module of this package and defines ``ORDER`` (its
place in ``--help``) and ``register(subparsers)``; commands are discovered, so adding
one touches no other file.  Errors are one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys

from .. import __version__
from .common import Parser

__all__ = ["build_parser", "main"]


class _Formatter(argparse.HelpFormatter):
    """Keeps each subcommand's help on its own line (argparse under-counts their indent)."""

    def __init__(self, prog):
        super().__init__(prog, max_help_position=24, width=100)

    def add_argument(self, action):
        super().add_argument(action)
        if isinstance(action, argparse._SubParsersAction) and action.choices:
            longest = max(len(name) for name in action.choices)
            self._action_max_length = max(
                self._action_max_length, longest + 2 * self._indent_increment + self._current_indent
            )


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
        formatter_class=_Formatter,
        description="Quarter-car suspension: symbolic derivation, analysis and paper checks.",
        epilog="Run 'python -m qcar_sym COMMAND --help' for the options and an example of each.",
    )
    p.add_argument("--version", action="version", version=f"qcar_sym {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _command_modules():
        mod.register(sub)
    return p


def _fail(msg: str) -> int:
    sys.stderr.write(f"qcar_sym: error: {msg}\n")
    return 2


def main(argv=None) -> int:
    import warnings

    from ..io import WriteError

    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv or ["report"])
    if not hasattr(args, "func"):
        parser.error("no command given")
    try:
        with warnings.catch_warnings():
            # overflow in extreme (valid) inputs would print multi-line warnings; the
            # commands check their results for NaN/inf and report that in one line instead
            warnings.simplefilter("ignore", RuntimeWarning)
            return args.func(args)
    except BrokenPipeError:  # e.g. `... --json | head`: the reader left, nothing to report
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        what = exc.strerror or str(exc)
        if exc.filename is None:
            return _fail(what)
        verb = "write" if isinstance(exc, WriteError) else "read"
        return _fail(f"cannot {verb} {os.fsdecode(exc.filename)}: {what}")
    except (ArithmeticError, RecursionError) as exc:  # OverflowError, FloatingPointError, ...
        return _fail(
            f"numerical overflow ({exc.args[-1] if exc.args else type(exc).__name__}): the inputs are "
            "outside the range the model can evaluate in floating point"
        )
    except (ValueError, KeyError) as exc:
        msg = exc.args[0] if exc.args else str(exc)
        if type(exc).__name__ == "LinAlgError":
            msg = f"numerical failure ({msg}): the inputs are outside the range the model can evaluate"
        return _fail(str(msg))
