"""Closed-loop simulation of any model with one controller per actuator (Figs. 13-19, generic).

The state is ``x = (q - Q r, q')`` of :mod:`qcar_sym.analysis.lti`, driven by the actuator forces
u (zero-order hold over each sample, the controller runs at fs) and the road velocities
w = r'.  The road is held first-order (linear between samples), so w is constant over
each sample and one matrix exponential steps the plant exactly:
``x[k+1] = Phi x[k] + Gu u[k] + Gw w[k]``.  For the quarter car this is the same sampled
system as :mod:`qcar_sym.simulation.simulate` (tests compare them to 1e-9).

Rear contacts see the front profile delayed by (x_front - x)/V; the profile is
synthesised over duration + the largest delay and its time origin is at the rearmost
contact.  The full car's left and right tracks are independent draws of the same road
class (``tracks="independent"``) or one profile (``"correlated"``).

Controllers (``make_model_controller``), each called as ``ctrl(meas) -> u`` with per
actuator arrays of the body-point acceleration (spring, damper and road part, as
``acc_input="suspension"`` of :mod:`qcar_sym.simulation.simulate`), body-point velocity and
deflection velocity:

* ``passive``: u = 0;
* ``skyhook``: u_i = -c_i v_i, c_i = 2 sqrt(k_i m_i) with m_i the body mass seen at the
  body point (1 / (b M^-1 b^T)) and k_i the stiffness across the actuator with every other
  coordinate free (1 / (w K^-1 w^T)); for the quarter car 2 sqrt(k1 m1); saturated;
* ``fuzzy``: the paper's FLC at each corner on (acceleration, velocity, deflection velocity);
* ``lqr``: full-state feedback from ``control.lqr`` with Bryson weights on the model's
  RMS outputs (accelerations 1 m/s^2 or 1 rad/s^2, travel 0.05 m, tyre-load ratio 1) and
  on each force (4000 N); for the quarter car the weights of :class:`qcar_sym.control.baselines.LQR`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from qcar_sym.analysis.lti import linear_model
from qcar_sym.analysis.metrics import G, peak, rms
from qcar_sym.control.baselines import CONTROLLERS, FORCE_LIMIT
from qcar_sym.errors import InputError
from qcar_sym.kernels import model as KM
from qcar_sym.models.vehicle import Vehicle

__all__ = [
    "LoopParts",
    "ModelResponse",
    "initial_state",
    "loop_parts",
    "make_model_controller",
    "road_signals",
    "road_velocities",
    "sampled_outputs",
    "simulate_model",
    "simulate_model_road",
]

_SCALE = {"acceleration": 1.0, "travel": 0.05, "tyre_load": 1.0}


@dataclass
class ModelResponse:
    """Sampled closed-loop response of any model (SI; outputs with the held forces)."""

    t: np.ndarray
    r: np.ndarray  # (n, m_r) road elevation under each contact
    x: np.ndarray  # (n, 2 dof) state (q - Q r, q')
    u: np.ndarray  # (n, m_u) actuator forces
    outputs: dict = field(default_factory=dict)
    vehicle: Vehicle | None = None
    fs: float = 1000.0
    controller: str = ""
    road: str = ""

    def metrics(self) -> dict[str, float]:
        """RMS and peak of every output (``<output>_rms``, ``<output>_peak``) and of each force."""
        out = {}
        for k, y in self.outputs.items():
            out[f"{k}_rms"] = rms(y)
            out[f"{k}_peak"] = peak(y)
        for i, a in enumerate(self.vehicle.model.actuator_names):
            out[f"{a}_rms_N"] = rms(self.u[:, i])
            out[f"{a}_peak_N"] = peak(self.u[:, i])
        return out


class _Sensors:
    """Per-actuator measurement rows: ``meas = S x + Sw w + Sr r`` (acc, vel, defl vel)."""

    def __init__(self, lm):
        M, C, K, F, Gk, Gc = lm.matrices
        acts, Bp, Wd = KM.sensor_rows(lm.model)(*lm.vehicle.values)
        if acts != lm.model.actuator_names:
            raise InputError(f"model {lm.model.name!r} gives no body point for every actuator")
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        Z = np.zeros_like(Bp)
        self.acc = np.hstack([-Bp @ Minv @ K, -Bp @ Minv @ C])
        self.acc_w = Bp @ Minv @ Gc
        self.vel = np.hstack([Z, Bp])
        self.defl = np.hstack([Z, Wd])
        self.body_point, self.deflection, self.n = Bp, Wd, n


class _Passive:
    name = "passive"

    def __init__(self, m_u):
        self.zero = np.zeros(m_u)

    def __call__(self, acc, vel, defl, x):
        return self.zero


class _Skyhook:
    name = "skyhook"

    def __init__(self, lm, sensors, limit=FORCE_LIMIT):
        M, _, K, *_ = lm.matrices
        m_eff = 1.0 / np.einsum("ij,jk,ik->i", sensors.body_point, np.linalg.inv(M), sensors.body_point)
        k_eff = 1.0 / np.einsum("ij,jk,ik->i", sensors.deflection, np.linalg.inv(K), sensors.deflection)
        self.c_sky = 2.0 * np.sqrt(k_eff * m_eff)
        self.limit = float(limit)

    def __call__(self, acc, vel, defl, x):
        return np.clip(-self.c_sky * vel, -self.limit, self.limit)


class _Fuzzy:
    name = "fuzzy"

    def __init__(self, m_u, flc=None):
        from qcar_sym.control.flc import FuzzyController

        self.flc = FuzzyController() if flc is None else flc
        self.m_u = m_u

    def __call__(self, acc, vel, defl, x):
        f = self.flc
        return np.array([f(acc[i], vel[i], defl[i]) for i in range(self.m_u)])


class _LQR:
    name = "lqr"

    def __init__(self, lm, f0=FORCE_LIMIT, limit=FORCE_LIMIT):
        import control

        A, Bu, _, _ = lm.state_space
        names = lm.model.rms_outputs
        om = lm.outputs(names)
        scale = np.array([_SCALE[lm.model.output(o).kind] for o in names])
        Cs, Ds = om.Cx / scale[:, None], om.Du / scale[:, None]
        Q = Cs.T @ Cs
        N = Cs.T @ Ds
        R = Ds.T @ Ds + np.eye(Bu.shape[1]) / f0**2
        K, _, _ = control.lqr(A, Bu, Q, R, N)
        self.K = np.asarray(K)
        self.limit = float(limit)

    def __call__(self, acc, vel, defl, x):
        return np.clip(-(self.K @ x), -self.limit, self.limit)


def make_model_controller(name: str, lm, sensors=None, **options):
    """Controller by name (``passive``, ``fuzzy``, ``skyhook``, ``lqr``), one per actuator."""
    key = str(name).strip().lower()
    m_u = len(lm.model.actuators)
    if key == "passive":
        return _Passive(m_u)
    if key == "fuzzy":
        from qcar_sym.control.flc import FuzzyController

        return _Fuzzy(m_u, FuzzyController(**options) if options else None)
    if key == "skyhook":
        return _Skyhook(lm, sensors or _Sensors(lm), **options)
    if key == "lqr":
        return _LQR(lm, **options)
    raise InputError(f"controller {name!r} is unknown: controller must be one of {', '.join(CONTROLLERS)}")


def _discretise(A, Bu, Bw, fs):
    n, mu, mw = A.shape[0], Bu.shape[1], Bw.shape[1]
    Maug = np.zeros((n + mu + mw, n + mu + mw))
    Maug[:n, :n] = A
    Maug[:n, n : n + mu] = Bu
    Maug[:n, n + mu :] = Bw
    E = sla.expm(Maug / fs)
    return E[:n, :n], E[:n, n : n + mu], E[:n, n + mu :]


def simulate_model(vehicle: Vehicle, r, fs: float, controller="passive", g: float = G) -> ModelResponse:
    """Run a controller over road samples ``r`` (n, m_r) [m] at fs [Hz].

    The car starts at rest with q = 0, as :func:`qcar_sym.simulation.simulate.simulate` does (a road
    that does not start at zero height is a step at t = 0).

    Examples
    --------
    >>> import numpy as np
    >>> from qcar_sym.simulation.model_simulate import simulate_model
    >>> from qcar_sym.models.vehicle import Vehicle
    >>> r = np.zeros((4000, 2)); r[50:, :] = 0.01  # a 1 cm step under both axles
    >>> resp = simulate_model(Vehicle.default("half"), r, fs=1000.0)
    >>> f"{resp.outputs['zs'][-1] * 1e3:.3f} mm, peak {resp.outputs['zs'].max() * 1e3:.2f} mm"
    '10.000 mm, peak 12.78 mm'
    """
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"fs must be > 0 Hz and finite, got {fs!r}")
    m = vehicle.model
    r = np.asarray(r, dtype=float)
    if r.ndim != 2 or r.shape[1] != len(m.roads) or r.shape[0] < 2 or not np.all(np.isfinite(r)):
        raise InputError(
            f"r must be a finite array of shape (n >= 2, {len(m.roads)}) [m] ({', '.join(m.road_names)})"
        )
    parts = loop_parts(vehicle, fs, controller, g)
    lm, sensors, ctrl, Phi, Gu, Gw = parts
    A = lm.state_space[0]
    n = r.shape[0]
    w = road_velocities(r, fs)
    X = np.empty((n, A.shape[0]))
    U = np.empty((n, Gu.shape[1]))
    x = initial_state(lm, r)
    road = w @ Gw.T
    Sa, Saw, Sv, Sd = sensors.acc, sensors.acc_w, sensors.vel, sensors.defl
    for k in range(n):
        X[k] = x
        acc = Sa @ x + Saw @ w[k]
        u = np.asarray(ctrl(acc, Sv @ x, Sd @ x, x), dtype=float)
        U[k] = u
        x = Phi @ x + Gu @ u + road[k]
    outputs = sampled_outputs(lm, X, U, w, r)
    return ModelResponse(
        t=np.arange(n) / fs,
        r=r,
        x=X,
        u=U,
        outputs=outputs,
        vehicle=vehicle,
        fs=fs,
        controller=getattr(ctrl, "name", str(controller)),
    )


@dataclass(frozen=True)
class LoopParts:
    """What one closed loop needs: linear model, sensors, controller and the exact step."""

    lm: object
    sensors: _Sensors
    controller: object
    Phi: np.ndarray
    Gu: np.ndarray
    Gw: np.ndarray

    def __iter__(self):
        return iter((self.lm, self.sensors, self.controller, self.Phi, self.Gu, self.Gw))


def loop_parts(vehicle: Vehicle, fs: float, controller="passive", g: float = G, **options) -> LoopParts:
    """The pieces :func:`simulate_model` steps with (also used by :mod:`qcar_sym.simulation.batch_simulate`)."""
    lm = linear_model(vehicle, g)
    A, Bu, Bw, _ = lm.state_space
    sensors = _Sensors(lm)
    ctrl = (
        make_model_controller(controller, lm, sensors, **options)
        if isinstance(controller, str)
        else controller
    )
    Phi, Gu, Gw = _discretise(A, Bu, Bw, float(fs))
    return LoopParts(lm, sensors, ctrl, Phi, Gu, Gw)


def road_velocities(r, fs: float) -> np.ndarray:
    """w = r' of the first-order hold, constant over each sample (last sample 0); ``r`` (..., n, m_r)."""
    r = np.asarray(r, dtype=float)
    pad = np.zeros(r.shape[:-2] + (1, r.shape[-1]))
    return np.concatenate([np.diff(r, axis=-2) * fs, pad], axis=-2)


