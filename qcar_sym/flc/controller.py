"""Mamdani fuzzy controller of the active suspension (paper sec. 12, Figs. 8-12, eq. 34-35).

Inputs (Fig. 8, eq. 35 legend): body acceleration zk'' in [-4, 4] m/s^2, body velocity
zk' in [-1, 1] m/s, suspension deflection velocity zk' - zp' in [-1, 1] m/s; output
actuator force fa in [-4000, 4000] N (+ on the body, - on the wheel).

Inference: AND = min, "P or N" = max, implication = min (clipping), aggregation = max,
defuzzification by the centroid (eq. 34) either on an output grid (``defuzz="grid"``,
the piecewise-linear interpolant of the sampled aggregate, as MATLAB and scikit-fuzzy
do) or exactly (``defuzz="exact"``, the centroid of the piecewise-linear aggregate
itself, integrated between its breakpoints, no grid).

Every open choice of the paper is a parameter (defaults justified in notebook 08):
set shapes (triangles, ``input_width``/``output_width`` overlaps), the missing 18th rule
(``missing_rule``), input normalisation gains (``input_gains``: the crisp input is
multiplied by its gain before fuzzification) and ``output_gain`` (the defuzzified force
is multiplied by it).  Inputs outside a universe saturate to its edge (never NaN).  If no
rule fires the aggregate is empty and eq. 34 is 0/0: the controller returns 0 N (no
command, the actuator is left passive), which only happens when ``missing_rule=None``
and the input lies where only the missing rule would fire.
"""

from __future__ import annotations

import math

import numpy as np

from .membership import INPUT_LABELS, OUTPUT_LABELS, FuzzyVariable
from .rules import ACC_LABELS, rule_table

__all__ = ["FuzzyController", "MATLAB_GRID_POINTS"]

#: MATLAB's evalfis samples the output universe at 101 points (NumSamplePoints default).
MATLAB_GRID_POINTS = 101
_DEFUZZ = ("grid", "exact")
_CHUNK = 8192


def _positive(name, value, allow_zero=False):
    v = float(value)
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'} and finite, got {value!r}")
    return v


