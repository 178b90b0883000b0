"""Design sweeps: many designs x road seeds of one model and controller, run in chunks.

:func:`sweep` draws the designs (:func:`design_points`: a Latin hypercube or a grid over
the varied parameters, the others at the model's defaults or given values), runs every
design on road seeds ``0 .. seeds - 1`` and returns a :class:`SweepTable` (one row per
simulation: ``design, seed``, every parameter of the model, every metric).

Work is cut into chunks of simulations (``chunk``, default 64); one task is one chunk,
run by :func:`run_chunk` as one batch of :func:`qcar_sym.simulation.batch_simulate.simulate_batch_roads`.
Where it runs:

* in this process (``workers=1``, or a single chunk);
* local processes (default; ``concurrent.futures.ProcessPoolExecutor``, ``workers``
  processes, default the number of cores);
* a dask.distributed cluster (``scheduler="tcp://HOST:PORT"``; distributed is imported
  only then).

The rows do not depend on where they ran: a chunk's result is a function of its
designs and seeds alone.

Metrics: for the quarter car those of ``simulate --json`` (:func:`qcar_sym.analysis.metrics.summary`:
``body_acc_rms_m_s2``, ..., ``comfort_class``); for the other models
:meth:`qcar_sym.simulation.model_simulate.ModelResponse.metrics` (``<output>_rms``, ``<output>_peak``
of every output, ``<actuator>_rms_N``, ``<actuator>_peak_N`` of every force).
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Callable, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from qcar_sym.errors import InputError
from qcar_sym.models import get as get_model
from qcar_sym.models.vehicle import Vehicle

__all__ = ["SAMPLINGS", "SweepSpec", "SweepTable", "design_points", "run_chunk", "sweep"]

SAMPLINGS = ("lhs", "grid")
#: Simulations per task (one batch through the closed loop).
DEFAULT_CHUNK = 64
#: Default total time [s] to connect to a dask scheduler and finish its handshake.
SCHEDULER_TIMEOUT = 10.0


def design_points(
    model,
    vary: Mapping[str, tuple[float, float]],
    designs: int,
    sampling: str = "lhs",
    sampling_seed: int = 0,
    params: Mapping[str, float] | None = None,
) -> list[Vehicle]:
    """The designs of a sweep, validated.

    ``lhs``: ``designs`` points of a Latin hypercube over the ``vary`` box
    (``scipy.stats.qmc.LatinHypercube(d, rng=numpy.random.default_rng(sampling_seed))``);
    ``grid``: ``designs`` evenly spaced values per varied parameter (ends included), every
    combination, the first varied parameter slowest.  The other parameters are ``params``
    or the model's defaults.

    Parameters
    ----------
    model : str or Model
    vary : Mapping
        Parameter name -> (low, high) [SI].
    designs : int
        Number of designs (``grid``: per parameter).
    sampling : str
        ``"lhs"`` or ``"grid"``.
    sampling_seed : int
        Seed of the Latin hypercube.
    params : Mapping, optional
        Values of the other parameters [SI].

    Examples
    --------
    >>> from qcar_sym.simulation.sweep import design_points
    >>> [v.as_dict()["cs"] for v in design_points("quarter", {"cs": (1000.0, 2000.0)}, 3, "grid")]
    [1000.0, 1500.0, 2000.0]
    """
    m = get_model(model)
    if sampling not in SAMPLINGS:
        raise InputError(f"sampling must be one of {', '.join(SAMPLINGS)}, got {sampling!r}")
    if not vary:
        raise InputError("vary must name at least one parameter with its range LO:HI")
    if int(designs) != designs or designs < 1:
        raise InputError(f"designs must be an integer >= 1, got {designs!r}")
    params = dict(params or {})
    base = Vehicle.from_mapping(m, params)
    names = list(vary)
    for name in names:
        if name not in m.parameter_names:
            raise InputError(
                f"unknown parameter {name!r} of model {m.name!r}; known: {', '.join(m.parameter_names)}"
            )
        if name in params:
            raise InputError(f"{name} is both varied and fixed: give it to vary or to params, not both")
        lo, hi = (float(x) for x in vary[name])
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"{name} = {lo:g}:{hi:g} is out of range: need finite LO < HI")
        for end in (lo, hi):
            base.replace(**{name: end})  # the model can evaluate both ends (one-line error otherwise)
    lo = np.array([float(vary[n][0]) for n in names])
    hi = np.array([float(vary[n][1]) for n in names])
    if sampling == "lhs":
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(names), rng=np.random.default_rng(int(sampling_seed))).random(
            int(designs)
        )
        pts = lo + (hi - lo) * u
    else:
        axes = [np.linspace(a, b, int(designs)) for a, b in zip(lo, hi, strict=True)]
        pts = np.array(list(itertools.product(*axes)))
    return [base.replace(**dict(zip(names, map(float, p), strict=True))) for p in pts]


@dataclass(frozen=True)
class SweepSpec:
    """Everything but the designs and seeds: the same for every chunk (picklable)."""

    model: str
    road: str
    controller: str = "passive"
    speed: float | None = None
    duration: float = 10.0
    fs: float = 1000.0
    tracks: str = "independent"
    engine: str = "auto"


def metric_names(model) -> tuple[str, ...]:
    """The metric columns of a model's sweep (see the module docstring)."""
    m = get_model(model)
    if m.name == "quarter":
        from qcar_sym.analysis.metrics import SUMMARY_KEYS

        return SUMMARY_KEYS
    names = [f"{o}_{s}" for o in m.output_names for s in ("rms", "peak")]
    names += [f"{a}_{s}_N" for a in m.actuator_names for s in ("rms", "peak")]
    return tuple(names)


