"""``sweep``: many designs x road seeds of any model in the closed loop, as JSON or CSV.

The JSON rows and the CSV columns are a public contract (docs/reference.md): add, never rename.
"""

from __future__ import annotations

import json
import sys

from ..errors import InputError
from ._model_options import _model_name, _param, check_repeated, model_file, name_range
from .common import MAX_SEED, check_finite, check_writable, int_in_range
from .simulate import add_sampling_options, check_sampling

ORDER = 55
HELP = "closed loop over many designs and road seeds (local cores or a dask cluster)"
DESCRIPTION = (
    "Run every design (a Latin hypercube or a grid over the --vary ranges, the other "
    "parameters the model's defaults or --param) on road seeds 0..K-1 in the closed loop, "
    "in chunks of simulations on local processes or a dask.distributed cluster; print one "
    "row per simulation (CSV, or --json), or write them to --out chunk by chunk."
)
EPILOG = (
    "example: python -m qcar_sym sweep --vary cs=1000:2500 --vary k1=8000:12000 --designs 8 "
    "--seeds 4 --road iso8608:C --controller fuzzy --out sweep.csv"
)

#: Largest number of simulations of one sweep (designs x seeds; grid: N^d x seeds).
MAX_SIMULATIONS = 1_000_000
MAX_DESIGNS = 100_000
MAX_SEEDS = 10_000


def _progress(done, total, width=30):
    """A one-line bar on stderr: simulations done of the total."""
    k = int(width * done / total)
    sys.stderr.write(f"\rsweep: [{'#' * k}{'.' * (width - k)}] {done}/{total} simulations")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def _check_args(args) -> None:
    check_sampling(args)
    check_repeated(args)
    names = [n for n, _ in args.vary]
    designs = args.designs ** len(names) if args.sampling == "grid" else args.designs
    if designs * args.seeds > MAX_SIMULATIONS:
        what = f"--designs^{len(names)}" if args.sampling == "grid" else "--designs"
        raise InputError(
            f"{what} x --seeds = {designs * args.seeds:g} simulations is out of range: must be <= {MAX_SIMULATIONS:g}"
        )
    if args.out is not None and not str(args.out).lower().endswith(".csv"):
        raise InputError(f"--out {args.out!r} is not a .csv file: --out must end in .csv")
    if args.out is not None:
        check_writable(args.out, make_folders=False)  # before the model is built and the workers start
    if args.scheduler is not None and "://" not in args.scheduler:
        raise InputError(f"--scheduler {args.scheduler!r} is not an address: expected tcp://HOST:PORT")


