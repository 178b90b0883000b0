"""Execute the course notebooks in fresh kernels (refreshing stored outputs, the book).

Notebooks run with ``PYTHONHASHSEED=0`` from their own folder, one fresh kernel each.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

__all__ = ["NotebookFailed", "course_notebooks", "execute", "refresh"]


class NotebookFailed(RuntimeError):
    """A notebook cell raised; the message names the notebook and the cell."""


def course_notebooks(folder: str | Path = "notebooks") -> list[Path]:
    """The numbered notebooks ``NN-*.ipynb`` of ``folder``, in teaching order.

    Parameters
    ----------
    folder : str or pathlib.Path
        Folder of the notebooks.
    """
    return sorted(p for p in Path(folder).glob("[0-9][0-9]-*.ipynb"))


def execute(path: str | Path, timeout: int = 600):
    """Run one notebook top to bottom in a fresh kernel; returns the executed node.

    Parameters
    ----------
    path : str or pathlib.Path
    timeout : int
        Per-cell timeout [s].
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    path = Path(path)
    os.environ["PYTHONHASHSEED"] = "0"  # inherited by the kernel process
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        record_timing=False,
        resources={"metadata": {"path": str(path.parent.resolve())}},
    )
    try:
        # The kernel's own stderr (e.g. ipykernel's transport warning) is not ours to show.
        client.execute(stderr=subprocess.DEVNULL)
    except CellExecutionError as exc:
        cell = next((i for i, c in enumerate(nb.cells) if _error_output(c)), None)
        where = f"cell {cell}" if cell is not None else "a cell"
        text = re.sub(r"\x1b\[[0-9;]*m", "", str(exc)).strip()  # drop ANSI colours
        first = text.splitlines()[-1] if text else type(exc).__name__
        raise NotebookFailed(f"{path.name}: {where} failed: {first}") from None
    for c in nb.cells:
        if c.cell_type == "code":
            c.outputs = _coalesce_streams(c.outputs)
    return nb


def _error_output(cell):
    """The first error output of a notebook cell, or None."""
    return next((o for o in cell.get("outputs", []) if o.get("output_type") == "error"), None)


def _coalesce_streams(outputs):
    """Merge consecutive stream outputs of one name (chunking depends on timing)."""
    merged = []
    for out in outputs:
        prev = merged[-1] if merged else None
        if prev is not None and out.output_type == "stream" == prev.output_type and out.name == prev.name:
            prev.text += out.text
        else:
            merged.append(out)
    return merged


def refresh(paths) -> None:
    """Execute each notebook and store its outputs atomically in place.

    Parameters
    ----------
    paths : sequence of str or pathlib.Path
    """
    import nbformat

    from qcar_sym.io import write_text_atomic

    for p in paths:
        nb = execute(p)
        write_text_atomic(p, nbformat.writes(nb) + "\n")
        print(f"refreshed {Path(p).name}")