def run_chunk(spec: SweepSpec, items) -> list[dict]:
    """Rows of one chunk: ``items`` are ``(design, seed, values)`` with ``values`` in the
    model's parameter order; every simulation of the chunk runs in one batch.

    Parameters
    ----------
    spec : SweepSpec
    items : sequence of tuple
        ``(design, seed, values)``.
    """
    from .batch_simulate import simulate_batch_roads

    m = get_model(spec.model)
    cars = [Vehicle(m, tuple(values)) for _, _, values in items]
    try:
        b = simulate_batch_roads(
            cars,
            [s for _, s, _ in items],
            spec.road,
            spec.controller,
            spec.duration,
            spec.fs,
            spec.speed,
            spec.tracks,
            spec.engine,
        )
    except (OverflowError, FloatingPointError, np.linalg.LinAlgError):
        raise InputError(
            f"--vary: a design among designs {items[0][0]}..{items[-1][0]} is outside what the closed loop "
            "resolves in floating point (a singular or overflowing matrix); narrow --vary to values within "
            "a few decades of the defaults"
        ) from None
    from qcar_sym.road.profiles import FLAT_ROAD

    rows = []
    for i, (d, s, _) in enumerate(items):
        peak = float(np.max(np.abs(b.r[i]))) if b.r[i].size else 0.0
        if not peak > FLAT_ROAD:  # NaN too
            raise InputError(
                f"--road {spec.road}: the road is flat (zr = 0) in the simulated window of design {d}, "
                f"seed {s} (max |zr| = {peak:.3g} m <= {FLAT_ROAD:g} m): simulate longer (--duration) "
                f"or slower (--speed)"
            )
        try:  # a state that left floating point gives NaN metrics (aw = nan): the design is the cause
            if not (np.all(np.isfinite(b.x[i])) and np.all(np.isfinite(b.u[i]))):
                raise InputError("the state is not finite")
            metrics = b.summary(i) if m.name == "quarter" else b.metrics(i)
            bad = next(
                (k for k, v in metrics.items() if not isinstance(v, str) and not math.isfinite(v)), None
            )
            if bad is not None:
                raise InputError(f"{bad} = {metrics[bad]} is not finite")
        except InputError as exc:
            raise InputError(
                f"--vary: design {d} ({', '.join(f'{k} = {v:g}' for k, v in cars[i].as_dict().items())}), "
                f"seed {s}: {str(exc).split(':')[0]}: the design is outside what the closed loop resolves "
                "in floating point; narrow --vary to values within a few decades of the defaults"
            ) from None
        rows.append({"design": int(d), "seed": int(s), "parameters": cars[i].as_dict(), "metrics": metrics})
    return rows