def run(args) -> int:
    """Run ``qcar_sym sweep``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    _check_args(args)  # flags first: an error costs no import and no work
    from qcar_sym.control.baselines import CONTROLLERS
    from qcar_sym.simulation.sweep import sweep

    from ..models import get

    if args.controller not in CONTROLLERS:
        raise InputError(
            f"controller {args.controller!r} is unknown: --controller must be one of {', '.join(CONTROLLERS)}"
        )
    model = get(args.model or "quarter")
    for name, _ in [*args.vary, *args.param]:
        if name not in model.parameter_names:
            raise InputError(
                f"unknown parameter {name!r} of model {model.name!r}; known: {', '.join(model.parameter_names)}"
            )
    fixed = dict(args.param)
    for name, _ in args.vary:
        if name in fixed:
            raise InputError(f"--vary {name} and --param {name}: a parameter is either varied or fixed")
    progress = _progress if (args.progress or sys.stderr.isatty()) else None
    try:
        table = sweep(
            model,
            dict(args.vary),
            args.designs,
            args.sampling,
            args.sampling_seed,
            args.seeds,
            fixed,
            args.road,
            args.controller,
            args.speed,
            args.duration,
            args.fs,
            args.tracks,
            scheduler=args.scheduler,
            scheduler_timeout=args.scheduler_timeout,
            workers=args.workers,
            chunk=args.chunk,
            out=args.out,
            on_chunk=progress,
        )
    except KeyboardInterrupt:
        # one line (after the progress bar's line, if one was drawn)
        lead = "\n" if progress is not None else ""
        tail = ": the finished chunks are in --out" if args.out else ""
        sys.stderr.write(f"{lead}qcar_sym: interrupted{tail}\n")
        return 130
    rows = table.rows()
    check_finite([r["metrics"] for r in rows], "metrics")
    if args.json:
        print(json.dumps({"rows": rows}, indent=2))
    elif args.out is None:
        sys.stdout.write(table.to_csv())
    else:
        print(
            f"{len(rows)} rows ({len(set(table['design'].tolist()))} designs x {args.seeds} seeds) in {args.out}"
        )
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``sweep`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    from ..models import names

    _add_design_arguments(p, names())
    _add_road_arguments(p)
    _add_run_arguments(p)


def _add_design_arguments(p, models) -> None:
    """The model, the varied parameters and their sampling, the road seeds, fixed parameters."""
    one = p.add_mutually_exclusive_group()
    one.add_argument(
        "--model",
        type=_model_name,
        default=None,
        metavar="NAME",
        help=f"{' | '.join(models)} (default quarter)",
    )
    one.add_argument(
        "--model-file", dest="model", type=model_file, metavar="PATH", help="a TOML model file of your own"
    )
    p.add_argument(
        "--vary",
        type=name_range,
        action="append",
        required=True,
        metavar="NAME=LO:HI",
        help="a parameter and its range (SI; repeatable)",
    )
    p.add_argument(
        "--designs",
        type=int_in_range(1, MAX_DESIGNS, "--designs"),
        required=True,
        metavar="N",
        help=f"lhs: N designs; grid: N points per varied parameter (1..{MAX_DESIGNS})",
    )
    p.add_argument(
        "--sampling",
        type=str.lower,
        choices=("lhs", "grid"),
        default="lhs",
        help="lhs | grid, any case (default lhs)",
    )
    p.add_argument(
        "--sampling-seed",
        type=int_in_range(0, MAX_SEED, "--sampling-seed"),
        default=0,
        metavar="S",
        help=f"seed of the Latin hypercube, 0..{MAX_SEED} (default 0)",
    )
    p.add_argument(
        "--seeds",
        type=int_in_range(1, MAX_SEEDS, "--seeds"),
        default=1,
        metavar="K",
        help=f"every design runs on road seeds 0..K-1, K in 1..{MAX_SEEDS} (default 1)",
    )
    p.add_argument(
        "--param",
        type=_param,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="fix a parameter of the model (SI; repeatable)",
    )


def _add_road_arguments(p) -> None:
    """The road, the controller and the time grid of every simulation."""
    p.add_argument("--road", required=True, help="bump | step | sine | iso8608:A..H")
    p.add_argument("--controller", required=True, help="passive | fuzzy | skyhook | lqr")
    add_sampling_options(p, "--")
    p.add_argument(
        "--tracks",
        type=str.lower,
        choices=("independent", "correlated"),
        default="independent",
        help="full car: left/right roads independent or one profile, any case (default independent)",
    )


def _add_run_arguments(p) -> None:
    """Where and how the chunks run, and what is printed or written."""
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on a dask.distributed cluster, e.g. tcp://10.0.0.5:8786"
    )
    p.add_argument(
        "--scheduler-timeout",
        type=_timeout,
        default=10.0,
        metavar="S",
        help="total time [s] to connect to --scheduler and finish its handshake, 0 < S <= 3600 (default 10)",
    )
    p.add_argument(
        "--workers",
        type=int_in_range(1, 1024, "--workers"),
        default=None,
        help="local processes, 1..1024 (default: the number of cores; 1 = this process)",
    )
    p.add_argument(
        "--chunk",
        type=int_in_range(1, 100_000, "--chunk"),
        default=64,
        help="simulations per task (one batch), 1..100000 (default 64)",
    )
    p.add_argument(
        "--out",
        metavar="FILE.csv",
        help="write the rows to a CSV file (chunk by chunk to a temporary file beside it, renamed at the end)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help='print {"rows": [{"design", "seed", "parameters", "metrics"}, ...]}',
    )
    p.add_argument(
        "--progress", action="store_true", help="progress bar on stderr even when it is not a terminal"
    )


def _timeout(text):
    import argparse
    import math

    from .common import ascii_float

    try:
        v = ascii_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--scheduler-timeout: invalid number {text!r}") from None
    if not (math.isfinite(v) and 0 < v <= 3600):
        raise argparse.ArgumentTypeError(
            f"--scheduler-timeout = {text} is out of range: must be > 0 and <= 3600 s"
        )
    return v