class FuzzyController:
    """The paper's three-input Mamdani FLC with every open choice as a parameter.

    Parameters
    ----------
    acc_range, vel_range, defl_range : float
        Half-widths of the input universes: 4 m/s^2, 1 m/s, 1 m/s (eq. 35 legend).
    force_range : float
        Half-width of the output universe, 4000 N.
    input_width, output_width : float
        Triangle half-base in peak spacings (1.0: neighbours cross at 0.5).
    missing_rule : str or None
        Consequent of the unlisted rule (P or N, N, N); default "PM" (antisymmetry).
    input_gains : (float, float, float)
        Normalisation gains on (zk'', zk', zk' - zp') before fuzzification; default 1.
    output_gain : float
        Gain on the defuzzified force; default 1.
    n_grid : int
        Output grid points for ``defuzz="grid"`` (default 101, MATLAB's default).
    defuzz : {"grid", "exact"}
        Centroid on the grid, or the exact centroid of the piecewise-linear aggregate.
    """

    def __init__(
        self,
        acc_range=4.0,
        vel_range=1.0,
        defl_range=1.0,
        force_range=4000.0,
        input_width=1.0,
        output_width=1.0,
        missing_rule="PM",
        input_gains=(1.0, 1.0, 1.0),
        output_gain=1.0,
        n_grid=MATLAB_GRID_POINTS,
        defuzz="grid",
    ):
        if defuzz not in _DEFUZZ:
            raise ValueError(f"defuzz must be one of {', '.join(_DEFUZZ)}, got {defuzz!r}")
        if int(n_grid) != n_grid or n_grid < 3:
            raise ValueError(f"n_grid must be an integer >= 3, got {n_grid!r}")
        gains = tuple(input_gains)
        if len(gains) != 3:
            raise ValueError("input_gains must have 3 entries (acc, vel, defl)")
        self.input_gains = tuple(_positive(f"input_gains[{i}]", g) for i, g in enumerate(gains))
        self.output_gain = _positive("output_gain", output_gain, allow_zero=True)
        self.defuzz = defuzz
        self.n_grid = int(n_grid)
        self.missing_rule = missing_rule
        self.inputs = (
            FuzzyVariable.uniform(
                "acc", "m/s^2", _positive("acc_range", acc_range), INPUT_LABELS, input_width
            ),
            FuzzyVariable.uniform("vel", "m/s", _positive("vel_range", vel_range), INPUT_LABELS, input_width),
            FuzzyVariable.uniform(
                "defl", "m/s", _positive("defl_range", defl_range), INPUT_LABELS, input_width
            ),
        )
        self.output = FuzzyVariable.uniform(
            "fa", "N", _positive("force_range", force_range), OUTPUT_LABELS, output_width
        )
        self.params = dict(
            acc_range=acc_range,
            vel_range=vel_range,
            defl_range=defl_range,
            force_range=force_range,
            input_width=input_width,
            output_width=output_width,
            missing_rule=missing_rule,
            input_gains=self.input_gains,
            output_gain=self.output_gain,
            n_grid=self.n_grid,
            defuzz=defuzz,
        )
        self.rules = rule_table(missing_rule)
        self._compile()

    def replace(self, **changes) -> FuzzyController:
        """A copy with some parameters changed (validated again)."""
        return FuzzyController(**{**self.params, **changes})

    # ------------------------------------------------------------------ set-up
    def _compile(self) -> None:
        acc, vel, defl = self.inputs
        self._ia = np.array([ACC_LABELS.index(r[0]) for r in self.rules])
        self._iv = np.array([vel.index(r[1]) for r in self.rules])
        self._id = np.array([defl.index(r[2]) for r in self.rules])
        io = np.array([self.output.index(r[3]) for r in self.rules])
        self._groups = [np.flatnonzero(io == k) for k in range(len(OUTPUT_LABELS))]
        self._groups_py = [g.tolist() for g in self._groups]
        self._rules_py = list(zip(self._ia.tolist(), self._iv.tolist(), self._id.tolist(), strict=True))
        # output grid, sampled sets, support slices and trapezoid weights of eq. 34
        out = self.output
        x = np.linspace(out.lo, out.hi, self.n_grid)
        self.grid = x
        self._mu = np.stack([self._tri(x, *t) for t in out.triangles])
        self._support = []
        for row in self._mu:
            nz = np.flatnonzero(row > 0)
            self._support.append(slice(int(nz[0]), int(nz[-1]) + 1) if nz.size else slice(0, 0))
        h = np.diff(x)
        wa = np.zeros_like(x)
        wa[:-1] += h / 2
        wa[1:] += h / 2
        wm = np.zeros_like(x)
        wm[:-1] += h * (2 * x[:-1] + x[1:]) / 6
        wm[1:] += h * (x[:-1] + 2 * x[1:]) / 6
        self._wa, self._wm = wa, wm
        self._wam = np.stack([wa, wm], axis=1)
        self._lookup = {}
        for (i, j, k), o in zip(self._rules_py, io.tolist(), strict=True):
            self._lookup.setdefault((i, j, k), []).append(o)
        self._compile_exact()

    @staticmethod
    def _tri(x, a, b, c):
        from .membership import trimf

        return trimf(x, a, b, c)

    def _compile_exact(self) -> None:
        tris = np.array(self.output.triangles)
        lo, hi = self.output.lo, self.output.hi
        n = len(tris)
        overlap = [
            [k for k in range(n) if min(tris[j, 2], tris[k, 2]) > max(tris[j, 0], tris[k, 0])]
            for j in range(n)
        ]
        # edges as lines y = p + q x on [x0, x1]
        edges = []
        for j, (a, b, c) in enumerate(tris):
            if b > a:
                edges.append((j, -a / (b - a), 1 / (b - a), a, b))
            if c > b:
                edges.append((j, c / (c - b), -1 / (c - b), b, c))
        static = {lo, hi, *tris.ravel().tolist()}
        for i, (j, p1, q1, l1, r1) in enumerate(edges):
            for k, p2, q2, l2, r2 in edges[i + 1 :]:
                if k != j and k in overlap[j] and q1 != q2:
                    xi = (p2 - p1) / (q1 - q2)
                    if max(l1, l2) <= xi <= min(r1, r2):
                        static.add(float(xi))
        self._static = np.array(sorted(static))
        base, slope, kidx = [], [], []
        for j, p, q, _, _ in edges:  # x where edge j reaches the clip level h_k
            for k in overlap[j]:
                base.append(-p / q)
                slope.append(1 / q)
                kidx.append(k)
        self._dyn_base = np.array(base)
        self._dyn_slope = np.array(slope)
        self._dyn_k = np.array(kidx, dtype=int)
        self._lipschitz = max(abs(e[2]) for e in edges)

    # ------------------------------------------------------------- inference
    def _scaled(self, acc, vel, defl):
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (acc, vel, defl)))
        return tuple(
            var.saturate(a * g) for var, a, g in zip(self.inputs, arrays, self.input_gains, strict=True)
        )

    def clip_levels(self, acc, vel, defl) -> np.ndarray:
        """Firing level of each output set (max over its rules of the min of the antecedents).

        Returns shape ``broadcast_shape + (9,)``, in :data:`OUTPUT_LABELS` order.
        """
        a, v, d = self._scaled(acc, vel, defl)
        shape = a.shape
        ma = self.inputs[0].memberships(a.ravel())
        A = np.stack([ma[:, 1], np.maximum(ma[:, 0], ma[:, 2])], axis=1)  # ZE, P or N
        V = self.inputs[1].memberships(v.ravel())
        D = self.inputs[2].memberships(d.ravel())
        W = np.minimum(np.minimum(A[:, self._ia], V[:, self._iv]), D[:, self._id])
        H = np.zeros((W.shape[0], len(self._groups)))
        for k, g in enumerate(self._groups):
            if g.size:
                H[:, k] = W[:, g].max(axis=1)
        return H.reshape(*shape, H.shape[1])

    def aggregate(self, H) -> np.ndarray:
        """Aggregated output membership on :attr:`grid`, shape ``H.shape[:-1] + (n_grid,)``."""
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        agg = np.zeros((flat.shape[0], self.n_grid))
        for k, sl in enumerate(self._support):
            agg[:, sl] = np.maximum(agg[:, sl], np.minimum(flat[:, k : k + 1], self._mu[k, sl]))
        return agg.reshape(*H.shape[:-1], self.n_grid)

    def centroid_grid(self, H) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 34 on the grid: (centroid [N] before output gain, area [N]); centroid 0 if area 0."""
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        cen = np.empty(flat.shape[0])
        area = np.empty(flat.shape[0])
        for s in range(0, flat.shape[0], _CHUNK):
            agg = self.aggregate(flat[s : s + _CHUNK])
            area[s : s + _CHUNK] = agg @ self._wa
            mom = agg @ self._wm
            with np.errstate(invalid="ignore", divide="ignore"):
                cen[s : s + _CHUNK] = np.where(area[s : s + _CHUNK] > 0, mom / area[s : s + _CHUNK], 0.0)
        return cen.reshape(H.shape[:-1]), area.reshape(H.shape[:-1])

    def _breakpoints(self, flat) -> np.ndarray:
        dyn = self._dyn_base + self._dyn_slope * flat[:, self._dyn_k]
        xs = np.concatenate([np.broadcast_to(self._static, (flat.shape[0], self._static.size)), dyn], axis=1)
        return np.sort(np.clip(xs, self.output.lo, self.output.hi), axis=1)

    def _agg_at(self, xs, flat) -> np.ndarray:
        g = np.zeros_like(xs)
        for k, t in enumerate(self.output.triangles):
            g = np.maximum(g, np.minimum(flat[:, k : k + 1], self._tri(xs, *t)))
        return g

    def centroid_exact(self, H) -> tuple[np.ndarray, np.ndarray]:
        """Exact eq. 34: the aggregate is piecewise linear between the breakpoints
        (set vertices, edge crossings, points where an edge reaches a clip level), so the
        trapezoid rule on the sorted breakpoints is exact.  Returns (centroid, area)."""
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        cen = np.empty(flat.shape[0])
        area = np.empty(flat.shape[0])
        for s in range(0, flat.shape[0], _CHUNK):
            f = flat[s : s + _CHUNK]
            xs = self._breakpoints(f)
            g = self._agg_at(xs, f)
            x0, x1, y0, y1 = xs[:, :-1], xs[:, 1:], g[:, :-1], g[:, 1:]
            w = x1 - x0
            a = (w * (y0 + y1) / 2).sum(axis=1)
            m = (w * (x0 * (2 * y0 + y1) + x1 * (y0 + 2 * y1)) / 6).sum(axis=1)
            area[s : s + _CHUNK] = a
            with np.errstate(invalid="ignore", divide="ignore"):
                cen[s : s + _CHUNK] = np.where(a > 0, m / a, 0.0)
        return cen.reshape(H.shape[:-1]), area.reshape(H.shape[:-1])

    def grid_error_bound(self, H) -> np.ndarray:
        """Bound on |grid centroid - exact centroid| [N] (before the output gain).

        The grid interpolant equals the aggregate except in cells holding a breakpoint;
        there both are L-Lipschitz and agree at the cell ends, so the area error per such
        cell is <= L h^2 / 2 and |dc| <= (hi - lo) * n_cells * L h^2 / (2 A_grid).
        """
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        xs = self._breakpoints(flat)
        h = (self.output.hi - self.output.lo) / (self.n_grid - 1)
        pos = (xs - self.output.lo) / h
        off_grid = np.abs(pos - np.round(pos)) > 1e-9
        cells = np.floor(pos).astype(int)
        n_cells = np.array([np.unique(c[o]).size for c, o in zip(cells, off_grid, strict=True)], dtype=float)
        _, area = self.centroid_grid(flat)
        width = self.output.hi - self.output.lo
        with np.errstate(divide="ignore", invalid="ignore"):
            b = np.where(area > 0, width * n_cells * self._lipschitz * h**2 / (2 * area), 0.0)
        return b.reshape(H.shape[:-1])

    def infer(self, acc, vel, defl, defuzz: str | None = None) -> np.ndarray:
        """Actuator force fa [N] for arrays of inputs (broadcast together; 10^5 in one call).

        ``acc`` zk'' [m/s^2], ``vel`` zk' [m/s], ``defl`` zk' - zp' [m/s].
        """
        method = self.defuzz if defuzz is None else defuzz
        if method not in _DEFUZZ:
            raise ValueError(f"defuzz must be one of {', '.join(_DEFUZZ)}, got {method!r}")
        H = self.clip_levels(acc, vel, defl)
        cen, _ = (self.centroid_grid if method == "grid" else self.centroid_exact)(H)
        return self.output_gain * cen

    # ------------------------------------------------------------ single sample
    def __call__(self, acc: float, vel: float, defl: float) -> float:
        """Fast single-sample path (scalar floats, same result as :meth:`infer`)."""
        if self.defuzz == "exact":
            return float(self.infer(acc, vel, defl))
        mus = []
        for var, x, g in zip(self.inputs, (acc, vel, defl), self.input_gains, strict=True):
            x = float(x) * g
            if x != x:
                raise ValueError(f"{var.name}: input is NaN")
            x = min(max(x, var.lo), var.hi)
            mus.append([(i, m) for i, t in enumerate(var.triangles) if (m := _tri1(x, *t)) > 0.0])
        ma = dict(mus[0])
        pn = max(ma.get(0, 0.0), ma.get(2, 0.0))
        A = [(i, m) for i, m in ((0, ma.get(1, 0.0)), (1, pn)) if m > 0.0]
        H = [0.0] * len(self._groups)
        lookup = self._lookup
        for i, wa in A:
            for j, wv in mus[1]:
                w_ij = wa if wa < wv else wv
                for k, wd in mus[2]:
                    w = w_ij if w_ij < wd else wd
                    for o in lookup.get((i, j, k), ()):
                        if w > H[o]:
                            H[o] = w
        H = np.array(H)
        area, mom = np.minimum(H[:, None], self._mu).max(axis=0) @ self._wam
        if area <= 0.0:
            return 0.0
        return self.output_gain * float(mom) / float(area)


def _tri1(x, a, b, c):
    if x == b:
        return 1.0
    if a < x < b:
        return (x - a) / (b - a)
    if b < x < c:
        return (c - x) / (c - b)
    return 0.0