@dataclass
class SweepTable:
    """Rows of a sweep as typed columns: ``design``, ``seed`` (int), the parameters and the
    metrics (float; ``comfort_class`` str), in row order.

    ``table["cs"]`` is a column, ``len(table)`` the number of rows, :meth:`rows` the
    ``--json`` rows, :meth:`to_csv` the CSV text of ``--out``.
    """

    parameter_names: tuple[str, ...]
    metric_names: tuple[str, ...]
    columns: dict[str, np.ndarray] = field(default_factory=dict)

    @classmethod
    def _from_rows(cls, model, rows) -> SweepTable:
        m = get_model(model)
        mnames = metric_names(m)
        rows = sorted(rows, key=lambda r: (r["design"], r["seed"]))
        cols = {
            "design": np.array([r["design"] for r in rows], dtype=int),
            "seed": np.array([r["seed"] for r in rows], dtype=int),
        }
        for p in m.parameter_names:
            cols[p] = np.array([r["parameters"][p] for r in rows], dtype=float)
        for k in mnames:
            vals = [r["metrics"][k] for r in rows]
            cols[k] = np.array(vals, dtype=object if vals and isinstance(vals[0], str) else float)
        return cls(m.parameter_names, mnames, cols)

    @property
    def names(self) -> tuple[str, ...]:
        return ("design", "seed", *self.parameter_names, *self.metric_names)

    def __len__(self) -> int:
        return len(self.columns["design"])

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def rows(self) -> list[dict]:
        """``[{"design": i, "seed": s, "parameters": {...}, "metrics": {...}}, ...]`` (plain Python)."""
        return [
            {
                "design": int(self.columns["design"][i]),
                "seed": int(self.columns["seed"][i]),
                "parameters": {p: float(self.columns[p][i]) for p in self.parameter_names},
                "metrics": {k: _plain(self.columns[k][i]) for k in self.metric_names},
            }
            for i in range(len(self))
        ]

    def to_csv(self) -> str:
        """Header and every row (the format of ``sweep --out``)."""
        return csv_header(self.parameter_names, self.metric_names) + csv_lines(
            self.rows(), self.parameter_names, self.metric_names
        )

    def where(self, **equal) -> SweepTable:
        """The rows whose columns equal the given values (e.g. ``where(design=3)``).

        Parameters
        ----------
        **equal
            Column name -> value.
        """
        keep = np.ones(len(self), dtype=bool)
        for k, v in equal.items():
            keep &= self.columns[k] == v
        return SweepTable(
            self.parameter_names, self.metric_names, {k: c[keep] for k, c in self.columns.items()}
        )


def _plain(v):
    return v if isinstance(v, str) else float(v)


def csv_header(parameter_names, metric_names) -> str:
    return ",".join(("design", "seed", *parameter_names, *metric_names)) + "\n"


def csv_lines(rows, parameter_names, metric_names) -> str:
    """CSV text of rows; floats in ``repr`` (round-trip exact)."""
    out = []
    for r in rows:
        vals = [str(r["design"]), str(r["seed"])]
        vals += [repr(float(r["parameters"][p])) for p in parameter_names]
        for k in metric_names:
            v = r["metrics"][k]
            vals.append(v if isinstance(v, str) else repr(float(v)))
        out.append(",".join(vals) + "\n")
    return "".join(out)


class _Staging:
    """The rows of ``out`` as they come: a temporary file beside it, chunk by chunk, moved
    onto ``out`` only when the sweep ends (or is interrupted: the finished chunks).

    A sweep that fails leaves an existing ``out`` as it was and no temporary file; a write
    error (a full disk) fails the sweep, so no half-written row ever reaches ``out``.
    """

    def __init__(self, out, header: str):
        import tempfile

        from qcar_sym.io import WriteError

        self.out = Path(out)
        try:
            fd, tmp = tempfile.mkstemp(dir=self.out.parent, prefix=f".{self.out.name}.", suffix=".partial")
        except OSError as exc:
            raise WriteError(exc.errno, exc.strerror, str(out)) from exc
        os.close(fd)
        self.path = Path(tmp)
        self.append(header)

    def append(self, text: str) -> None:
        """Whole lines, one ``write(2)`` loop per chunk."""
        from qcar_sym.io import WriteError

        data = memoryview(text.encode("utf-8"))
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
            try:
                while data:
                    data = data[os.write(fd, data) :]
            finally:
                os.close(fd)
        except OSError as exc:
            self.discard()
            raise WriteError(exc.errno, exc.strerror, str(self.out)) from exc

    def commit(self) -> None:
        from qcar_sym.io import WriteError

        try:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.path, 0o666 & ~umask)  # mkstemp creates 0600: the usual mode
            os.replace(self.path, self.out)
        except OSError as exc:
            self.discard()
            raise WriteError(exc.errno, exc.strerror, str(self.out)) from exc

    def discard(self) -> None:
        self.path.unlink(missing_ok=True)


#: Thread counts of the BLAS libraries in worker processes (unless the user set them):
#: one process per core, each single-threaded, as dask's worker processes do.
_BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


@contextmanager
def _single_threaded_blas():
    """Environment of the worker processes spawned inside: BLAS on one thread each (small
    matrices only; many threads per process on busy cores make a 6 x 6 expm 100x slower)."""
    added = [k for k in _BLAS_THREADS if k not in os.environ]
    os.environ.update(dict.fromkeys(added, "1"))
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


