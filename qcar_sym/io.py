"""Atomic file writing (write to a temporary file in the same folder, then rename).

The file gets the usual mode of a new file (``0o666 & ~umask``), not ``mkstemp``'s 0600.
A failure raises :class:`WriteError` (an ``OSError`` naming the target path, not the
temporary file) and leaves no temporary file behind.
"""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path

__all__ = ["WriteError", "write_bytes_atomic", "write_text_atomic"]


class WriteError(OSError):
    """Writing ``filename`` failed (``errno``/``strerror`` of the underlying ``OSError``)."""


def _write_atomic(path: str | Path, data: bytes) -> Path:
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except FileExistsError as exc:  # a parent folder exists as a file
        raise WriteError(errno.ENOTDIR, "a parent folder is a file", str(path)) from exc
    except OSError as exc:
        raise WriteError(exc.errno, exc.strerror, str(path)) from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, WriteError):
            raise WriteError(exc.errno, exc.strerror, str(path)) from exc
        raise
    return path


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; parent folders are created."""
    return _write_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; parent folders are created."""
    return _write_atomic(path, bytes(data))
