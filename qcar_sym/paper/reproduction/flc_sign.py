"""Specs of sec. 12 (FLC) judged on the controller itself: the rule base's sign against the
passive damper (linearised about rest, with the wheel-hop damping it leaves) and eq. 34's
centroid against an independent quadrature."""

from __future__ import annotations

from functools import cache

import numpy as np

from qcar_sym.paper import printed as paper

from . import NOT_REPRODUCIBLE, AtMost, Spec
from .flc import NB08, NB10, bump_study, widths

ORDER = 61
#: Half-width of the central difference of the FLC force about rest [m/s^2 or m/s].
STEP = 1e-3


def flc_gains(width: float) -> dict:
    """d fa / d(zk'', zk', zk' - zp') of the FLC with input half-base ``width`` at rest
    (central differences of half-width :data:`STEP`) [kg, N s/m, N s/m].

    Parameters
    ----------
    width : float
        Input triangle half-base in peak spacings.
    """
    from qcar_sym.control.flc import FuzzyController

    f = FuzzyController(input_width=width)
    e = np.eye(3) * STEP
    slopes = [float(f.infer(*e[i]) - f.infer(*-e[i])) / (2 * STEP) for i in range(3)]
    return dict(zip(("acc", "vel", "defl"), slopes, strict=True))


def wheel_hop_zeta(gains: dict | None = None) -> float:
    """Damping ratio of the wheel-hop pole of the quarter car's linear model closed with the
    linearised FLC ``fa = g_acc zk'' + g_vel zk' + g_defl (zk' - zp')`` (None: passive).

    Parameters
    ----------
    gains : dict or None
        ``acc``, ``vel``, ``defl`` slopes [kg, N s/m, N s/m]; None: passive.
    """
    from qcar_sym.analysis.lti import linear_model
    from qcar_sym.models.vehicle import Vehicle

    A, Bu, _, _ = linear_model(Vehicle.default("quarter")).state_space
    if gains:
        K = np.array([[0.0, 0.0, gains["vel"] + gains["defl"], -gains["defl"]]])
        K = (K + gains["acc"] * A[2]) / (1 - gains["acc"] * Bu[2, 0])  # fa through zk'' (row 3)
        A = A + Bu @ K
    p = np.linalg.eigvals(A)
    hop = p[np.argmax(np.abs(p.imag))]
    return float(-hop.real / abs(hop))


@cache
def _sign() -> dict:
    out = {}
    for name, w in widths().items():
        g = flc_gains(w)
        out[name] = dict(gains=g, zeta=wheel_hop_zeta(g), cycle=bump_study(w)["cycle"])
    ours = out["ours"]
    return dict(
        value=ours["gains"]["defl"],
        families=out,
        passive=wheel_hop_zeta(),
        ours=f"d fa/d(zk' - zp') = {ours['gains']['defl']:+.0f} N s/m",
    )


def _sign_reason(c) -> str:
    o, m = c["families"]["ours"], c["families"]["MATLAB default"]
    cyc = lambda f: (  # noqa: E731
        f"limit cycle (RMS {f['cycle'].tail_rms:.0f} N over the last {f['cycle'].window_s:g} s)"
        if f["cycle"].sustained
        else "no limit cycle"
    )
    return (
        f"Fig. 9 gives fa = {paper.FIG9_DEFL_AT_REST[0]} for zk' - zp' = P and {paper.FIG9_DEFL_AT_REST[1]} for N "
        f"(zk'' = zk' = ZE): the force pushes WITH the relative velocity. Our FLC (half-base 1) has "
        f"d fa/d(zk' - zp') = {o['gains']['defl']:+.0f} N s/m and d fa/d zk' = {o['gains']['vel']:+.0f} N s/m at rest, "
        f"cancelling most of cs: the linearised wheel-hop zeta falls from {c['passive']:.3f} to {o['zeta']:.3f}, "
        f"and the bump run ends in a {cyc(o)}. With half-base 0.8 (MATLAB's default) the slopes at rest are "
        f"{m['gains']['defl']:.0f} and {m['gains']['vel']:.0f} (only ZE fires near rest), zeta {m['zeta']:.3f}, "
        f"{cyc(m)}: the sign is the rule base's, its effect the membership shapes'."
    )