def _ignore_sigint() -> None:  # worker processes: Ctrl-C is the parent's to handle
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def chunks_of(designs: list[Vehicle], seeds: int, chunk: int) -> list[list[tuple]]:
    """``(design, seed, values)`` of every simulation, design-major, cut into chunks."""
    items = [(d, s, v.values) for d, v in enumerate(designs) for s in range(int(seeds))]
    return [items[i : i + chunk] for i in range(0, len(items), chunk)]


def sweep(
    model="quarter",
    vary: Mapping[str, tuple[float, float]] | None = None,
    designs: int = 8,
    sampling: str = "lhs",
    sampling_seed: int = 0,
    seeds: int = 1,
    params: Mapping[str, float] | None = None,
    road: str = "iso8608:C",
    controller: str = "passive",
    speed: float | None = None,
    duration: float = 10.0,
    fs: float = 1000.0,
    tracks: str = "independent",
    scheduler: str | None = None,
    scheduler_timeout: float = SCHEDULER_TIMEOUT,
    workers: int | None = None,
    chunk: int = DEFAULT_CHUNK,
    engine: str = "auto",
    out=None,
    on_chunk: Callable[[int, int], None] | None = None,
) -> SweepTable:
    """Run a sweep and return its :class:`SweepTable` (see the module docstring).

    ``out``: a CSV file; the rows go, as the chunks finish (header first, then each chunk's
    whole rows in one append, in chunk order), to a temporary file beside it that
    replaces ``out`` when the sweep ends, so a sweep that fails (bad input found late, a
    full disk, a lost cluster) leaves an existing ``out`` as it was.  ``on_chunk(done,
    total)`` is called after each chunk with the number of simulations done.  On
    ``KeyboardInterrupt`` the chunks already finished are in ``out`` and the interrupt
    propagates.

    Parameters
    ----------
    model, vary, designs, sampling, sampling_seed, params
        As :func:`design_points` (``vary`` default: none).
    road, controller, speed, duration, fs, tracks, engine
        As :func:`~qcar_sym.simulation.batch_simulate.simulate_batch_roads`.
    seeds, workers, chunk : int
        Road seeds per design, local worker processes, simulations per chunk.
    scheduler, scheduler_timeout : str, float
        Dask scheduler address and its connection timeout [s] (default: local).
    out, on_chunk : str or pathlib.Path, callable
        CSV file of the rows and ``on_chunk(done, total)``, as above.

    Examples
    --------
    >>> from qcar_sym.simulation.sweep import sweep
    >>> t = sweep("quarter", {"cs": (1000.0, 2000.0)}, designs=2, sampling="grid", seeds=2,
    ...           road="iso8608:C", controller="skyhook", duration=1.0, workers=1)
    >>> len(t), t["design"].tolist(), t["seed"].tolist()
    (4, [0, 0, 1, 1], [0, 1, 0, 1])
    """
    m = get_model(model)
    key = _checked_options(controller, engine, seeds, chunk, workers)
    cars = design_points(m, vary or {}, designs, sampling, sampling_seed, params)
    spec = SweepSpec(m.name, str(road), key, speed, float(duration), float(fs), tracks, engine)
    # fail fast on the road, speed, duration and fs (one cheap road of the first design)
    from .model_simulate import road_signals

    road_signals(cars[0], spec.road, spec.duration, spec.fs, spec.speed, 0, spec.tracks)
    tasks = chunks_of(cars, seeds, int(chunk))
    rows = _Collector(out, m.parameter_names, metric_names(m), sum(len(c) for c in tasks), on_chunk)
    try:
        if scheduler is not None:
            _run_dask(scheduler, spec, tasks, rows.finished, scheduler_timeout)
        elif (workers or os.cpu_count() or 1) == 1 or len(tasks) == 1:
            for i, items in enumerate(tasks):
                rows.finished(i, run_chunk(spec, items))
        else:
            _run_processes(workers or min(os.cpu_count() or 1, len(tasks)), spec, tasks, rows.finished)
    except KeyboardInterrupt:
        rows.flush(len(tasks))
        raise
    except BaseException:
        rows.discard()
        raise
    rows.commit()
    return SweepTable._from_rows(m, rows.rows())


