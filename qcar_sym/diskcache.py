"""On-disk cache of derived expressions and generated kernel source, keyed on the source.

A kernel is derived in SymPy and lambdified once; the generated Python source (plus
the sizes the kernel needs to split its result) is stored as one JSON entry.  The key
is a hash of every file that takes part in deriving kernels (the symbol table, the
derivation and kernel modules, the model's own file) together with the SymPy and
Python versions and :data:`FORMAT`, so an entry written by another commit, another
SymPy or another Python is never used.  A cached kernel runs the same code as a fresh
one: a derived kernel is also compiled from the source text it stores, so the two
give bit-identical numbers.  Derived SymPy values (:func:`persistent`) are stored as
data (:mod:`qcar_sym.formula.sym_json`: ``srepr`` text read back by a whitelist parser, never
``eval`` or pickle); a value is stored only if it reads back equal to, and printing as,
the derived one.

Trust: nothing read from the directory is unpickled, evaluated or imported.  Kernel
source is compiled, but only after its syntax tree is checked to be one function of
arithmetic on its arguments and allowed NumPy functions (no imports, no attribute
other than ``numpy.<allowed>``, no other names: :func:`qcar_sym.kernels.check_source`).
Whoever can write the directory can still make the cached numbers wrong (as with any
file a program reads), so the directory is created private (0700).  Files are read
only if regular (not a FIFO, device or symbolic link) and at most
:data:`MAX_ENTRY_BYTES` long; ``cache info`` and ``prune`` read nothing else.

Where: ``$QCAR_SYM_CACHE_DIR`` if set, else the user cache directory of
:mod:`platformdirs`.  Writes are atomic (temporary file, then :func:`os.replace`).  A
corrupt, foreign or stale entry is ignored and rebuilt; a missing, read-only or full
directory only makes the next process slower.  Nothing here imports SymPy.

Examples
--------
>>> from qcar_sym import diskcache as cache
>>> cache.entry_name("quarter.state_space", cache.source_key()).endswith(".json")
True
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache as _memo
from functools import wraps
from pathlib import Path
from typing import Any

from .formula.sym_json import storable
from .io import read_regular

__all__ = [
    "persistent",
    "computed",
    "package_files",
    "LIBRARIES",
    "ENV",
    "FORMAT",
    "MAX_ENTRY_BYTES",
    "STATS",
    "CacheInfo",
    "clear",
    "directory",
    "info",
    "load",
    "prune",
    "source_key",
    "storable",
    "store",
]

#: Environment variable naming the cache directory.
ENV = "QCAR_SYM_CACHE_DIR"
#: Version of the entry layout; bump it when the entry format changes (2: derived
#: values as JSON data instead of pickles; every entry names the extra files of its key).
FORMAT = 2
#: Largest entry read [bytes] (the largest derived entry is about 0.1 MB).
MAX_ENTRY_BYTES = 16 * 1024 * 1024
_PKG = Path(__file__).resolve().parent
#: Files (relative to the package) whose source derives kernels; directories mean all
#: their ``*.py``.  A model's own file is added to the key of its kernels.
SOURCES = (
    "models/symbols.py",
    "models/quarter_names.py",
    "paper/printed_rms.py",
    "derivation",
    "kernels",
    "models/__init__.py",
    "models/base.py",
    "diskcache.py",
    "formula/sym_json.py",
)


@dataclass
class Stats:
    """What this process did with the cache (for ``cache info`` and the tests)."""

    hits: int = 0
    misses: int = 0
    rebuilt: int = 0  # entries present but unusable (corrupt, foreign key, failing source)
    write_errors: int = 0
    unstored: int = 0  # values derived but not stored (they would not read back the same)
    last_error: str = ""


STATS = Stats()


def directory() -> Path:
    """The cache directory (``$QCAR_SYM_CACHE_DIR`` or the platformdirs user cache)."""
    env = os.environ.get(ENV)
    if env:
        return Path(env).expanduser()
    try:
        import platformdirs
    except ImportError:  # pragma: no cover - it is pinned in environment.txt
        return Path.home() / ".cache" / "qcar_sym"
    return Path(platformdirs.user_cache_dir("qcar_sym", appauthor=False))


def _files(rel: str) -> list[Path]:
    p = _PKG / rel
    return sorted(p.glob("*.py")) if p.is_dir() else [p]


@_memo
def _file_digest(path: str) -> str:
    return hashlib.sha256(read_regular(path, MAX_ENTRY_BYTES)).hexdigest()


#: Libraries whose versions join every key: SymPy derives; the others compute the stored
#: results of :func:`computed` (a version that is not installed keys as "absent").
LIBRARIES = ("sympy", "numpy", "scipy", "control", "numba")


@_memo
def _versions() -> str:
    from importlib.metadata import PackageNotFoundError, version

    def v(name):
        try:
            return version(name)
        except PackageNotFoundError:
            return "absent"

    libs = "; ".join(f"{n} {v(n)}" for n in LIBRARIES)
    return f"{libs}; python {sys.version_info[0]}.{sys.version_info[1]}; format {FORMAT}"


def source_key(extra_files: tuple[str, ...] = ()) -> str:
    """Hash of the deriving source (:data:`SOURCES` plus ``extra_files``) and versions.

    Parameters
    ----------
    extra_files : tuple of str
        More source files (relative to the package).
    """
    h = hashlib.sha256(_versions().encode())
    paths = [p for rel in SOURCES for p in _files(rel)] + [Path(f) for f in extra_files]
    for p in sorted(set(paths)):
        h.update(p.name.encode())
        h.update(_file_digest(str(p)).encode())
    return h.hexdigest()


def package_files() -> tuple[str, ...]:
    """Every source and model file of the package (``*.py``, ``*.toml``), sorted: the key of
    a result computed from all of it (:func:`computed`)."""
    return tuple(
        str(p)
        for p in sorted(_PKG.rglob("*"))
        if p.suffix in (".py", ".toml") and "__pycache__" not in p.parts
    )


def computed(name: str, compute: Callable[[], Any]) -> Any:
    """``compute()``, kept on disk as JSON under the hash of the whole package and :data:`LIBRARIES`.

    For results that follow from the package's source alone (no argument, no file of the
    user), such as the reproduction rows: a process with today's source and libraries reads
    them instead of computing them again.  A value is stored only if it reads back equal
    (JSON data: no tuple, no NaN); an entry of other source is never used.

    Parameters
    ----------
    name : str
        Entry name (unique per result).
    compute : callable
        ``() -> value`` (JSON data: dicts, lists, strings, numbers, booleans, None).

    Examples
    --------
    >>> from qcar_sym.diskcache import computed
    >>> computed("example.sum", lambda: {"total": 1 + 2})
    {'total': 3}
    """
    files = package_files()

    def write(value):
        try:
            text = json.dumps(value, allow_nan=False)  # the text keeps the order of dict keys
        except (TypeError, ValueError, RecursionError):
            return None
        return text if json.loads(text) == value else None

    return _kept(name, source_key(files), files, "json", json.loads, compute, write)


def _kept(name: str, key: str, files: tuple, field: str, read, compute, write):
    """``compute()`` through the entry ``name``: ``read(payload[field])`` on a hit; else computed
    and stored as ``write(value)`` (None: it would not read back the same; not stored)."""
    payload = load(name, key, field)
    if payload is not None:
        try:
            value = read(payload[field])
        except (ValueError, TypeError, RecursionError):  # not data we wrote: compute again
            STATS.rebuilt += 1
        else:
            STATS.hits += 1
            return value
    STATS.misses += 1
    value = compute()
    data = write(value)
    if data is None:
        STATS.unstored += 1
    else:
        store(name, key, {field: data}, files)
    return value


def entry_name(name: str, key: str) -> str:
    """File name of the entry of kernel ``name`` under source key ``key``."""
    return hashlib.sha256(f"{name}\0{key}".encode()).hexdigest()[:40] + ".json"


def _digest(payload: dict) -> str:
    body = json.dumps({k: v for k, v in payload.items() if k != "digest"}, sort_keys=True)
    return hashlib.sha256(body.encode()).hexdigest()


def _read(path: Path) -> dict | None:
    """The JSON object of the regular file ``path`` (never a FIFO, device or link), or None."""
    try:
        payload = json.loads(read_regular(path, MAX_ENTRY_BYTES, follow_symlinks=False).decode("utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    return payload if isinstance(payload, dict) else None


def load(name: str, key: str, field: str = "source") -> dict | None:
    """The stored payload of ``name`` under ``key``, or None (absent or unusable).

    ``field`` is the member the payload must have: ``"source"`` (a kernel, a string),
    ``"value"`` (a derived value of :func:`persistent`) or ``"json"`` (a result of
    :func:`computed`, JSON text).

    Parameters
    ----------
    name : str
        Entry name.
    key : str
        Cache key.
    field : str
        ``"source"``, ``"value"`` or ``"json"``.
    """
    path = directory() / entry_name(name, key)
    if not os.path.lexists(path):
        return None
    payload = _read(path)
    ok = (
        payload is not None
        and payload.get("format") == FORMAT
        and payload.get("name") == name
        and payload.get("key") == key
        and field in payload
        and (field != "source" or isinstance(payload["source"], str))
        and payload.get("digest") == _digest(payload)
    )
    if not ok:
        STATS.rebuilt += 1
        return None
    return payload


def _relative(files) -> list[str] | None:
    """``files`` relative to the package (posix), or None if one lies outside it."""
    out = []
    for f in files:
        try:
            out.append(Path(f).resolve().relative_to(_PKG).as_posix())
        except ValueError:
            return None
    return out


def store(name: str, key: str, payload: dict, files: tuple[str, ...] = ()) -> bool:
    """Write an entry atomically; False (and nothing raised) when the directory is unusable.

    ``files`` are the extra files of ``key`` (:func:`source_key`); they are recorded
    (relative to the package) so that ``info`` and ``prune`` can tell a current entry.

    Parameters
    ----------
    name : str
        Entry name.
    key : str
        Cache key.
    payload : dict
        What is stored.
    files : tuple of str
        The extra files of ``key``.
    """
    rel = _relative(files)
    payload = {**payload, "format": FORMAT, "name": name, "key": key, "files": rel}
    payload["digest"] = _digest(payload)
    return _write_atomic(
        entry_name(name, key), lambda f: f.write(json.dumps(payload, sort_keys=True).encode())
    )


def _write_atomic(file_name: str, write) -> bool:
    """``write(binary file)`` into a temporary file, then rename it to ``file_name`` in the
    cache directory; False (counted, nothing raised) when the directory is unusable."""
    d = directory()
    tmp = None
    try:
        d.mkdir(mode=0o700, parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=Path(file_name).suffix)
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, d / file_name)
        return True
    except (OSError, TypeError, ValueError) as e:
        STATS.write_errors += 1
        STATS.last_error = f"{type(e).__name__}: {e}"
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        return False


@dataclass(frozen=True)
class CacheInfo:
    """State of the cache directory (``python -m qcar_sym cache info``).

    ``entries`` = ``current`` + ``stale`` + ``unreadable``: ``stale`` entries are of other
    source (another commit, SymPy or Python, an older entry format), ``unreadable`` files
    are not entries (not regular, too large, not an entry's JSON).  ``problem`` says why
    the directory cannot be used ("" if it can).
    """

    directory: str
    exists: bool
    writable: bool
    entries: int
    current: int  # entries whose key is today's source key
    bytes: int
    key: str
    names: tuple[str, ...] = field(default=())  # entries of today's source, sorted
    stale: int = 0
    unreadable: int = 0
    problem: str = ""


def _kind(mode: int) -> str:
    for test, what in (
        (stat.S_ISREG, "a file"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return what
    return "not a directory"


def _state(d: Path) -> tuple[bool, bool, str]:
    """(exists, writable, problem) of the cache directory ``d``."""
    p = d
    while True:
        try:
            st = os.stat(p)
            break
        except (FileNotFoundError, NotADirectoryError):
            if p == p.parent:
                return False, False, "no existing parent folder"
            p = p.parent
        except OSError as exc:
            return False, False, f"{p}: {exc.strerror}"
    if not stat.S_ISDIR(st.st_mode):
        what = "it" if p == d else f"{p}"
        return False, False, f"{what} is {_kind(st.st_mode)}, not a directory"
    return p == d, os.access(p, os.W_OK | os.X_OK), ""


def _is_current(payload: dict | None) -> bool:
    """Whether an entry is of today's source: its key recomputed from its recorded files."""
    if payload is None or payload.get("format") != FORMAT or payload.get("digest") != _digest(payload):
        return False
    files = payload.get("files")
    if not (isinstance(files, list) and all(isinstance(f, str) for f in files)):
        return False  # files outside the package (not recorded): not verifiable
    paths = []
    for f in files:
        rel = Path(f)
        if rel.is_absolute() or ".." in rel.parts or rel.suffix not in (".py", ".toml"):
            return False
        paths.append(str(_PKG / rel))
    try:
        return payload.get("key") == source_key(tuple(paths))
    except OSError:  # a recorded file no longer exists: other source
        return False


def _scan(d: Path):
    """``(path, kind, size, payload)`` of the entry-like files of ``d``: kind is "current",
    "stale" or "unreadable"; only regular files are read (never FIFOs, devices, links)."""
    try:
        listing = sorted(os.scandir(d), key=lambda e: e.name)
    except OSError:
        return
    for e in listing:
        if not (e.name.endswith(".json") or e.name.endswith(".pkl")) or e.name.startswith(".tmp-"):
            continue
        try:
            st = e.stat(follow_symlinks=False)
        except OSError:
            continue
        if stat.S_ISDIR(st.st_mode):
            continue
        size = st.st_size if stat.S_ISREG(st.st_mode) else 0
        if e.name.endswith(".pkl"):  # format 1 (pickles): never read, always of other source
            yield Path(e.path), "stale", size, None
            continue
        payload = _read(Path(e.path)) if stat.S_ISREG(st.st_mode) and size <= MAX_ENTRY_BYTES else None
        if payload is None or not {"format", "name", "key"} <= set(payload):
            yield Path(e.path), "unreadable", size, None
        else:
            yield Path(e.path), "current" if _is_current(payload) else "stale", size, payload


def info() -> CacheInfo:
    """Count the entries (today's, stale, unreadable) without loading a kernel or a value."""
    d = directory()
    exists, writable, problem = _state(d)
    counts = {"current": 0, "stale": 0, "unreadable": 0}
    size, names = 0, []
    if exists:
        for _, kind, n, payload in _scan(d):
            counts[kind] += 1
            size += n
            if kind == "current":
                names.append(str(payload.get("name")))
    return CacheInfo(
        str(d),
        exists,
        writable,
        sum(counts.values()),
        counts["current"],
        size,
        source_key(),
        tuple(sorted(names)),
        counts["stale"],
        counts["unreadable"],
        problem,
    )


#: The model registry, ``(names, get)``, handed in by :mod:`qcar_sym.models` when it is
#: imported (this ground-floor module imports no tier above it).
_MODELS: list = []


def register_models(names, get) -> None:
    """Let the cache key a model's entries on its files: ``names()`` lists the model
    names, ``get(name)`` returns a model (called by :mod:`qcar_sym.models`)."""
    _MODELS[:] = [names, get]


def _get_model(name):
    if not _MODELS:
        raise RuntimeError("no model registry: import qcar_sym.models first")
    return _MODELS[1](name)


def model_files(model) -> tuple[str, ...]:
    """The data file that defines ``model`` (added to its kernels' key: its content)."""
    return (model.file,) if getattr(model, "file", "") else ()


def prune() -> int:
    """Delete the stale entries (other source: older commits, other SymPy or Python, older
    formats) and the unreadable files named like entries; the number deleted.  An entry of
    today's source is never deleted."""
    d = directory()
    if not _state(d)[0]:
        return 0
    n = 0
    for path, kind, _, _ in list(_scan(d)):
        if kind == "current":
            continue
        try:
            path.unlink()  # a link itself, never its target
            n += 1
        except OSError:
            pass
    return n


def clear() -> int:
    """Delete every entry (and left-over temporary files); the number of entries deleted."""
    d = directory()
    n = 0
    if not d.is_dir():
        return 0
    for f in [*d.glob("*.json"), *d.glob("*.pkl"), *d.glob(".tmp-*")]:
        try:
            f.unlink()
            n += f.suffix in (".json", ".pkl") and not f.name.startswith(".tmp-")
        except OSError:
            pass
    return n


def persistent(fn=None, *, model_arg: bool = False, sources: tuple[str, ...] = ()):
    """``functools.cache`` that also keeps results on disk (derived SymPy expressions).

    Arguments must be hashable and have a stable ``repr`` (names, tuples of names);
    with ``model_arg`` the first argument is a model name whose file joins the key;
    ``sources`` (paths relative to the package) join the key too (callers outside
    :data:`SOURCES`).

    Parameters
    ----------
    fn : callable, optional
    model_arg : bool
        The first argument is a model name.
    sources : tuple of str
        More source files of the key.

    Examples
    --------
    >>> from qcar_sym.diskcache import persistent
    >>> @persistent
    ... def square(n):
    ...     return n * n
    >>> square(12)
    144
    """

    def wrap(f):
        label = f"sym.{f.__module__}.{f.__qualname__}"

        @_memo
        @wraps(f)
        def cached(*args, **kwargs):
            from .formula import sym_json

            files = tuple(str(_PKG / s) for s in sources)
            if model_arg:
                files += model_files(_get_model(args[0]))
            name = f"{label}{args!r}{sorted(kwargs.items())!r}"

            def write(value):
                try:
                    data = sym_json.encode(value)
                except sym_json.Unstorable:
                    return None
                return data if sym_json.roundtrips(value, data) else None

            return _kept(
                name, source_key(files), files, "value", sym_json.decode, lambda: f(*args, **kwargs), write
            )

        return cached

    return wrap(fn) if fn is not None else wrap
