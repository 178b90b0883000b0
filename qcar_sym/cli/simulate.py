"""``simulate``: closed-loop time simulation on a road, metrics as JSON (``--json``).

Every model runs through :mod:`qcar_sym.simulation.model_simulate`; ``--json`` prints one
object per model whose keys do not depend on the other flags (``--model quarter``, ``--ct``,
``--param`` change values, never keys; :func:`_metrics`).  The JSON keys are a public contract
(docs/reference.md): add, never rename.
"""

from __future__ import annotations

import json
import math
from contextlib import contextmanager

from ..errors import InputError, NotFinite
from ._model_commands import add_simulate_options
from ._model_options import uses_model_path, vehicle_from_args
from .common import (
    MAX_SEED,
    add_car_options,
    car_from_args,
    check_evaluable,
    check_writable,
    out_of_model_range,
    positive,
    seed_type,
    vehicle_out_of_range,
)

ORDER = 50
HELP = "closed-loop simulation on a road (passive, fuzzy, skyhook, LQR)"
DESCRIPTION = (
    "Closed-loop time simulation of a model (default the quarter car) on a road (bump: half-sine 0.05 m x 2 m; "
    "step: 0.05 m; sine: 0.01 m sweep 0.5-20 Hz; iso8608:A..H random road), controller sampled "
    "at --fs with zero-order hold, plant stepped exactly (matrix exponential)."
)
EPILOG = "example: python -m qcar_sym simulate --road bump --controller fuzzy --json"


#: Largest accepted ``--duration * --fs`` (samples): about 20 s and 200 MB per million.
MAX_SAMPLES = 1_000_000
#: A road whose largest elevation in the window is at most this [m] counts as flat (an error).
FLAT_ROAD = 1e-12
#: Smallest accepted ``--fs`` [Hz]: the Wk comfort weighting needs fs > 200 Hz.
MIN_FS = 200.0


#: Output kinds drawn by ``--plot``, in panel order (the tyre outputs are in ``--json``).
PLOT_KINDS = ("displacement", "acceleration", "travel")


def _short(meaning: str) -> str:
    """A legend's text: the meaning without its parenthesised remarks."""
    import re

    return re.sub(r"\s*\([^)]*\)", "", meaning)


def _panels(r) -> list[tuple[str, list[tuple[str, object]]]]:
    """``(y label, [(legend label, samples), ...])`` per panel of :func:`_figure`.

    One group per output kind and unit (the road elevations join the displacements in m);
    a group splits where a signal's peak is under a tenth of its panel's largest, so that
    each panel is scaled to what it shows (a body's +/-3 m/s^2 beside a wheel's +/-150);
    a signal under 1e-9 of its group's largest (rounding noise) stays with the largest."""
    import numpy as np

    model = r.vehicle.model
    groups: dict[tuple[str, str], list] = {}
    for i, road in enumerate(model.roads):
        groups.setdefault(("displacement", "m"), []).append((f"road {road.name}", r.r[:, i]))
    for o in model.outputs:
        if o.kind in PLOT_KINDS:
            groups.setdefault((o.kind, o.unit), []).append(
                (f"{_short(o.meaning)} ({o.name})", r.outputs[o.name])
            )
    forces = [(f"{_short(a.meaning)} ({a.name})", r.u[:, i]) for i, a in enumerate(model.actuators)]
    panels = []
    for (kind, unit), series in [*groups.items(), *([(("force", "N"), forces)] if forces else [])]:
        peaks = [float(np.max(np.abs(y), initial=0.0)) for _, y in series]
        order = sorted(range(len(series)), key=lambda k: -peaks[k])
        split: list[list[int]] = []
        for k in order:
            if split and peaks[k] <= 1e-9 * peaks[order[0]]:  # rounding noise: drawn as the zero it is
                split[0].append(k)
            elif split and peaks[k] >= peaks[split[-1][0]] / 10:
                split[-1].append(k)
            else:
                split.append([k])
        for members in sorted(split, key=min):
            chosen = [series[k] for k in sorted(members)]
            panels.append((f"{kind}\n[{unit}]", chosen))
    return panels