def initial_state(lm, r) -> np.ndarray:
    """At rest with q = 0 (static equilibrium on a road at zero height, as qcar_sym.simulation.simulate):
    x = (q - Q r, q') starts at (-Q r[0], 0)."""
    Q = lm.state_space[3]
    return np.concatenate([-Q @ np.asarray(r)[0], np.zeros(Q.shape[0])])


def sampled_outputs(lm, X, U, w, r) -> dict[str, np.ndarray]:
    """Every output of the model from sampled states, forces, road velocities and elevations."""
    om = lm.outputs()
    Y = X @ om.Cx.T + U @ om.Du.T + w @ om.Dw.T + r @ om.Er.T
    return {name: Y[..., i] for i, name in enumerate(om.names)}


def road_signals(
    vehicle: Vehicle,
    road: str,
    duration: float,
    fs: float,
    speed=None,
    seed: int = 0,
    tracks: str = "independent",
):
    """``(t, r, speed)``: the named road under every contact, with wheelbase delays (seeded)."""
    from qcar_sym.road.profiles import DEFAULT_SPEED, _times, road_profile

    m = vehicle.model
    rng = np.random.default_rng(seed)
    values = vehicle.as_dict()
    xs = np.array([c.x(values) for c in m.roads])
    # the speed of a named road is its default unless given (road_profile checks the name)
    name = str(road).strip().lower()
    v = (
        DEFAULT_SPEED.get("iso8608" if name.startswith("iso8608") else name, 1.0)
        if speed is None
        else float(speed)
    )
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"speed must be > 0 m/s and finite, got {speed!r}")
    delays = (xs.max() - xs) / v
    extra = float(delays.max())
    tracks_of = ["all"] * len(m.roads) if tracks == "correlated" else [c.track for c in m.roads]
    if tracks not in ("independent", "correlated"):
        raise InputError(f"tracks must be one of independent, correlated, got {tracks!r}")
    profiles = {}
    for tr in dict.fromkeys(tracks_of):
        tt, z, _ = road_profile(road, duration + extra, fs, v, rng)
        profiles[tr] = (tt, z)
    t = _times(duration, fs)
    n = t.size
    r = np.empty((n, len(m.roads)))
    for j, tr in enumerate(tracks_of):
        tt, z = profiles[tr]
        r[:, j] = np.interp(t + extra - delays[j], tt, z, left=0.0)
    return t, r, v


def simulate_model_road(
    vehicle: Vehicle,
    road: str,
    controller="passive",
    duration: float = 10.0,
    fs: float = 1000.0,
    speed=None,
    seed: int = 0,
    tracks: str = "independent",
) -> ModelResponse:
    """:func:`simulate_model` on a named road (bump, step, sine, iso8608:C) under every contact."""
    _, r, _ = road_signals(vehicle, road, duration, fs, speed, seed, tracks)
    resp = simulate_model(vehicle, r, fs, controller)
    resp.road = str(road)
    return resp
