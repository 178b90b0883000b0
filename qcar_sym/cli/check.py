"""``check``: check a formula of your own against the model's derivation.

Exit codes: 0 equal (proved), 1 different (a dimensionally inconsistent formula is different
and still prints its result), 2 bad input (one-line error), 3 agrees numerically but not
proven (no exact route: radicals).  ``--list`` lists the quantities.
The JSON keys are a public contract (docs/reference.md): add, never rename.
"""

from __future__ import annotations

import argparse
import json

from ..errors import InputError

ORDER = 60
HELP = "check a formula of your own against the model's derivation"
DESCRIPTION = (
    "Check a formula (a transfer function, an equation-of-motion residual, an entry of "
    "M, C, K or an RMS variance) against the symbolic derivation: exact equality, "
    "dimensions term by term, and a numeric check at seeded random parameter points. "
    "Exit 0 equal (proved), 1 different, 2 bad input, 3 agrees numerically but not proven."
)

EPILOG = """\
The formula is Python syntax: numbers, the names --list gives, s, pi, + - * / **,
parentheses and sqrt(...); write an equation as lhs - rhs, and put -- before a
formula that starts with '-'.  Decimals are read exactly as typed (0.1 is 1/10).
Equality is exact (a constant factor is reported, never accepted): rational functions
are evaluated in exact rational arithmetic at seeded random integer points, and the
Schwartz-Zippel error bound is printed; where no exact route applies (radicals such as
sqrt(2) or sqrt(k1/m1)) the verdict is "agrees numerically, not proven", exit 3.

example: python -m qcar_sym check --against zk/zr "k2*(k1 + cs*s)/(m1*m2*s**4 + (m1 + m2)*cs*s**3 + (k2*m1 + (m1 + m2)*k1)*s**2 + k2*cs*s + k2*k1)"
example: python -m qcar_sym check --json --against eom.zk "m1*zk_dd - (fa - k1*(zk - zp) - cs*(zk_d - zp_d))"
example: python -m qcar_sym check --list
"""


def _list_text(model) -> str:
    from qcar_sym.check.engine import KINDS, list_quantities

    rows = list_quantities(model)
    lines = [f"quantities of model {model.name!r}: {model.description}"]
    for kind, title in KINDS.items():
        group = [r for r in rows if r["kind"] == kind]
        if not group:
            continue
        lines += ["", f"{title} (names: {' '.join(group[0]['names'])})"]
        conventions = {r["convention"] for r in group}
        show = len(conventions) > 1
        if not show:
            lines.append(f"  {conventions.pop()}")
        width = max(len(r["key"]) for r in group)
        dwidth = max(len(r["dimension"]) for r in group) + 2
        for r in group:
            extra = f"; {r['convention']}" if show else ""
            dim = f"[{r['dimension']}]"
            lines.append(f"  {r['key']:<{width}}  {dim:<{dwidth}}  {r['meaning']}{extra}")
    return "\n".join(lines)


def run(args) -> int:
    """Run ``qcar_sym check``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    from qcar_sym.check.engine import check, get_model, list_quantities, verdict_text

    model = _file_model(args.model_file) if args.model_file else get_model(args.model)
    if args.list:
        if args.against is not None or args.expr is not None:
            raise InputError("--list takes no --against and no formula")
        if args.json:
            print(json.dumps(list_quantities(model), indent=2))
        else:
            print(_list_text(model))
        return 0
    if args.against is None:
        raise InputError("give --against QUANTITY and a formula, or --list for the quantities")
    if args.expr is None:
        raise InputError(f"give the formula to check against {args.against} (in quotes)")
    result = check(args.against, args.expr, model)
    print(json.dumps(result, indent=2) if args.json else verdict_text(result))
    return {True: 0, False: 1, None: 3}[result["equal"]]


def _file_model(path: str):
    """The check engine's source of the model of a TOML file (symbolic models only)."""
    from pathlib import Path

    from qcar_sym.check.engine import from_registry

    from ..models import load

    return from_registry(load(Path(path)).name)


def _model_names() -> tuple[str, ...]:
    """:func:`qcar_sym.check.engine.model_names` without importing SymPy (every command builds this
    parser; ``tests/test_cli.py`` checks that the two agree)."""
    from ..models import get, names

    return tuple(dict.fromkeys(["quarter", *(n for n in names() if get(n).symbolic)]))


def add_flags(p) -> None:
    """Add the flags of the ``check`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.add_argument("expr", nargs="?", metavar="EXPR", help="the formula, in quotes")
    p.add_argument(
        "--against", metavar="QUANTITY", help="quantity key from --list, e.g. zk/zr, eom.zk, M[1,1]"
    )
    one = p.add_mutually_exclusive_group()
    one.add_argument("--model", default="quarter", choices=_model_names(), help="model (default: quarter)")
    one.add_argument("--model-file", metavar="PATH", help="a TOML model file of your own (a symbolic model)")
    p.add_argument("--list", action="store_true", help="list the quantities of the model")
    p.add_argument("--json", action="store_true", help="print one JSON object")
