"""On-disk cache of derived expressions and generated kernel source, keyed on the source.

A kernel is derived in SymPy and lambdified once; the generated Python source (plus
the sizes the kernel needs to split its result) is stored as one JSON entry.  The key
is a hash of every file that takes part in deriving kernels (the symbol table, the
derivation and kernel modules, the model's own file) together with the SymPy and
Python versions and :data:`FORMAT`, so an entry written by another commit, another
SymPy or another Python is never used.  A cached kernel runs the same code as a fresh
one: a derived kernel is also compiled from the source text it stores, so the two
give bit-identical numbers.  Derived SymPy expressions (:func:`persistent`) are stored
pickled; an unpickled expression is equal to, and prints as, the derived one.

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
import pickle
import sys
import tempfile
from dataclasses import dataclass, field
from functools import cache as _memo
from functools import wraps
from pathlib import Path

__all__ = [
    "persistent",
    "ENV",
    "FORMAT",
    "STATS",
    "CacheInfo",
    "clear",
    "directory",
    "info",
    "load",
    "source_key",
    "store",
]

#: Environment variable naming the cache directory.
ENV = "QCAR_SYM_CACHE_DIR"
#: Version of the entry layout; bump it when the entry format changes.
FORMAT = 1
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
)


@dataclass
class Stats:
    """What this process did with the cache (for ``cache info`` and the tests)."""

    hits: int = 0
    misses: int = 0
    rebuilt: int = 0  # entries present but unusable (corrupt, foreign key, failing source)
    write_errors: int = 0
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
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@_memo
def _versions() -> str:
    from importlib.metadata import version

    return f"sympy {version('sympy')}; python {sys.version_info[0]}.{sys.version_info[1]}; format {FORMAT}"


def source_key(extra_files: tuple[str, ...] = ()) -> str:
    """Hash of the deriving source (:data:`SOURCES` plus ``extra_files``) and versions."""
    h = hashlib.sha256(_versions().encode())
    paths = [p for rel in SOURCES for p in _files(rel)] + [Path(f) for f in extra_files]
    for p in sorted(set(paths)):
        h.update(p.name.encode())
        h.update(_file_digest(str(p)).encode())
    return h.hexdigest()


def entry_name(name: str, key: str) -> str:
    """File name of the entry of kernel ``name`` under source key ``key``."""
    return hashlib.sha256(f"{name}\0{key}".encode()).hexdigest()[:40] + ".json"


def _digest(payload: dict) -> str:
    body = json.dumps({k: v for k, v in payload.items() if k != "digest"}, sort_keys=True)
    return hashlib.sha256(body.encode()).hexdigest()


def load(name: str, key: str) -> dict | None:
    """The stored payload of kernel ``name`` under ``key``, or None (absent or unusable)."""
    path = directory() / entry_name(name, key)
    try:
        raw = path.read_bytes()
    except OSError:
        return None
    try:
        payload = json.loads(raw.decode("utf-8"))
        ok = (
            isinstance(payload, dict)
            and payload.get("format") == FORMAT
            and payload.get("name") == name
            and payload.get("key") == key
            and isinstance(payload.get("source"), str)
            and payload.get("digest") == _digest(payload)
        )
    except (ValueError, RecursionError):
        ok = False
    if not ok:
        STATS.rebuilt += 1
        return None
    return payload


def store(name: str, key: str, payload: dict) -> bool:
    """Write an entry atomically; False (and nothing raised) when the directory is unusable."""
    payload = {**payload, "format": FORMAT, "name": name, "key": key}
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
        d.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=Path(file_name).suffix)
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, d / file_name)
        return True
    except (OSError, pickle.PicklingError, TypeError, AttributeError) as e:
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
    """State of the cache directory (``python -m qcar_sym cache info``)."""

    directory: str
    exists: bool
    writable: bool
    entries: int
    current: int  # entries whose key is today's source key
    bytes: int
    key: str
    names: tuple[str, ...] = field(default=())  # kernels of today's key, sorted


def info() -> CacheInfo:
    """Count the entries (and those of today's source) without loading a kernel."""
    d = directory()
    files = sorted(d.glob("*.json")) if d.is_dir() else []
    pickles = sorted(d.glob("*.pkl")) if d.is_dir() else []
    key = source_key()
    today = {key, *_model_keys()}
    current, size, names = 0, 0, []
    for f in files:
        try:
            size += f.stat().st_size
            payload = json.loads(f.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(payload, dict) and payload.get("format") == FORMAT and payload.get("key") in today:
            current += 1
            names.append(str(payload.get("name")))
    for f in pickles:
        try:
            size += f.stat().st_size
            with open(f, "rb") as fh:
                head = pickle.load(fh)  # the header: (format, name, key)
        except Exception:
            continue
        if isinstance(head, tuple) and len(head) == 3 and head[0] == FORMAT and head[2] in today:
            current += 1
            names.append(str(head[1]))
    files = files + pickles
    writable = os.access(d, os.W_OK) if d.is_dir() else os.access(_first_existing(d), os.W_OK)
    return CacheInfo(str(d), d.is_dir(), writable, len(files), current, size, key, tuple(sorted(names)))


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


def _model_keys() -> set[str]:
    """Today's keys of every registered model's kernels (none before :mod:`qcar_sym.models`
    is imported: callers of :func:`info` and :func:`prune` import it first)."""
    if not _MODELS:
        return set()
    names, get = _MODELS
    return {source_key(model_files(get(n))) for n in names()}


def model_files(model) -> tuple[str, ...]:
    """The file that defines ``model`` and the model files it imports, transitively
    (added to its kernels' key: a model may build on the data of another)."""
    mod = sys.modules.get(model.build.__module__)
    f = getattr(mod, "__file__", None)
    return _model_file_closure(str(Path(f).resolve())) if f else ()


@_memo
def _model_file_closure(path: str) -> tuple[str, ...]:
    import ast

    pkg = Path(path).parent
    seen, todo = set(), [Path(path)]
    while todo:
        f = todo.pop()
        if f in seen or not f.exists():
            continue
        seen.add(f)
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1 and node.module:  # from .quarter import ...
                    todo.append(pkg / (node.module.split(".")[0] + ".py"))
                elif node.level == 0 and (node.module or "").startswith("qcar_sym.models."):
                    todo.append(pkg / (node.module.split(".")[2] + ".py"))
    return tuple(sorted(str(s) for s in seen))


def _first_existing(p: Path) -> Path:
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def prune() -> int:
    """Delete the entries of other source (older commits, other SymPy); the number deleted."""
    d = directory()
    if not d.is_dir():
        return 0
    today = {source_key(), *_model_keys()}
    n = 0
    for f in [*d.glob("*.json"), *d.glob("*.pkl")]:
        try:
            if f.suffix == ".json":
                key = json.loads(f.read_text(encoding="utf-8")).get("key")
            else:
                with open(f, "rb") as fh:
                    key = pickle.load(fh)[2]
        except Exception:  # unreadable: not an entry of today either
            key = None
        if key not in today:
            try:
                f.unlink()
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


def _pickle_name(name: str, key: str) -> str:
    return entry_name(name, key)[:-5] + ".pkl"


def _load_pickle(name: str, key: str):
    path = directory() / _pickle_name(name, key)
    try:
        fh = open(path, "rb")
    except OSError:
        return _MISSING
    with fh:
        try:
            head = pickle.load(fh)
            if head != (FORMAT, name, key):
                raise ValueError("foreign entry")
            return pickle.load(fh)
        except Exception:  # truncated, garbage, foreign: derive again
            STATS.rebuilt += 1
            return _MISSING


def _store_pickle(name: str, key: str, value) -> None:
    def write(f):
        pickle.dump((FORMAT, name, key), f)
        pickle.dump(value, f)

    _write_atomic(_pickle_name(name, key), write)


_MISSING = object()


def persistent(fn=None, *, model_arg: bool = False, sources: tuple[str, ...] = ()):
    """``functools.cache`` that also keeps results on disk (derived SymPy expressions).

    Arguments must be hashable and have a stable ``repr`` (names, tuples of names);
    with ``model_arg`` the first argument is a model name whose file joins the key;
    ``sources`` (paths relative to the package) join the key too (callers outside
    :data:`SOURCES`).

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
            files = tuple(str(_PKG / s) for s in sources)
            if model_arg:
                files += model_files(_get_model(args[0]))
            key = source_key(files)
            name = f"{label}{args!r}{sorted(kwargs.items())!r}"
            value = _load_pickle(name, key)
            if value is not _MISSING:
                STATS.hits += 1
                return value
            STATS.misses += 1
            value = f(*args, **kwargs)
            _store_pickle(name, key, value)
            return value

        return cached

    return wrap(fn) if fn is not None else wrap
