"""Linear analysis of any vehicle model: state space, poles, modes, damping, stability,
controllability, observability, frequency and transfer functions (SI units, rad/s).

The state is ``x = (q - Q r, q')`` with ``Q = K^-1 Gk`` the static response to road
elevation, driven by the actuator forces u and the road *velocities* w = r':

    x' = A x + Bu u + Bw w,    A = [[0, I], [-M^-1 K, -M^-1 C]]

(the usual A; it stays Hurwitz because a rigid lift of the car by the road loads no
spring once Q is subtracted).  An output is ``y = Cx x + Du u + Dw w + Er r``; ``Dw``
is non-zero only through tyre damping, ``Er`` only where the road can load a spring
statically (the warp of a full car).  Transfer functions from road *elevation* are
``H_r(s) = s H_w(s) + Er``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla

from qcar_sym.errors import UnknownName
from qcar_sym.kernels import model as KM
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import GRAVITY
from qcar_sym.models.vehicle import Vehicle

from .poles import (
    DampingRow,
    PoleDamping,
    damping_of_poles,
    hurwitz_minors,
    pair_rank,
    sort_poles,
    stability_verdict,
)

__all__ = [
    "LinearModel",
    "OutputMatrices",
    "linear_model",
]


@dataclass(frozen=True)
class OutputMatrices:
    """``y = Cx x + Du u + Dw w + Er r`` for the outputs ``names`` (rows in that order)."""

    names: tuple[str, ...]
    Cx: np.ndarray
    Du: np.ndarray
    Dw: np.ndarray
    Er: np.ndarray


@dataclass(frozen=True)
class LinearModel:
    """The numeric linear system of one :class:`~qcar_sym.models.vehicle.Vehicle`.

    Examples
    --------
    >>> from qcar_sym.analysis.lti import linear_model
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> lm = linear_model(Vehicle.default("quarter"))
    >>> [f"{w:.4f}" for w in lm.natural_frequencies]
    ['6.5612', '79.5945']
    >>> lm.asymptotically_stable
    True
    """

    vehicle: Vehicle
    g: float = GRAVITY

    @property
    def model(self):
        return self.vehicle.model

    @cached_property
    def matrices(self) -> tuple[np.ndarray, ...]:
        """Numeric (M, C, K, F, Gk, Gc)."""
        return KM.matrices(self.model)(*self.vehicle.values)

    @cached_property
    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A, Bu, Bw, Q)``; see the module docstring."""
        M, C, K, F, Gk, Gc = self.matrices
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        Q = np.linalg.solve(K, Gk)
        Bu = np.vstack([np.zeros_like(F), Minv @ F])
        Bw = np.vstack([-Q, Minv @ Gc])
        return A, Bu, Bw, Q

    def outputs(self, names=None) -> OutputMatrices:
        """Output matrices of ``names`` (default: every output of the model).

        Parameters
        ----------
        names : sequence of str, optional
            Output names of the model.
        """
        names = self.model.output_names if names is None else tuple(names)
        R = KM.output_rows(self.model, names)(*self.vehicle.values, self.g)
        M, C, K, F, Gk, Gc = self.matrices
        _, _, _, Q = self.state_space
        Minv = np.linalg.inv(M)
        Ca = R["Ca"]
        Cx = np.hstack([R["Cq"] - Ca @ Minv @ K, R["Cv"] - Ca @ Minv @ C])
        Du = R["Du"] + Ca @ Minv @ F
        Dw = R["Drd"] + Ca @ Minv @ Gc
        Er = R["Cq"] @ Q + R["Dr"]
        return OutputMatrices(names, Cx, Du, Dw, Er)

    @cached_property
    def poles(self) -> np.ndarray:
        """Eigenvalues of A [rad/s], low modulus first.

        Without damping (C = 0) the poles are exactly +/- j w of ``M s^2 + K = 0``
        (:attr:`natural_frequencies`); they are returned as such, free of eigensolver
        round-off.
        """
        if not np.any(self.matrices[1]):
            w = self.natural_frequencies
            return sort_poles(np.concatenate([1j * w, -1j * w]))
        return sort_poles(np.linalg.eigvals(self.state_space[0]))

    @cached_property
    def _modes(self):
        M, _, K, *_ = self.matrices
        w2, u = sla.eigh(K, M)
        # sign: the first of the largest entries positive; "largest" to 1e-9 relative, so
        # that modes with equal entries (a warp mode: +-a at four wheels) do not take
        # their sign from round-off
        a = np.abs(u)
        idx = np.argmax(a >= (1 - 1e-9) * a.max(axis=0), axis=0)
        u = u * np.sign(u[idx, np.arange(u.shape[1])])
        return np.sqrt(np.clip(w2, 0.0, None)), u

    @property
    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies [rad/s] of ``K u = w^2 M u``, ascending."""
        return self._modes[0]

    @property
    def mode_shapes(self) -> np.ndarray:
        """Mass-normalised mode shapes (columns; the first largest entry of each column positive)."""
        return self._modes[1]

    @property
    def damping(self) -> list[DampingRow]:
        """Per mode (pairs of poles), low mode first."""
        return damping_of_poles(self.poles)

    @property
    def damping_per_pole(self) -> list[PoleDamping]:
        """Per pole, aligned with :attr:`poles` (python-control's ``damp``)."""
        out = []
        for p in self.poles:
            wn = float(abs(p))
            out.append(PoleDamping(complex(p), wn, float(-p.real / wn) + 0.0 if wn > 0 else float("nan")))
        return out

    @property
    def asymptotically_stable(self) -> bool:
        """All poles in the open left half-plane, decided scale-invariantly (False when undecided;
        :func:`qcar_sym.analysis.poles.stability_verdict`)."""
        return stability_verdict(self)[0] is True

    def lyapunov(self, Q: np.ndarray | None = None) -> np.ndarray:
        """P of ``A^T P + P A = -Q`` (default Q = I); P > 0 proves asymptotic stability.

        Parameters
        ----------
        Q : numpy.ndarray, optional
            Symmetric positive definite right-hand side (2n, 2n).
        """
        A = self.state_space[0]
        Q = np.eye(A.shape[0]) if Q is None else Q
        return sla.solve_continuous_lyapunov(A.T, -Q)

    def controllability_rank(self, actuators=None) -> int:
        """Rank of ``[B AB ... A^(2n-1) B]`` for the actuator set (default: all), scale-invariant
        (:func:`qcar_sym.analysis.poles.pair_rank`).

        Parameters
        ----------
        actuators : sequence of str, optional
            Actuator names of the model.
        """
        A, Bu, *_ = self.state_space
        names = self.model.actuator_names
        cols = [names.index(a) for a in (names if actuators is None else actuators)]
        return pair_rank(A, Bu[:, cols])

    def observability_rank(self, outputs=None) -> int:
        """Rank of the observability matrix from ``outputs`` (default: ``model.observe_from``).

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names of the model.
        """
        A = self.state_space[0]
        C = self.outputs(self.model.observe_from if outputs is None else outputs).Cx
        return pair_rank(A.T, C.T)

    def frequency_responses(self, outputs, inputs, w) -> np.ndarray:
        """Complex ``H(jw)``, shape ``(len(w), len(outputs), len(inputs))``, from the Laplace matrix.

        One solve of ``Z(jw) q = E(jw)`` per frequency serves every output and input.

        Parameters
        ----------
        outputs : sequence of str
            Output names of the model.
        inputs : sequence of str
            Input names (actuators and road contacts).
        w : array_like
            Angular frequencies [rad/s].
        """
        m = self.model
        for o in outputs:
            m.output(o)
        for i in inputs:
            if i not in m.input_names:
                raise UnknownName(
                    f"unknown input {i!r} of model {m.name!r}; known: {', '.join(m.input_names)}"
                )
        M, C, K, F, Gk, Gc = self.matrices
        R = KM.output_rows(m, tuple(outputs))(*self.vehicle.values, self.g)
        w = np.atleast_1d(np.asarray(w, dtype=float))
        s = (1j * w)[:, None, None]
        Z = M * s**2 + C * s + K
        E = np.concatenate([np.broadcast_to(F, Z.shape[:1] + F.shape), Gk + Gc * s], axis=2)
        qv = np.linalg.solve(Z, E)  # (nw, n, n_inputs)
        row = R["Cq"] + R["Cv"] * s + R["Ca"] * s**2  # (nw, no, n)
        direct = np.concatenate(
            [np.broadcast_to(R["Du"], Z.shape[:1] + R["Du"].shape), R["Dr"] + R["Drd"] * s], axis=2
        )
        H = row @ qv + direct
        cols = [m.input_names.index(i) for i in inputs]
        return H[:, :, cols]

    def frequency_response(self, key: str, w) -> np.ndarray:
        """Complex ``H(jw)`` of ``"output/input"``, ``w`` [rad/s] (any shape).

        Parameters
        ----------
        key : str
            ``"output/input"``.
        w : array_like
            Angular frequencies [rad/s].
        """
        out, inp = _split_key(self.model, key)
        w = np.asarray(w, dtype=float)
        return self.frequency_responses((out,), (inp,), w.ravel())[:, 0, 0].reshape(w.shape)

    def transfer_function(self, key: str) -> tuple[np.ndarray, np.ndarray]:
        """``(num, den)`` coefficients, descending powers of s, den = det(M s^2 + C s + K).

        Symbolic models: the lambdified Cramer's rule; others (``model.symbolic`` false):
        numerically from the state space (``scipy.signal.ss2tf`` of the road-velocity
        system, then ``H_r = s H_w + Er``), scaled to the same denominator.  Leading zero
        coefficients of the numerator are dropped.

        Parameters
        ----------
        key : str
            ``"output/input"``.
        """
        return self.transfer_functions((key,))[key]

    def transfer_functions(self, keys) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """:meth:`transfer_function` of several keys (one kernel for a symbolic model).

        Parameters
        ----------
        keys : sequence of str
            ``"output/input"`` keys.
        """
        keys = tuple(keys)
        for k in keys:
            _split_key(self.model, k)
        if self.model.symbolic:
            raw = KM.transfer_functions(self.model, keys)(*self.vehicle.values, self.g)
        else:
            raw = {k: self._numeric_tf(k) for k in keys}
        out = {}
        for k, (num, den) in raw.items():
            num = np.trim_zeros(num, "f")
            out[k] = (num if num.size else np.zeros(1)), den
        return out

    @cached_property
    def _tf_common(self) -> tuple[float, np.ndarray]:
        """``(det M, poly(A))``: the scale and ss2tf's denominator, the same for every key."""
        return float(np.linalg.det(self.matrices[0])), np.poly(self.state_space[0])

    @cached_property
    def _single_outputs(self) -> dict[str, OutputMatrices]:
        return {}

    def _numeric_tf(self, key: str) -> tuple[np.ndarray, np.ndarray]:
        out, inp = _split_key(self.model, key)
        A, Bu, Bw, _ = self.state_space
        if out not in self._single_outputs:
            self._single_outputs[out] = self.outputs((out,))
        om = self._single_outputs[out]
        nu = len(self.model.actuators)
        j = self.model.input_names.index(inp)
        lead, den = self._tf_common  # det Z(s) has leading coefficient det M
        if j < nu:
            num = _ss2tf_num(A, Bu[:, [j]], om.Cx, om.Du[:, [j]], den)[0]
        else:
            k = j - nu
            nw = _ss2tf_num(A, Bw[:, [k]], om.Cx, om.Dw[:, [k]], den)
            num = np.polyadd(np.append(nw[0], 0.0), om.Er[0, k] * den)
        num = np.asarray(num, dtype=float) * lead
        den = np.asarray(den, dtype=float) * lead
        # round-off of exact zeros: compare coefficients in units of the root radius rho
        rho = abs(den[-1] / den[0]) ** (1.0 / (len(den) - 1))
        scaled = np.abs(num) * rho ** np.arange(len(num) - 1, -1, -1.0)
        num[scaled <= 1e-9 * scaled.max()] = 0.0
        return num, den

    def characteristic_polynomial(self) -> np.ndarray:
        """det(M s^2 + C s + K), descending powers (symbolic kernel or det M * poly(poles))."""
        if self.model.symbolic:
            return KM.characteristic_polynomial(self.model)(*self.vehicle.values)
        lead = float(np.linalg.det(self.matrices[0]))
        return lead * np.real(np.poly(self.poles))

    def hurwitz_stable(self) -> bool:
        """Routh-Hurwitz test on the numeric characteristic polynomial (all leading minors > 0)."""
        return bool(all(m > 0 for m in hurwitz_minors(self.characteristic_polynomial())))

    def to_control(self, outputs=None):
        """The system as a python-control ``StateSpace`` from the actuators and road *elevations*.

        States ``(q, q_dot)`` with ``q_dot`` standing for ``q' - M^-1 Gc r`` (equal to q'
        without damping to the road), inputs :attr:`Model.input_names`, outputs the model's
        names; its transfer functions are :meth:`transfer_function`'s.

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names (default: every output that is proper from the road elevation).

        Returns
        -------
        control.StateSpace
            Named ``model.name``; python-control's ``poles``, ``dcgain`` and
            ``frequency_response`` apply.

        Raises
        ------
        InputError
            A named output passes the road velocity straight through (its transfer function
            from the road elevation is improper, e.g. a body acceleration with a damper to the road).

        Examples
        --------
        >>> from qcar_sym.analysis.lti import linear_model
        >>> from qcar_sym.models.vehicle import Vehicle
        >>> sys = linear_model(Vehicle.default("quarter")).to_control(["zk", "body_acc"])
        >>> sys.input_labels, sys.output_labels, sys.state_labels
        (['fa', 'zr'], ['zk', 'body_acc'], ['zk', 'zp', 'zk_dot', 'zp_dot'])
        """
        import control

        from qcar_sym.errors import InputError

        m = self.model
        names = m.output_names if outputs is None else tuple(outputs)
        for o in names:
            m.output(o)
        M, C, K, F, Gk, Gc = self.matrices
        R = KM.output_rows(m, names)(*self.vehicle.values, self.g)
        n, Minv = M.shape[0], np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        G = Minv @ Gc
        B = np.block([[np.zeros_like(F), G], [Minv @ F, Minv @ (Gk - C @ G)]])
        Cx = np.hstack([R["Cq"] - R["Ca"] @ Minv @ K, R["Cv"] - R["Ca"] @ Minv @ C])
        Dw = R["Drd"] + R["Ca"] @ G  # coefficient of the road velocity
        scale = max(1.0, float(np.abs(Cx).max(initial=0.0)))
        keep = [i for i in range(len(names)) if not np.any(np.abs(Dw[i]) > 1e-12 * scale)]
        if outputs is not None and len(keep) < len(names):
            bad = names[next(i for i in range(len(names)) if i not in keep)]
            raise InputError(
                f"output {bad!r} of model {m.name!r} passes the road velocity straight through: "
                "its transfer function from the road elevation is improper (not a state space)"
            )
        Dr = R["Dr"] + R["Ca"] @ Minv @ Gk + Cx[:, n:] @ G
        D = np.hstack([R["Du"] + R["Ca"] @ Minv @ F, Dr])
        q = list(m.coordinate_names)
        return control.ss(
            A,
            B,
            Cx[keep],
            D[keep],
            states=q + [f"{c}_dot" for c in q],
            inputs=list(m.input_names),
            outputs=[names[i] for i in keep],
            name=m.name,
        )


def _ss2tf_num(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, den: np.ndarray) -> np.ndarray:
    """Numerators of ``scipy.signal.ss2tf`` of one input (B, D one column; ``den = poly(A)``),
    the same operations and numbers.

    Here so that the numeric transfer functions (the full car's ``analyse``) do not import
    ``scipy.signal`` (about half a second of start-up: its stats and docstring machinery).
    """
    num = np.empty((C.shape[0], A.shape[0] + 1))
    for k in range(C.shape[0]):
        num[k] = np.poly(A - np.dot(B, np.atleast_2d(C[k, :]))) + (D[k] - 1) * den
    return num


def _split_key(model, key: str) -> tuple[str, str]:
    out, sep, inp = str(key).partition("/")
    if not sep:
        raise UnknownName(f"transfer function must be 'output/input', got {key!r}")
    model.output(out)
    if inp not in model.input_names:
        raise UnknownName(
            f"unknown input {inp!r} of model {model.name!r}; known: {', '.join(model.input_names)}"
        )
    return out, inp


def linear_model(vehicle, g: float = GRAVITY) -> LinearModel:
    """The :class:`LinearModel` of a design.

    Parameters
    ----------
    vehicle : Vehicle or QuarterCar
        A :class:`~qcar_sym.models.vehicle.Vehicle` of any model, or a
        :class:`~qcar_sym.models.params.QuarterCar` (the quarter model, ct = 0).
    g : float
        Gravity [m/s^2]; it scales the tyre-load ratios.

    Examples
    --------
    >>> from qcar_sym.analysis.lti import linear_model
    >>> from qcar_sym.models.params import QuarterCar
    >>> linear_model(QuarterCar.paper()).vehicle.as_dict()["ct"]
    0.0
    """
    if isinstance(vehicle, QuarterCar):
        vehicle = Vehicle.from_mapping("quarter", vehicle.as_dict())
    return LinearModel(vehicle, g)


def _linear(design) -> LinearModel:
    """``design`` itself if it is a :class:`LinearModel`, else its :func:`linear_model`."""
    return design if isinstance(design, LinearModel) else linear_model(design)
