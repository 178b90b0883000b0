"""``simulate``: closed-loop time simulation on a road, metrics as JSON (``--json``).

The JSON keys are a public contract (README): add, never rename.
"""

from __future__ import annotations

import json

from .common import add_car_options, car_from_args

ORDER = 50


def _plot(r, path) -> None:
    import os
    import tempfile
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    panels = (
        ("displacement [m]", (("zr", r.zr), ("zk", r.x[:, 0]), ("zp", r.x[:, 1]))),
        ("acceleration [m/s^2]", (("zk''", r.outputs["body_acc"]), ("zp''", r.outputs["wheel_acc"]))),
        ("suspension travel [m]", (("zk - zp", r.outputs["suspension_travel"]),)),
        ("actuator force [N]", (("fa", r.fa),)),
    )
    for ax, (label, series) in zip(axes, panels, strict=True):
        for name, y in series:
            ax.plot(r.t, y, label=name, lw=0.8)
        ax.set_ylabel(label)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{r.controller} on {r.road}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".png")
    os.close(fd)
    try:
        fig.savefig(tmp, format="png", dpi=100)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)


def run(args) -> int:
    from ..baselines import CONTROLLERS, make_controller
    from ..metrics import summary
    from ..road_inputs import road_profile
    from ..simulate import simulate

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


def _positive(text):
    import argparse
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid float value: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be > 0 and finite, got {text!r}")
    return v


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
    p.add_argument("--speed", type=_positive, default=None, help="speed V [m/s] (default 10, iso8608 20)")
    p.add_argument("--duration", type=_positive, default=10.0, help="duration [s] (default 10)")
    p.add_argument("--fs", type=_positive, default=1000.0, help="controller sample rate [Hz] (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random road (default 0)")
    p.add_argument("--json", action="store_true", help='print one JSON object {"metrics": {...}, ...}')
    p.add_argument("--plot", metavar="FILE.png", help="save the responses as a PNG")
    add_car_options(p)
    p.set_defaults(func=run)
