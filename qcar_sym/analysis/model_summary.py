"""JSON-ready analysis of any model (``analyse --model NAME --json``) and its parameter table.

The keys are a public contract (docs/reference.md): for every model the keys the quarter car's
``analyse --json`` gives, plus ``model``, ``damping_ratios_per_pole`` (aligned with
``poles``, as python-control's ``damp``), ``transfer_function_method`` and, in ``rms``,
``infinite`` (output -> reason) for responses with no stationary variance.
"""

from __future__ import annotations

import numpy as np

from qcar_sym.models import get as get_model
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.vehicle import Vehicle

from .lti import linear_model
from .road_rms import rms as road_rms
from .stability import verdict

__all__ = ["analyse_model", "format_polynomial", "parameter_table", "report_text", "summary_text"]


def _json_key(name: str, unit: str) -> str:
    """Output name with its unit, as the quarter car's JSON spells it: ``body_acc_m_s2``."""
    suffix = {"1": "", "m/s^2": "_m_s2", "m": "_m", "rad/s^2": "_rad_s2", "rad": "_rad", "N": "_N"}
    return name + suffix.get(unit, "_" + unit.replace("/", "_").replace("^", "").replace(" ", "_"))


def parameter_table(model) -> list[dict]:
    """Rows of the model's parameter table (``models NAME --json``).

    Parameters
    ----------
    model : str or Model

    Examples
    --------
    >>> from qcar_sym.analysis.model_summary import parameter_table
    >>> row = parameter_table("half")[0]
    >>> row["name"], row["unit"], row["default"]
    ('ms', 'kg', 800.0)
    """
    m = get_model(model)
    return [
        {
            "name": p.name,
            "meaning": p.meaning,
            "unit": p.unit,
            "latex": p.latex,
            "default": p.default,
            "typical_range": list(p.typical),
            "allowed": p.range_text(),
            "source": p.source,
        }
        for p in m.parameters
    ]


def analyse_model(
    vehicle: Vehicle, q: float | None = None, speed: float = 40.0, tracks: str = "independent"
) -> dict:
    """Analysis of one design of any model as a JSON-ready dict (SI units, rad/s).

    ``q`` [m^2/s] and ``speed`` [m/s] set the random road of ``rms`` (none if ``q`` is
    None or the car has no damping).  Transfer functions are every coordinate from every
    input, keyed ``"output/input"``.

    Parameters
    ----------
    vehicle : Vehicle
    q : float, optional
        White road-velocity intensity [m^2/s].
    speed : float
        Forward speed [m/s].
    tracks : str
        ``"independent"`` or ``"correlated"`` left and right tracks.

    Examples
    --------
    >>> from qcar_sym.analysis.model_summary import analyse_model
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> out = analyse_model(Vehicle.default("half"), q=8.0e-4, speed=20.0)
    >>> out["model"], out["controllable"], sorted(out["rms"]["exact"])[:2]
    ('half', True, ['body_acc_m_s2', 'pitch_acc_rad_s2'])
    """
    m = vehicle.model
    lm = linear_model(vehicle)
    n2 = 2 * len(m.coordinates)
    keys = [f"{o}/{i}" for o in m.coordinate_names for i in m.input_names]
    tfs = lm.transfer_functions(keys)
    poles = lm.poles
    damping = lm.damping
    rc, ro = lm.controllability_rank(), lm.observability_rank()
    stable, why = verdict(lm)
    out = {
        "model": m.name,
        "parameters": vehicle.as_dict(),
        "transfer_functions": {k: {"num": n.tolist(), "den": d.tolist()} for k, (n, d) in tfs.items()},
        "transfer_function_method": "symbolic" if m.symbolic else "numeric",
        "characteristic_polynomial": np.asarray(lm.characteristic_polynomial()).tolist(),
        "natural_frequencies_rad_s": lm.natural_frequencies.tolist(),
        "mode_shapes": lm.mode_shapes.tolist(),
        "poles": [{"re": float(p.real), "im": float(p.imag)} for p in poles],
        "damping_ratios": [r.zeta for r in damping],
        "damped_frequencies_rad_s": [r.wd for r in damping],
        "damping_ratios_per_pole": [p.zeta for p in lm.damping_per_pole],
        "asymptotically_stable": stable,
        "asymptotically_stable_reason": why,
        "controllable": rc == n2,
        "observable": ro == n2,
        "controllability": {
            "input": ", ".join(m.actuator_names),
            "inputs": list(m.actuator_names),
            "rank": rc,
            "states": n2,
        },
        "observability": {
            "output": ", ".join(m.observe_from),
            "outputs": list(m.observe_from),
            "rank": ro,
            "states": n2,
        },
        "rms": None,
    }
    if q is not None and stable:
        values = road_rms(vehicle, q, speed, tracks)
        out["rms"] = {
            "exact": {_json_key(k, r.unit): r.value for k, r in values.items()},
            "infinite": {_json_key(k, r.unit): r.reason for k, r in values.items() if not r.finite},
            "tracks": tracks,
        }
    return out