def _centroid() -> dict:
    """Eq. 34 by Gauss-Legendre quadrature of the aggregate max_k min(H_k, mu_k(f)) over the output universe,
    against the controller's exact and grid (MATLAB's 101 points) centroids, 40 seeded inputs."""
    from qcar_sym.control.flc import FuzzyController
    from qcar_sym.control.flc.membership import trimf_scalar

    f = FuzzyController()
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (40, 3)) * np.array([4.0, 1.0, 1.0])
    H = f.clip_levels(x[:, 0], x[:, 1], x[:, 2])
    lo, hi, tris = f.output.lo, f.output.hi, f.output.triangles
    nodes, weights = np.polynomial.legendre.leggauss(3)
    peaks = sorted(t[1] for t in tris)
    base = {v for t in tris for v in t} | {(a + b) / 2 for a, b in zip(peaks, peaks[1:], strict=False)}
    quadrature = []
    for h in H:  # breakpoints of the aggregate: vertices, edge crossings, where an edge reaches any level
        cut = {v for hk in h for a, b, c in tris for v in (a + hk * (b - a), c - hk * (c - b))}
        knots = np.array(sorted({lo, hi} | {v for v in base | cut if lo < v < hi}))
        # 3-point Gauss-Legendre on every piece: exact for the piecewise-linear mu and f mu
        y = (knots[:-1, None] + knots[1:, None]) / 2 + np.diff(knots)[:, None] / 2 * nodes
        mu = np.array(
            [[max(min(hk, trimf_scalar(v, *t)) for hk, t in zip(h, tris, strict=True)) for v in r] for r in y]
        )
        w = np.diff(knots)[:, None] / 2 * weights
        quadrature.append(float((w * y * mu).sum() / (w * mu).sum()))
    quadrature = np.array(quadrature)
    exact = f.infer(x[:, 0], x[:, 1], x[:, 2], defuzz="exact")
    grid = f.infer(x[:, 0], x[:, 1], x[:, 2], defuzz="grid")
    return dict(
        value=float(np.abs(exact - quadrature).max()),
        grid=float(np.abs(grid - quadrature).max()),
        n=len(x),
        ours="fa = int f mu_D(f) df / int mu_D(f) df over [-4000, 4000] N",
    )


def specs() -> list[Spec]:
    """The two rows, in paper order."""
    return [
        Spec(
            "eq34",
            "sec. 12, eq. 34",
            "centroid defuzzification",
            paper.EQ34,
            _centroid,
            AtMost(1e-3),
            lambda c: (
                "Read with f* as the product f mu_D(f) and both integration domains ('a', 'f_a') as the output "
                "universe [-4000, 4000] N, eq. 34 is the centroid the controller computes: exact centroid vs an "
                f"independent quadrature of the aggregate at {c['n']} seeded inputs differ by at most {c['value']:.1e} N "
                f"(MATLAB's 101-point grid by {c['grid']:.2f} N). Read literally the two domains differ and the "
                "quotient is not a centroid."
            ),
            lambda c: (
                f"The controller's centroid differs from the quadrature of eq. 34 by {c['value']:.3g} N."
            ),
            f"{NB08} sec. 2",
            on_fail=NOT_REPRODUCIBLE,
            basis="reading",
        ),
        Spec(
            "sec12-rule-sign",
            "sec. 12, Fig. 9",
            "sign of d fa / d(zk' - zp') of the rule base at rest (a damper needs <= 0)",
            f"zk' - zp' P -> {paper.FIG9_DEFL_AT_REST[0]}, N -> {paper.FIG9_DEFL_AT_REST[1]}",
            _sign,
            AtMost(0.0),
            "The force opposes the relative velocity: it adds damping.",
            _sign_reason,
            f"{NB10} sec. 1",
            checks="formula",
            consequence=lambda c: "major" if c["families"]["ours"]["cycle"].sustained else "minor",
        ),
    ]
