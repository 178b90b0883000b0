"""Command line: ``python -m qcar_sym [COMMAND] ...`` (default: ``report``).

Each subcommand lives in its own module of this package and defines ``ORDER`` (its
place in ``--help``), ``HELP``, ``DESCRIPTION``, ``EPILOG``, ``add_flags(parser)`` and
``run(args)``; commands are discovered, so adding one touches no other file.  Bad input
is one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys

from .. import __version__
from .common import _NUMBER, Parser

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
        epilog=(
            "Run 'python -m qcar_sym COMMAND --help' for the options and an example of each. "
            "Options of a command go after it ('python -m qcar_sym report --m1 250'; before it they "
            "are an error with that hint). Names (roads, controllers, methods) are case-insensitive. "
            "Exit codes: 0 success; 1 a documented negative answer (optimise: INFEASIBLE; book: a "
            "failing notebook); 2 bad input (one line on stderr); 130 interrupted (Ctrl-C)."
        ),
    )
    p.add_argument("--version", action="version", version=f"qcar_sym {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _command_modules():
        name = mod.__name__.rsplit(".", 1)[1]
        cmd = sub.add_parser(name, help=mod.HELP, description=mod.DESCRIPTION, epilog=mod.EPILOG)
        mod.add_flags(cmd)
        cmd.set_defaults(func=mod.run)
    return p


def _fail(msg: str) -> int:
    sys.stderr.write(f"qcar_sym: error: {msg}\n")
    return 2


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--m1 -inf`` -> ``--m1=-inf``: argparse takes ``-inf`` or ``-1e5`` for a flag otherwise."""
    out: list[str] = []
    for tok in argv:
        flag = out[-1] if out else ""
        negative = tok.startswith("-") and _NUMBER.fullmatch(tok.strip())
        if flag.startswith("--") and "=" not in flag and negative:
            out[-1] = f"{flag}={tok}"
        else:
            out.append(tok)
    return out


def _flag_before_command(parser, argv: list[str]) -> str | None:
    """The hint for ``qcar_sym --m1 5``: a command's flag given before any command."""
    if not argv or not argv[0].startswith("-") or argv[0] in ("-h", "--help", "--version"):
        return None
    flag = argv[0].split("=", 1)[0]
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    owners = [name for name, p in sub.choices.items() if flag in p._option_string_actions]
    if not owners:
        return None
    given = [a for a in argv if a in sub.choices]
    if given:  # the command is there, after its flag: move it to the front
        cmd, rest = given[0], [a for a in argv if a != given[0]]
    else:
        cmd, rest = ("report" if "report" in owners else owners[0]), argv
    return (
        f"{flag} is an option of a command, not of qcar_sym itself: put it after the command, "
        f"e.g. 'python -m qcar_sym {cmd} {' '.join(rest)}' (commands taking {flag}: {', '.join(owners)})"
    )


def main(argv=None) -> int:
    """Run one command; returns the exit code (listed in ``python -m qcar_sym --help``).

    Only the package's own input errors (:class:`qcar_sym.errors.InputError`) and file
    errors become exit 2: any other exception is a bug and shows its traceback.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).
    """
    try:
        return _main(argv)
    except KeyboardInterrupt:
        sys.stderr.write("qcar_sym: interrupted\n")
        forget_unhandled_interrupt()
        return 130


def forget_unhandled_interrupt() -> None:
    """Make a handled Ctrl-C exit with 130, not by SIGINT.

    CPython marks a KeyboardInterrupt that propagates out of code run from a *string*
    (``eval``/``exec`` of text, as SymPy's ``sympify`` does while deriving) as unhandled,
    and keeps the mark even when the interrupt is caught further out; ``python -m`` then
    ends the process by re-raising SIGINT (exit -2 instead of 130, after our message).
    Running any string resets the mark, so this runs one (issue 21: the SIGINT test
    failed under load with a cold derivation cache).
    """
    eval("None")  # noqa: S307 (a fixed text: resets the interpreter's unhandled-interrupt mark)


def _main(argv) -> int:
    import warnings

    from ..errors import InputError
    from ..io import WriteError

    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    hint = _flag_before_command(parser, argv)
    if hint:
        return _fail(hint)
    args = parser.parse_args(_join_negative_values(argv) or ["report"])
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
    except InputError as exc:
        return _fail(str(exc.args[0] if exc.args else exc))
