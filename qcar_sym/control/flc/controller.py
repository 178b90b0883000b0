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

from qcar_sym.errors import InputError

from .membership import INPUT_LABELS, OUTPUT_LABELS, FuzzyVariable, trimf, trimf_scalar
from .rules import ACC_LABELS, rule_table

__all__ = ["FuzzyController", "MATLAB_GRID_POINTS"]

#: MATLAB's evalfis samples the output universe at 101 points (NumSamplePoints default).
MATLAB_GRID_POINTS = 101
_DEFUZZ = ("grid", "exact")
_CHUNK = 8192
_CHUNK_FAST = 4096  # samples per block of the closed-form path (temporaries stay in cache)


def _positive(name, value, allow_zero=False):
    v = float(value)
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise InputError(f"{name} must be {'>= 0' if allow_zero else '> 0'} and finite, got {value!r}")
    return v


class _Scratch:
    """Scratch arrays reused chunk after chunk of one batch call.

    Large temporaries allocated afresh for every chunk can be mapped and page-faulted
    anew each time (the allocator returns big blocks to the system), which costs more than
    the arithmetic; one set per chunk shape avoids it.
    """

    def __init__(self):
        self._arrays = {}

    def __call__(self, key, shape):
        a = self._arrays.get((key, shape))
        if a is None:
            a = self._arrays[(key, shape)] = np.empty(shape)
        return a