def format_polynomial(coeffs, var: str = "s") -> str:
    """``[a, b, c]`` -> ``"a s^2 + b s + c"`` with 6 significant digits, zeros dropped.

    Parameters
    ----------
    coeffs : sequence of float
        Coefficients, descending powers.
    var : str
        Name of the variable.

    Examples
    --------
    >>> format_polynomial([6600.0, 0.0, -2.0, 1.8e9])
    '6600 s^3 - 2 s + 1.8e+09'
    """
    n, text = len(coeffs) - 1, ""
    for i, c in enumerate(coeffs):
        if c == 0:
            continue
        p = n - i
        mono = "" if p == 0 else (f" {var}" if p == 1 else f" {var}^{p}")
        sign = (" - " if c < 0 else " + ") if text else ("-" if c < 0 else "")
        text += f"{sign}{abs(c):.6g}{mono}"
    return text or "0"


def _parameter_lines(m, values: dict, report: bool) -> list[str]:
    """The parameter table: name, meaning, value, unit.  ``report``: the columns of ``report``
    (unset optional effects left out); else columns fitted and ``(default x)`` where changed."""
    wn, wm = (
        (3, 32)
        if report
        else (max(len(p.name) for p in m.parameters), max(len(p.meaning) for p in m.parameters))
    )
    lines = []
    for p in m.parameters:
        value = values[p.name]
        if report and p.default == 0 and value == 0:
            continue
        note = f"  (default {p.default:.6g})" if not report and value != p.default else ""
        lines.append(f"  {p.name:<{wn}} {p.meaning:<{wm}} {value:>12.6g} {p.unit}{note}")
    return lines


def _frequency_lines(w) -> list[str]:
    return ["Undamped natural frequencies eig(K, M):"] + [
        f"  w{i + 1} = {wi:.4f} rad/s  ({wi / 6.283185307179586:.4f} Hz)" for i, wi in enumerate(w)
    ]


def _pole_lines(poles) -> list[str]:
    return ["Poles (eigenvalues of A):"] + [f"  {p.real:+.4f} {p.imag:+.4f}j rad/s" for p in poles]


def _tf_lines(m, tfs: dict) -> list[str]:
    """Road inputs first, then actuators, over the shared denominator D(s).  More than 16:
    those from the road inputs to the observed coordinates, and where the others are."""
    roads = [i for i in m.input_names if i not in m.actuator_names]
    keys = [f"{o}/{i}" for i in (*roads, *m.actuator_names) for o in m.coordinate_names]
    keys = keys if len(keys) <= 16 else [f"{o}/{i}" for i in roads for o in m.observe_from]
    poly = {k: (format_polynomial(tfs[k]["num"]), format_polynomial(tfs[k]["den"])) for k in keys}
    shared = len({d for _, d in poly.values()}) == 1  # one D(s) for every model of the family
    lines = [f"Transfer functions {'N(s) / D(s) ' if shared else ''}(descending powers of s):"]
    lines += [f"  D(s) = {poly[keys[0]][1]}"] if shared else []
    lines += [f"  {k}: N(s) = {n}" if shared else f"  {k}: ({n}) / ({d})" for k, (n, d) in poly.items()]
    rest = len(tfs) - len(keys)
    return lines + (
        [f"  the other {rest} (every coordinate from every input): --json, key transfer_functions"]
        if rest
        else []
    )


def _property_lines(out: dict) -> list[str]:
    stable = out["asymptotically_stable"]
    stable = f"undecided ({out['asymptotically_stable_reason']})" if stable is None else stable
    c, o = out["controllability"], out["observability"]
    return [
        f"asymptotically stable: {stable}",
        f"controllable from {c['input']}: {out['controllable']} (rank {c['rank']} of {c['states']})",
        f"observable from {o['output']}: {out['observable']} (rank {o['rank']} of {o['states']})",
    ]


