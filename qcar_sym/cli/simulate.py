"""``simulate``: closed-loop time simulation on a road, metrics as JSON (``--json``).

The JSON keys are a public contract (README): add, never rename.
"""

from __future__ import annotations

import json

from .common import MAX_SEED, add_car_options, car_from_args, check_finite, positive, seed_type

ORDER = 50


#: Largest accepted ``--duration * --fs`` (samples): about 20 s and 200 MB per million.
MAX_SAMPLES = 1_000_000
#: Smallest accepted ``--fs`` [Hz]: the Wk comfort weighting needs fs > 200 Hz.
MIN_FS = 200.0


def _plot(r, path) -> None:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..io import write_bytes_atomic

    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    panels = (
        ("displacement [m]", (("zr", r.zr), ("zk", r.x[:, 0]), ("zp", r.x[:, 1]))),
        ("acceleration [m/s^2]", (("zk''", r.outputs["body_acc"]), ("zp''", r.outputs["wheel_acc"]))),
        ("suspension travel [m]", (("zk - zp", r.outputs["suspension_travel"]),)),
        ("actuator force [N]", (("fa", r.fa),)),
    )
    try:
        for ax, (label, series) in zip(axes, panels, strict=True):
            for name, y in series:
                ax.plot(r.t, y, label=name, lw=0.8)
            ax.set_ylabel(label)
            ax.legend(loc="upper right", fontsize=8)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{r.controller} on {r.road}")
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=100)
    finally:
        plt.close(fig)
    write_bytes_atomic(path, buf.getvalue())


def _check_args(args) -> None:
    """Flag-only checks (before any work): sample budget, sample rate, plot file type."""
    from pathlib import Path

    if args.fs <= MIN_FS:
        raise ValueError(f"--fs = {args.fs:g} is out of range: --fs must be > {MIN_FS:g} Hz (Wk weighting)")
    n = args.duration * args.fs
    if n > MAX_SAMPLES:
        raise ValueError(
            f"--duration * --fs = {n:g} samples is out of range: must be <= {MAX_SAMPLES:g} "
            f"(e.g. --duration <= {MAX_SAMPLES / args.fs:g} s at --fs {args.fs:g})"
        )
    if args.plot is not None and Path(args.plot).suffix.lower() != ".png":
        raise ValueError(f"--plot {args.plot!r} is not a .png file: --plot must end in .png (PNG only)")


def run(args) -> int:
    from ..baselines import CONTROLLERS, make_controller
    from ..metrics import summary
    from ..road_inputs import road_profile
    from ..simulate import simulate

    _check_args(args)
    car = car_from_args(args)
    if args.controller not in CONTROLLERS:
        raise ValueError(
            f"controller {args.controller!r} is unknown: controller must be one of {', '.join(CONTROLLERS)}"
        )
    import numpy as np

    _, zr, speed = road_profile(
        args.road, args.duration, args.fs, args.speed, np.random.default_rng(args.seed)
    )
    ctrl = make_controller(args.controller, car)
    r = simulate(car, zr, args.fs, ctrl)
    r.controller, r.road = args.controller, args.road
    m = summary(r)
    check_finite(m, "metrics")
    if args.plot:
        _plot(r, args.plot)
    if args.json:
        out = {
            "metrics": m,
            "road": args.road,
            "controller": args.controller,
            "speed_m_s": speed,
            "duration_s": args.duration,
            "fs_Hz": args.fs,
            "seed": args.seed,
            "parameters": car.as_dict(),
        }
        print(json.dumps(out, indent=2))
    else:
        print(f"{args.controller} on {args.road} (V = {speed:g} m/s, {args.duration:g} s at {args.fs:g} Hz)")
        for k, v in m.items():
            print(f"  {k:28s} {v:.6g}" if isinstance(v, float) else f"  {k:28s} {v}")
    return 0


_positive = positive("value", "")  # kept for importers


def register(sub) -> None:
    p = sub.add_parser(
        "simulate",
        help="closed-loop simulation on a road (passive, fuzzy, skyhook, LQR)",
        description=(
            "Closed-loop time simulation of the quarter car on a road (bump: half-sine 0.05 m x 2 m; "
            "step: 0.05 m; sine: 0.01 m sweep 0.5-20 Hz; iso8608:A..H random road), controller sampled "
            "at --fs with zero-order hold, plant stepped exactly (matrix exponential)."
        ),
        epilog="example: python -m qcar_sym simulate --road bump --controller fuzzy --json",
    )
    p.add_argument("--road", required=True, help="bump | step | sine | iso8608:A..H")
    p.add_argument(
        "--controller", default="passive", help="passive | fuzzy | skyhook | lqr (default passive)"
    )
    p.add_argument(
        "--speed",
        type=positive("speed", "m/s"),
        default=None,
        help="speed V [m/s] > 0 (default 10, iso8608 20)",
    )
    p.add_argument(
        "--duration",
        type=positive("duration", "s"),
        default=10.0,
        help=f"duration [s] > 0 (default 10); duration * fs <= {MAX_SAMPLES:g} samples",
    )
    p.add_argument(
        "--fs",
        type=positive("fs", "Hz"),
        default=1000.0,
        help=f"controller sample rate [Hz] > {MIN_FS:g} (default 1000)",
    )
    p.add_argument(
        "--seed", type=seed_type, default=0, help=f"seed of the random road, 0..{MAX_SEED} (default 0)"
    )
    p.add_argument("--json", action="store_true", help='print one JSON object {"metrics": {...}, ...}')
    p.add_argument("--plot", metavar="FILE.png", help="save the responses as a PNG (path must end in .png)")
    add_car_options(p)
    p.set_defaults(func=run)
