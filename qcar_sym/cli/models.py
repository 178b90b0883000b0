"""``models``: the shipped vehicle models, one model's parameter table (``--json`` too), or a
model file checked (``models --check FILE``) or shown (``models FILE``)."""

from __future__ import annotations

import json

ORDER = 15
HELP = "the vehicle models, one model's parameter table, or a model file checked"
DESCRIPTION = (
    "List the vehicle models; with a NAME or a model FILE (TOML), its parameter table "
    "(meaning, unit, default, range, source); with --check FILE, the file checked and summarised."
)
EPILOG = "example: python -m qcar_sym models half --json (a file: models --check my-car.toml)"


def _listing(args) -> int:
    from ..models import get, names

    rows = [
        {
            "name": n,
            "title": get(n).title,
            "coordinates": list(get(n).coordinate_names),
            "parameters": len(get(n).parameters),
            "basis": get(n).basis,
        }
        for n in names()
    ]
    if args.json:
        print(json.dumps({"models": rows}, indent=2))
    else:
        for r in rows:
            print(f"{r['name']:<14} {len(r['coordinates'])} DOF  {r['title']}")
    return 0


def _summary(m) -> None:
    """``models --check FILE``: DOF, parameters, inputs, outputs, symbolic or numeric."""
    print(f"{m.name}: {m.title}")
    print(f"DOF: {len(m.coordinates)} ({', '.join(m.coordinate_names)})")
    print(f"parameters: {len(m.parameters)} ({', '.join(m.parameter_names)})")
    print(f"inputs: {', '.join(m.input_names) or 'none'}")
    print(f"outputs: {', '.join(m.output_names) or 'none'}")
    print(f"derivation: {'symbolic' if m.symbolic else 'numeric'}")


def run(args) -> int:
    """Run ``qcar_sym models``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    from qcar_sym.analysis.model_summary import parameter_table

    from ..models import load

    if args.name is None:
        return _listing(args)
    m = load(args.name)
    if args.check:
        _summary(m)
        return 0
    table = parameter_table(m)
    if args.json:
        out = {
            "name": m.name,
            "title": m.title,
            "basis": m.basis,
            "source": m.source,
            "coordinates": list(m.coordinate_names),
            "actuators": list(m.actuator_names),
            "roads": list(m.road_names),
            "outputs": [{"name": o.name, "meaning": o.meaning, "unit": o.unit} for o in m.outputs],
            "rms_outputs": list(m.rms_outputs),
            "parameters": table,
        }
        print(json.dumps(out, indent=2))
        return 0
    print(f"{m.name}: {m.title}")
    print(
        f"values: {m.basis}; coordinates: {', '.join(m.coordinate_names)}; inputs: {', '.join(m.input_names)}"
    )
    print(f"{'name':<6} {'default':>10} {'unit':<7} {'typical':<17} meaning (source)")
    for r in table:
        lo, hi = r["typical_range"]
        print(
            f"{r['name']:<6} {r['default']:>10g} {r['unit']:<7} {f'{lo:g}..{hi:g}':<17} {r['meaning']} ({r['source']})"
        )
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``models`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    from ..models import names

    p.add_argument(
        "name", nargs="?", metavar="NAME|FILE", help=f"a model name ({', '.join(names())}) or a model file"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--check",
        action="store_true",
        help="check the model file (units, formulas, energies) and summarise it",
    )