def _checked_options(controller, engine, seeds, chunk, workers) -> str:
    """The controller's key, once the controller, engine, seeds, chunk and workers are valid."""
    from qcar_sym.control.baselines import CONTROLLERS

    from .batch_simulate import ENGINES

    key = str(controller).strip().lower()
    if key not in CONTROLLERS:
        raise InputError(
            f"controller {controller!r} is unknown: controller must be one of {', '.join(CONTROLLERS)}"
        )
    if engine not in ENGINES:
        raise InputError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    if int(seeds) != seeds or seeds < 1:
        raise InputError(f"seeds must be an integer >= 1, got {seeds!r}")
    if int(chunk) != chunk or chunk < 1:
        raise InputError(f"chunk must be an integer >= 1, got {chunk!r}")
    if workers is not None and (int(workers) != workers or workers < 1):
        raise InputError(f"workers must be an integer >= 1, got {workers!r}")
    return key


class _Collector:
    """The rows of the finished chunks; with ``out``, appended in chunk order to its
    :class:`_Staging` file (the header first), and ``on_chunk(done, total)`` told after
    each chunk."""

    def __init__(self, out, pnames, mnames, total: int, on_chunk):
        self.out, self.pnames, self.mnames = out, pnames, mnames
        self.total, self.on_chunk = total, on_chunk
        self.results: dict[int, list[dict]] = {}
        self.written = 0
        self.done = 0
        self.staging = _Staging(out, csv_header(pnames, mnames)) if out is not None else None

    def finished(self, i: int, rows: list[dict]) -> None:
        self.results[i] = rows
        self.done += len(rows)
        while self.staging is not None and self.written in self.results:  # keep chunk order
            self.staging.append(csv_lines(self.results[self.written], self.pnames, self.mnames))
            self.written += 1
        if self.on_chunk is not None:
            self.on_chunk(self.done, self.total)

    def flush(self, n_tasks: int) -> None:
        """After an interrupt: the finished chunks not yet written, in order, onto ``out``."""
        if self.staging is None:
            return
        for i in sorted(k for k in self.results if k >= self.written):
            self.staging.append(csv_lines(self.results[i], self.pnames, self.mnames))
        self.written = n_tasks
        self.staging.commit()

    def commit(self) -> None:
        """The sweep ended: the staged rows replace ``out``."""
        if self.staging is not None:
            self.staging.commit()

    def discard(self) -> None:
        """The sweep failed: ``out`` stays as it was."""
        if self.staging is not None:
            self.staging.discard()

    def rows(self) -> list[dict]:
        return [r for i in sorted(self.results) for r in self.results[i]]


def _run_processes(workers, spec, tasks, finished) -> None:
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    ctx = mp.get_context("spawn")  # no fork of a process that may hold threads (BLAS, numba)
    ex = ProcessPoolExecutor(max_workers=int(workers), mp_context=ctx, initializer=_ignore_sigint)
    try:
        with _single_threaded_blas():  # the workers start at the first submit
            pending = {ex.submit(run_chunk, spec, items): i for i, items in enumerate(tasks)}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in sorted(done, key=pending.get):
                finished(pending.pop(f), f.result())
    finally:
        ex.shutdown(wait=True, cancel_futures=True)


def _connect(address: str, timeout: float):
    """A :class:`distributed.Client` of ``address``, or one-line :class:`InputError` when no
    dask scheduler answers within ``timeout`` seconds in all (the TCP connect and the
    handshake: a peer that accepts and never answers), or the peer is not one (a server
    that answers with other bytes: distributed then misreads a frame length)."""
    import threading

    from distributed import Client

    box: dict = {}

    def connect():
        try:
            box["client"] = Client(address, timeout=timeout)
        except BaseException as exc:  # noqa: BLE001 (reported below as one line)
            box["error"] = exc

    worker = threading.Thread(target=connect, name="qcar_sym-dask-connect", daemon=True)
    worker.start()
    worker.join(timeout)
    if worker.is_alive():
        raise InputError(
            f"--scheduler {address!r}: no dask scheduler answered within {timeout:g} s "
            f"(--scheduler-timeout): is it a dask scheduler, and is it running?"
        )
    if "error" in box:
        exc = box["error"]
        why = " ".join(str(exc).split())[:200] or type(exc).__name__
        if isinstance(exc, (OSError, TimeoutError)):
            raise InputError(f"--scheduler {address!r}: cannot connect ({why})") from None
        raise InputError(
            f"--scheduler {address!r}: the peer does not speak the dask protocol ({type(exc).__name__}: {why})"
        ) from None
    return box["client"]


def _run_dask(address, spec, tasks, finished, timeout: float = SCHEDULER_TIMEOUT) -> None:
    try:
        from distributed import as_completed
    except ImportError:
        raise InputError("--scheduler needs dask.distributed (pip install distributed)") from None
    address = str(address)
    client = _connect(address, float(timeout))
    try:
        futures = [client.submit(run_chunk, spec, items, pure=False) for items in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for f in as_completed(futures):
                finished(index[f.key], f.result())
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        client.close()