def _fresh(key, shape):
    return np.empty(shape)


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
            raise InputError(f"defuzz must be one of {', '.join(_DEFUZZ)}, got {defuzz!r}")
        if int(n_grid) != n_grid or n_grid < 3:
            raise InputError(f"n_grid must be an integer >= 3, got {n_grid!r}")
        gains = tuple(input_gains)
        if len(gains) != 3:
            raise InputError("input_gains must have 3 entries (acc, vel, defl)")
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
        """A copy with some parameters changed (validated again).

        Parameters
        ----------
        **changes
            Parameter name -> new value.
        """
        return FuzzyController(**{**self.params, **changes})

    # ------------------------------------------------------------------ set-up
    def _compile(self) -> None:
        acc, vel, defl = self.inputs
        self._ia = np.array([ACC_LABELS.index(r[0]) for r in self.rules])
        self._iv = np.array([vel.index(r[1]) for r in self.rules])
        self._id = np.array([defl.index(r[2]) for r in self.rules])
        io = np.array([self.output.index(r[3]) for r in self.rules])
        self._groups = [np.flatnonzero(io == k) for k in range(len(OUTPUT_LABELS))]
        self._rules_py = list(zip(self._ia.tolist(), self._iv.tolist(), self._id.tolist(), strict=True))
        # output grid, sampled sets, support slices and trapezoid weights of eq. 34
        out = self.output
        x = np.linspace(out.lo, out.hi, self.n_grid)
        self.grid = x
        self._mu = np.stack([trimf(x, *t) for t in out.triangles])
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
        self._compile_fast(io)

    def _compile_fast(self, io) -> None:
        """Tables of the batch path: rule rows in the full antecedent product and, for a
        Ruspini output partition, the peaks of the closed-form centroid."""
        nv, nd = len(self.inputs[1].labels), len(self.inputs[2].labels)
        flat = self._ia * (nv * nd) + self._iv * nd + self._id
        self._rows = [flat[io == k].tolist() for k in range(len(OUTPUT_LABELS))]
        peaks = _ruspini_peaks(self.output)
        self._fast_out = peaks is not None
        self._hg = (self.output.hi - self.output.lo) / (self.n_grid - 1)
        if self._fast_out:
            self._pk = peaks[:-1, None]  # left peak b_k of segment k, column
            self._seg = np.diff(peaks)[:, None]  # segment length s_k
            hg = self._hg
            # kink position in grid units: pos = p0 + p1 * t (t in [0, 1] along the segment)
            self._pos0 = (self._pk - self.output.lo) / hg
            self._pos1 = self._seg / hg
            self._tables_fast(peaks)
        # the grid correction cancels part of the exact area; it is only used where the grid
        # resolves every set (>= 2 cells per segment), so that cancellation stays small
        self._fast_grid = self._fast_out and 2 * self._hg <= float(np.min(self._seg))
        if self._fast_out:
            # each kink term is O(hg^2 / s) whatever the clip levels, so where all levels are
            # tiny the grid area is a small difference of O(1) terms: below this area
            # (a few 1e-3 of the smallest set's area) the sampled general path is used instead
            self._amin = self._hg**2 / float(np.min(self._seg))

    def _tables_fast(self, peaks) -> None:
        """Weights of the closed-form moments (:meth:`_moments_fast`) as two small matrices.

        Set k clipped at h (half-bases L_k left, R_k right, 0 at a shoulder) has area
        (L + R) / 2 * h (2 - h) and moment about its peak (R^2 - L^2) / 6 * h (3 - 3h + h^2);
        neighbours k, k + 1 overlap in min(m, t, 1 - t), m = min(h_k, h_k+1), of area
        s_k m' (1 - m') (m' = min(m, 1/2)), symmetric about the segment's midpoint.  The
        aggregate (the max of the clipped sets) is their sum minus the overlaps.  Rows of
        ``_w_exact``: area, moment; columns: h (2 - h) of the 9 sets, h (3 - 3h + h^2) of
        the 9 sets, m' (1 - m') of the 8 segments.  ``_w_grid`` sums the kink corrections
        of the grid interpolant: columns g of the kinks u1, ts, u2 of the 8 segments, then
        g (3 floor + 1 + fr) of the same kinks.
        """
        seg = np.diff(peaks)
        left, right = np.r_[0.0, seg], np.r_[seg, 0.0]
        alpha, beta = (left + right) / 2, (right**2 - left**2) / 6
        mid = 0.5 * (peaks[:-1] + peaks[1:])
        n, m = peaks.size, seg.size
        w = np.zeros((2, 2 * n + m))
        w[0, :n], w[1, :n] = alpha, alpha * peaks
        w[1, n : 2 * n] = beta
        w[0, 2 * n :], w[1, 2 * n :] = -seg, -seg * mid
        self._w_exact = w
        kink = np.tile(self._hg * self._hg / seg, 3) * np.repeat([-1.0, 2.0, -1.0], m)
        wg = np.zeros((2, 6 * m))
        wg[0, : 3 * m] = 0.5 * kink
        wg[1, : 3 * m] = 0.5 * self.output.lo * kink
        wg[1, 3 * m :] = self._hg / 6.0 * kink
        self._w_grid = wg
        self._pos0_k = np.tile(self._pos0[:, 0], 3)[:, None]
        self._pos1_k = np.tile(self._pos1[:, 0], 3)[:, None]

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

        Parameters
        ----------
        acc : array_like
            Body acceleration zk'' [m/s^2].
        vel : array_like
            Body velocity zk' [m/s].
        defl : array_like
            Suspension velocity zk' - zp' [m/s].
        """
        a, v, d = self._scaled(acc, vel, defl)
        return self._levels(a.ravel(), v.ravel(), d.ravel()).T.reshape(*a.shape, len(OUTPUT_LABELS))

    def _levels(self, a, v, d, scratch=_fresh) -> np.ndarray:
        """Clip levels, shape ``(9, n)``, of saturated 1-D inputs (rows: output sets)."""
        n = a.size
        ma, V, D = (var.saturated_memberships(x) for var, x in zip(self.inputs, (a, v, d), strict=True))
        A = np.stack([ma[1], np.maximum(ma[0], ma[2])])  # ZE, P or N
        AV = np.minimum(A[:, None, :], V[None, :, :], out=scratch("AV", (2, 3, n)))
        W = np.minimum(AV[:, :, None, :], D[None, None, :, :], out=scratch("W", (2, 3, 3, n)))
        W = W.reshape(-1, n)
        H = scratch("H", (len(self._rows), n))
        for k, rows in enumerate(self._rows):
            if len(rows) == 1:
                H[k] = W[rows[0]]
            elif len(rows) == 2:
                np.maximum(W[rows[0]], W[rows[1]], out=H[k])
            elif rows:
                np.max(W[rows], axis=0, out=H[k])
            else:
                H[k] = 0.0
        return H

    def aggregate(self, H) -> np.ndarray:
        """Aggregated output membership on :attr:`grid`, shape ``H.shape[:-1] + (n_grid,)``.

        Parameters
        ----------
        H : numpy.ndarray
            Firing levels (..., 9) of :meth:`clip_levels`.
        """
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        agg = np.zeros((flat.shape[0], self.n_grid))
        for k, sl in enumerate(self._support):
            agg[:, sl] = np.maximum(agg[:, sl], np.minimum(flat[:, k : k + 1], self._mu[k, sl]))
        return agg.reshape(*H.shape[:-1], self.n_grid)

    def centroid_grid(self, H) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 34 on the grid: (centroid [N] before output gain, area [N]); centroid 0 if area 0.

        Parameters
        ----------
        H : numpy.ndarray
            Firing levels (..., 9) of :meth:`clip_levels`.
        """
        return self._centroid(H, "grid")

    def centroid_exact(self, H) -> tuple[np.ndarray, np.ndarray]:
        """Exact eq. 34: the aggregate is piecewise linear between the breakpoints
        (set vertices, edge crossings, points where an edge reaches a clip level), so the
        trapezoid rule on the sorted breakpoints is exact.  Returns (centroid, area).

        Parameters
        ----------
        H : numpy.ndarray
            Firing levels (..., 9) of :meth:`clip_levels`.
        """
        return self._centroid(H, "exact")

    def _centroid(self, H, method) -> tuple[np.ndarray, np.ndarray]:
        H = np.asarray(H, dtype=float)
        flat = H.reshape(-1, H.shape[-1])
        cen = np.empty(flat.shape[0])
        area = np.empty(flat.shape[0])
        for s in range(0, flat.shape[0], _CHUNK):
            f = flat[s : s + _CHUNK]
            if self._fast_out and (method == "exact" or self._fast_grid):
                a, m = self._moments_fast(np.ascontiguousarray(f.T), method == "grid")
            elif method == "grid":
                a, m = self._moments_grid(f)
            else:
                a, m = self._moments_exact(f)
            area[s : s + _CHUNK] = a
            cen[s : s + _CHUNK] = _ratio(m, a)
        return cen.reshape(H.shape[:-1]), area.reshape(H.shape[:-1])

    def _moments_grid(self, flat) -> tuple[np.ndarray, np.ndarray]:
        """General path: (area, moment) of the grid interpolant of the sampled aggregate."""
        agg = self.aggregate(flat)
        return agg @ self._wa, agg @ self._wm

    def _moments_fast(self, Ht, grid, scratch=_fresh) -> tuple[np.ndarray, np.ndarray]:
        """(area, moment) in closed form for a Ruspini output partition; ``Ht`` is ``(9, n)``.

        Between the peaks b_k and b_k+1 only sets k and k+1 are nonzero: with t the
        fraction of the segment, the aggregate is f = max(min(h0, 1 - t), min(h1, t)),
        flat h0 on [0, u1], 1 - t on [u1, ts], t on [ts, u2], flat h1 on [u2, 1] (the
        two clipped edges cross once, at ts).  As max(a, b) = a + b - min(a, b), its
        exact area and moment are those of the clipped sets minus their overlaps, each a
        polynomial in one clip level (:meth:`_tables_fast`): one matrix product with the
        precomputed weights.  The grid interpolant differs from f only through the kinks at u1, ts,
        u2 (slope changes -1/s, +2/s, -1/s): a kink c * max(x - beta, 0) inside a grid
        cell at distances d0, d1 from its ends adds c d0 d1 / 2 to the area and
        c d0 d1 (3 beta - d0 + d1) / 6 to the moment (trapezoid minus exact integral),
        which is the grid centroid without sampling the grid.
        """
        h0, h1 = Ht[:-1], Ht[1:]
        ns, n = Ht.shape
        S = scratch("S", (3 * ns - 1, n))
        u, j, q = S[:ns], S[ns : 2 * ns], S[2 * ns :]
        np.subtract(2.0, Ht, out=u)
        u *= Ht  # h (2 - h)
        np.subtract(Ht, 3.0, out=j)
        j *= Ht
        j += 3.0
        j *= Ht  # h (3 - 3h + h^2)
        np.minimum(h0, h1, out=q)
        np.minimum(q, 0.5, out=q)  # m'
        if grid:
            K = scratch("K", (3 * (ns - 1), n))
            u1, ts, u2 = K[: ns - 1], K[ns - 1 : 2 * (ns - 1)], K[2 * (ns - 1) :]
            # the clipped edges cross at ts = m' where h0 <= h1, else at 1 - m'
            np.subtract(1.0, q, out=ts)
            np.copyto(ts, q, where=h0 <= h1)
            np.subtract(1.0, h0, out=u1)
            np.minimum(u1, ts, out=u1)
            np.maximum(h1, ts, out=u2)
        q *= np.subtract(1.0, q, out=scratch("q", q.shape))  # m' (1 - m')
        area, mom = self._w_exact @ S
        if grid:
            # in grid units: kink at pos = floor + fr, d0 d1 = hg^2 fr (1 - fr), 3 beta - d0 + d1
            # = 3 lo + hg (3 floor + 1 + fr): columns g and g (3 floor + 1 + fr) of _w_grid
            pos = np.multiply(self._pos1_k, K, out=scratch("pos", K.shape))
            pos += self._pos0_k
            fl = np.floor(pos, out=scratch("fl", K.shape))
            pos -= fl  # fr
            G = scratch("G", (2 * K.shape[0], n))
            g, gb = G[: K.shape[0]], G[K.shape[0] :]
            np.subtract(1.0, pos, out=g)
            g *= pos  # fr (1 - fr)
            fl *= 3.0
            fl += 1.0
            fl += pos
            np.multiply(g, fl, out=gb)
            da, dm = self._w_grid @ G
            area += da
            mom += dm
        if grid:
            small = np.flatnonzero(area < self._amin)
            if small.size:
                area[small], mom[small] = self._moments_grid(Ht[:, small].T)
        return area, mom

    def _breakpoints(self, flat) -> np.ndarray:
        dyn = self._dyn_base + self._dyn_slope * flat[:, self._dyn_k]
        xs = np.concatenate([np.broadcast_to(self._static, (flat.shape[0], self._static.size)), dyn], axis=1)
        return np.sort(np.clip(xs, self.output.lo, self.output.hi), axis=1)

    def _agg_at(self, xs, flat) -> np.ndarray:
        g = np.zeros_like(xs)
        for k, t in enumerate(self.output.triangles):
            g = np.maximum(g, np.minimum(flat[:, k : k + 1], trimf(xs, *t)))
        return g

    def _moments_exact(self, f) -> tuple[np.ndarray, np.ndarray]:
        """General path: exact (area, moment) by the trapezoid rule on the sorted breakpoints."""
        xs = self._breakpoints(f)
        g = self._agg_at(xs, f)
        x0, x1, y0, y1 = xs[:, :-1], xs[:, 1:], g[:, :-1], g[:, 1:]
        w = x1 - x0
        a = (w * (y0 + y1) / 2).sum(axis=1)
        m = (w * (x0 * (2 * y0 + y1) + x1 * (y0 + 2 * y1)) / 6).sum(axis=1)
        return a, m

    def grid_error_bound(self, H) -> np.ndarray:
        """Bound on |grid centroid - exact centroid| [N] (before the output gain).

        The grid interpolant equals the aggregate except in cells holding a breakpoint;
        there both are L-Lipschitz and agree at the cell ends, so the area error per such
        cell is <= L h^2 / 2 and |dc| <= (hi - lo) * n_cells * L h^2 / (2 A_grid).

        Parameters
        ----------
        H : numpy.ndarray
            Firing levels (..., 9) of :meth:`clip_levels`.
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

        Parameters
        ----------
        acc : array_like
            Body acceleration zk'' [m/s^2].
        vel : array_like
            Body velocity zk' [m/s].
        defl : array_like
            Suspension velocity zk' - zp' [m/s].
        defuzz : str, optional
            ``"grid"`` or ``"exact"`` centroid (default: the controller's).
        """
        method = self.defuzz if defuzz is None else defuzz
        if method not in _DEFUZZ:
            raise InputError(f"defuzz must be one of {', '.join(_DEFUZZ)}, got {method!r}")
        a, v, d = self._scaled(acc, vel, defl)
        shape = a.shape
        a, v, d = a.ravel(), v.ravel(), d.ravel()
        grid = method == "grid"
        if not (self._fast_grid if grid else self._fast_out):
            cen, _ = self._centroid(self._levels(a, v, d).T, method)
            return self.output_gain * cen.reshape(shape)
        out = np.empty(a.size)
        scratch = _Scratch()
        for s in range(0, a.size, _CHUNK_FAST):
            sl = slice(s, s + _CHUNK_FAST)
            H = self._levels(a[sl], v[sl], d[sl], scratch)
            area, mom = self._moments_fast(H, grid, scratch)
            out[sl] = _ratio(mom, area)
        return self.output_gain * out.reshape(shape)

    # ------------------------------------------------------------ single sample
    def __call__(self, acc: float, vel: float, defl: float) -> float:
        """Fast single-sample path (scalar floats, same result as :meth:`infer`)."""
        if self.defuzz == "exact":
            return float(self.infer(acc, vel, defl))
        mus = []
        for var, x, g in zip(self.inputs, (acc, vel, defl), self.input_gains, strict=True):
            x = float(x) * g
            if x != x:
                raise InputError(f"{var.name}: input is NaN")
            x = min(max(x, var.lo), var.hi)
            mus.append([(i, m) for i, t in enumerate(var.triangles) if (m := trimf_scalar(x, *t)) > 0.0])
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


def _ratio(mom, area):
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(area > 0, mom / area, 0.0)


def _ruspini_peaks(var: FuzzyVariable):
    """Peaks of ``var``'s sets if they form a Ruspini partition of its universe (shoulders at
    both ends, each foot at the neighbouring peak: at most two sets are nonzero anywhere and
    neighbours cross at 0.5), else None."""
    t = np.array(var.triangles)
    if len(t) < 2:
        return None
    tol = 1e-12 * (var.hi - var.lo)
    a, b, c = t.T
    ok = (
        np.all(np.diff(b) > 0)
        and a[0] == b[0] == var.lo
        and c[-1] == b[-1] == var.hi
        and np.all(np.abs(a[1:] - b[:-1]) <= tol)
        and np.all(np.abs(c[:-1] - b[1:]) <= tol)
    )
    return b.copy() if ok else None