def _rms_lines(m, out: dict) -> list[str]:
    rms, road = out["rms"], out.get("road")
    if rms is None:
        why = {False: "the car is not asymptotically stable", None: "asymptotic stability undecided"}
        return [f"Stationary RMS on a random road: none ({why.get(out['asymptotically_stable'], 'no road')})"]
    where = [] if road is None else [f"V = {road['speed_m_s']:g} m/s: q = {road['q_m2_s']:.4g} m^2/s"]
    if road is not None:
        r = road["road_coefficient_m"]
        where[0] = (f"R = {r:g} m" if r is not None else road["road"]) + ", " + where[0]
    where += [f"tracks {rms['tracks']}"] if len({r.track for r in m.roads}) > 1 else []
    paper = {k: v for k, v in (rms.get("paper") or {}).items() if v is not None}
    place = f" ({', '.join(where)})" if where else ""
    lines = [f"Stationary RMS on the random road{place}:"]
    lines.append(f"  {'output':<28} {'exact':<12}" + (" printed eq. 29-31 (paper)" if paper else ""))
    for k, v in rms["exact"].items():
        text = f"{v:<12.6g}" if v is not None else "infinite: " + rms["infinite"][k]
        lines.append(f"  {k:<28} {text}" + (f" {paper[k]:.6g}" if k in paper else ""))
    return [line.rstrip() for line in lines]


def summary_text(out: dict) -> str:
    """The text of one analysis (``analyse``, with or without ``--model``), any model.

    ``out`` is :func:`analyse_model`'s dict (the CLI adds ``road`` and, for the paper's
    car, ``rms.paper``): parameter table, undamped natural frequencies [rad/s, Hz],
    damping ratio per mode, poles, stability, controllability and observability, transfer
    functions (descending powers of s) and the stationary RMS on the random road.

    Parameters
    ----------
    out : dict
        The analysis object of :func:`analyse_model` (as printed by ``analyse --json``).

    Examples
    --------
    >>> from qcar_sym.analysis.model_summary import analyse_model, summary_text
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> print(summary_text(analyse_model(Vehicle.default("quarter"))).splitlines()[10])
      w1 = 6.5612 rad/s  (1.0442 Hz)
    """
    m = get_model(out["model"])
    damping = zip(out["damping_ratios"], out["damped_frequencies_rad_s"], strict=True)
    poles = [complex(p["re"], p["im"]) for p in out["poles"]]
    sections = [
        [f"model {m.name}: {m.title}", "", *_parameter_lines(m, out["parameters"], False)],
        _frequency_lines(out["natural_frequencies_rad_s"]),
        ["Damping ratios (per mode, from the poles):"]
        + [
            f"  zeta{i + 1} = {z:.4f}  (damped frequency {wd:.4f} rad/s)" for i, (z, wd) in enumerate(damping)
        ],
        _pole_lines(poles),
        _property_lines(out),
        _tf_lines(m, out["transfer_functions"]),
        _rms_lines(m, out),
    ]
    return "\n\n".join("\n".join(s) for s in sections)


def report_text(design: Vehicle | QuarterCar) -> str:
    """Short human-readable report of one design: parameters, natural frequencies, poles, TFs.

    ``design`` is a :class:`~qcar_sym.models.vehicle.Vehicle` of any model or a
    :class:`~qcar_sym.models.params.QuarterCar` (the quarter model without tyre
    damping).  A parameter whose default is 0 (an optional effect such as the tyre
    damping ``ct``) is listed only when it is set.  Frequencies in rad/s (and Hz);
    transfer functions from the road inputs first, then from the actuators.

    Parameters
    ----------
    design : Vehicle or QuarterCar

    Examples
    --------
    >>> from qcar_sym.analysis.model_summary import report_text
    >>> from qcar_sym.models.params import QuarterCar
    >>> print(report_text(QuarterCar.paper()).splitlines()[9])
      w1 = 6.5612 rad/s  (1.0442 Hz)
    """
    v = Vehicle.from_mapping("quarter", design.as_dict()) if isinstance(design, QuarterCar) else design
    m = v.model
    title = m.name.capitalize() + " car"
    if m.name == "quarter":  # the quarter model's defaults are the paper's Tab. 1
        title += " (paper Tab. 1)" if v == Vehicle.default(m) else ""
    lm = linear_model(v)
    lines = [title, "", *_parameter_lines(m, v.as_dict(), True)]
    lines += ["", *_frequency_lines(lm.natural_frequencies), "", *_pole_lines(lm.poles)]
    lines += ["", "Transfer functions (descending powers of s):"]
    inputs = (*(i for i in m.input_names if i not in m.actuator_names), *m.actuator_names)
    keys = [f"{o}/{i}" for i in inputs for o in m.coordinate_names]
    for key, (num, den) in lm.transfer_functions(keys).items():
        lines.append(f"  {key}: ({format_polynomial(num)}) / ({format_polynomial(den)})")
    return "\n".join(lines)