def _figure(r):
    """The responses of one run of any model (a
    :class:`~qcar_sym.simulation.model_simulate.ModelResponse`): road elevations and
    displacements, accelerations, travels and actuator forces, panels as :func:`_panels`
    groups them; labelled axes with units, legends beside the axes, a title."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = _panels(r)
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.2 * len(panels)), sharex=True, squeeze=False)
    for ax, (label, series) in zip(axes[:, 0], panels, strict=True):
        for name, y in series:
            ax.plot(r.t, y, label=name, lw=0.8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    axes[-1, 0].set_xlabel("time t [s]")
    fig.suptitle(f"{r.vehicle.model.title}: {r.controller} controller on the {r.road} road")
    fig.tight_layout()
    return fig


def _plot(r, path) -> None:
    import io

    import matplotlib.pyplot as plt

    from ..io import write_bytes_atomic

    fig = _figure(r)
    try:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=100)
    finally:
        plt.close(fig)
    write_bytes_atomic(path, buf.getvalue())


def _road_name(text: str) -> str:
    """``--road`` in canonical case (``BUMP`` -> ``bump``, ``ISO8608:c`` -> ``iso8608:C``)."""
    kind, sep, cls = text.strip().partition(":")
    return kind.lower() + (sep + cls.strip().upper() if sep else "")


def check_sampling(args) -> None:
    """``--fs`` above the Wk limit and ``--duration * --fs`` within the sample budget
    (``simulate`` and ``sweep``).

    Parameters
    ----------
    args : argparse.Namespace
    """
    if args.fs <= MIN_FS:
        raise InputError(f"--fs = {args.fs:g} is out of range: --fs must be > {MIN_FS:g} Hz (Wk weighting)")
    n = args.duration * args.fs
    if n > MAX_SAMPLES:
        raise InputError(
            f"--duration * --fs = {n:g} samples is out of range: must be <= {MAX_SAMPLES:g} "
            f"(e.g. --duration <= {MAX_SAMPLES / args.fs:g} s at --fs {args.fs:g})"
        )


def add_sampling_options(p, prefix: str = "") -> None:
    """``--speed``, ``--duration`` and ``--fs`` (``simulate`` and ``sweep``).

    Parameters
    ----------
    p : argparse.ArgumentParser
    prefix : str
        Put before the flag's name in its range error (``"--"``: ``--speed = ...``).
    """
    for flag, unit, default, text in (
        ("speed", "m/s", None, "speed V [m/s] > 0 (default 10, iso8608 20)"),
        ("duration", "s", 10.0, f"duration [s] > 0 (default 10); duration * fs <= {MAX_SAMPLES:g} samples"),
        ("fs", "Hz", 1000.0, f"controller sample rate [Hz] > {MIN_FS:g} (default 1000)"),
    ):
        p.add_argument(f"--{flag}", type=positive(prefix + flag, unit), default=default, help=text)


def _check_args(args) -> None:
    """Flag-only checks (before any work): sample budget, sample rate, plot file type and
    that the plot file can be written."""
    from pathlib import Path

    check_sampling(args)
    if args.plot is not None and Path(args.plot).suffix.lower() != ".png":
        raise InputError(f"--plot {args.plot!r} is not a .png file: --plot must end in .png (PNG only)")
    if args.plot is not None:
        check_writable(args.plot, make_folders=False)


def _check_road_content(spec: str, zr, duration: float, fs: float, speed: float) -> None:
    """Refuse a window in which the road never leaves zr = 0 (every metric would be 0)."""
    import numpy as np

    from qcar_sym.road.profiles import BUMP, STEP
    from qcar_sym.road.psd import ISO8608_BAND

    peak = float(np.max(np.abs(zr)))
    if peak > FLAT_ROAD:
        return
    kind = "iso8608" if spec.startswith("iso8608") else spec
    if kind == "bump":
        why = (
            f"the bump starts at {BUMP['start']:g} s and lasts {BUMP['length']:g} m / V = "
            f"{BUMP['length'] / speed:.3g} s; it must start inside --duration and last more than "
            f"one sample (1/fs = {1 / fs:.3g} s)"
        )
    elif kind == "step":
        why = f"the step comes at {STEP['start']:g} s; --duration must be longer"
    elif ISO8608_BAND[0] * speed >= fs / 2:  # no duration helps: the whole band is above fs/2
        raise InputError(
            f"--speed = {speed:g} m/s is out of range for --road {spec}: the ISO 8608 band starts at "
            f"{ISO8608_BAND[0] * speed:.3g} Hz, above fs/2 = {fs / 2:g} Hz; --speed must be < "
            f"{fs / 2 / ISO8608_BAND[0]:.4g} m/s at --fs {fs:g}"
        )
    else:
        lo, hi = (b * speed for b in ISO8608_BAND)
        why = (
            f"at V = {speed:g} m/s the ISO 8608 band is {lo:.3g}-{hi:.3g} Hz; it must contain a multiple "
            f"of 1/duration = {1 / duration:.3g} Hz below fs/2 = {fs / 2:g} Hz (e.g. --duration >= "
            f"{1 / min(hi, fs / 2):.3g} s)"
        )
    raise InputError(
        f"--road {spec}: the road is flat (zr = 0) in the simulated window (max |zr| = {peak:.3g} m "
        f"<= {FLAT_ROAD:g} m): {why}"
    )


def _quarter_car(vehicle):
    """The :class:`~qcar_sym.models.params.QuarterCar` of a quarter-model design (its range errors)."""
    from qcar_sym.models.params import PARAMETERS, QuarterCar

    d = vehicle.as_dict()
    return QuarterCar.from_mapping({n: d[n] for n in PARAMETERS})


def _range_error(vehicle, what: str) -> InputError:
    if vehicle.model.name == "quarter":
        return out_of_model_range(_quarter_car(vehicle), what)
    return vehicle_out_of_range(vehicle, what)


#: Largest |pole| / fs the exact-discretisation stepper resolves: beyond it the travel of a
#: quarter car with m1 -> 0 leaves the trend m1 = 1e-1 .. 1e-5 (issue 21 S4; measured: 2 % off
#: at |p|/fs = 1.6e6, m1 = 1e-6; a factor 1.7 at 1.6e7, m1 = 1e-7).
MAX_POLE_TIMES_DT = 2e5


def _check_resolved(vehicle, fs: float) -> None:
    """Refuse a design whose fastest pole the stepper does not resolve at ``--fs`` (|p| / fs
    above :data:`MAX_POLE_TIMES_DT`): the error names the parameter farthest from its default."""
    import numpy as np

    from qcar_sym.analysis.lti import linear_model

    with _in_range(vehicle, "the poles are"):
        fastest = float(np.max(np.abs(linear_model(vehicle).poles)))
    if fastest / fs > MAX_POLE_TIMES_DT:
        raise vehicle_out_of_range(
            vehicle,
            "",
            f"the fastest pole, {fastest:.3g} rad/s, is beyond what the stepper resolves at --fs {fs:g} "
            f"(|p|/fs must be <= {MAX_POLE_TIMES_DT:g})",
        )


@contextmanager
def _in_range(vehicle, what: str):
    """Float overflow, linear-algebra failures and :class:`~qcar_sym.errors.NotFinite` (the LQR
    weights at ``--m1 1e300``) in the closed loop -> :func:`_range_error`; anything else is a bug."""
    import numpy as np

    try:
        with np.errstate(all="ignore"):
            yield
    except (OverflowError, FloatingPointError, np.linalg.LinAlgError, NotFinite) as exc:
        raise _range_error(vehicle, what) from exc


def _metrics(resp) -> dict:
    """``simulate --json`` metrics: the summary keys (``null`` where they do not apply), then
    ``<output>_rms``/``_peak`` of every output and each force."""
    from qcar_sym.analysis.metrics import SUMMARY_KEYS
    from qcar_sym.simulation.model_simulate import summary_applies

    base = resp.summary() if summary_applies(resp.vehicle.model) else dict.fromkeys(SUMMARY_KEYS)
    return {**base, **resp.metrics()}


def _simulate(args, vehicle):
    """The closed loop the flags ask for (the road checked for content first)."""
    from qcar_sym.simulation.model_simulate import road_signals, simulate_model

    with _in_range(vehicle, "the closed loop is"):
        _, r, speed = road_signals(
            vehicle, args.road, args.duration, args.fs, args.speed, args.seed, args.tracks
        )
        _check_road_content(args.road, r, args.duration, args.fs, speed)
        resp = simulate_model(vehicle, r, args.fs, args.controller)
    resp.road, resp.speed = args.road, speed
    return resp


def run(args) -> int:
    """``simulate``: one closed loop through the model family, one JSON shape per model.

    Parameters
    ----------
    args : argparse.Namespace
    """
    _check_args(args)  # flags first: an error costs no import and no work
    from qcar_sym.control.baselines import CONTROLLERS

    if args.controller not in CONTROLLERS:
        raise InputError(
            f"--controller {args.controller!r} is unknown: --controller must be one of "
            f"{', '.join(CONTROLLERS)} (any case)"
        )
    if args.params is not None and not uses_model_path(args):
        car_from_args(args)  # the paper's car file gives all of m1 .. k2, as for analyse and report
    vehicle = vehicle_from_args(args)
    if vehicle.model.name == "quarter":
        check_evaluable(_quarter_car(vehicle))
    resp = _simulate(args, vehicle)  # the controller's own refusals (LQR) first
    _check_resolved(vehicle, args.fs)
    m = _metrics(resp)
    if not all(v is None or isinstance(v, str) or math.isfinite(v) for v in m.values()):
        raise _range_error(vehicle, "the simulated response is")
    lost = [
        k[:-4] for k, v in m.items() if k.endswith("_rms") and v == 0 and (m.get(k[:-4] + "_peak") or 0) > 0
    ]
    if lost:  # a signal whose squares underflow: its RMS would be a silent 0.0
        raise vehicle_out_of_range(
            vehicle, "", f"the RMS of {lost[0]} underflows floating point (its squares)"
        )
    if args.plot:
        _plot(resp, args.plot)
    out = {
        "model": vehicle.model.name,
        "metrics": m,
        "road": args.road,
        "controller": args.controller,
        "speed_m_s": resp.speed,
        "duration_s": args.duration,
        "fs_Hz": args.fs,
        "seed": args.seed,
        "tracks": args.tracks,
        "parameters": vehicle.as_dict(),
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(
        f"model {out['model']}: {args.controller} on {args.road} (V = {resp.speed:g} m/s, "
        f"{args.duration:g} s at {args.fs:g} Hz)"
    )
    for k, v in m.items():
        if v is not None:
            print(f"  {k:32s} {v:.6g}" if isinstance(v, float) else f"  {k:32s} {v}")
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``simulate`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument(
        "--road",
        required=True,
        type=_road_name,
        help="bump | step | sine | iso8608:A..H (any case); a window in which the road stays flat "
        "(e.g. --duration before the bump) is an error",
    )
    p.add_argument(
        "--controller",
        default="passive",
        type=lambda text: text.strip().lower(),
        help="passive | fuzzy | skyhook | lqr, any case (default passive)",
    )
    add_sampling_options(p)
    p.add_argument(
        "--seed", type=seed_type, default=0, help=f"seed of the random road, 0..{MAX_SEED} (default 0)"
    )
    p.add_argument("--json", action="store_true", help='print one JSON object {"metrics": {...}, ...}')
    p.add_argument("--plot", metavar="FILE.png", help="save the responses as a PNG (path must end in .png)")
    add_car_options(p)
    add_simulate_options(p)
