"""``cache``: the on-disk cache of derived kernels (``info``, ``prune``, ``clear``).

The cache lives in ``$QCAR_SYM_CACHE_DIR`` or the user cache directory; see
:mod:`qcar_sym.diskcache`.
"""

from __future__ import annotations

import json
from dataclasses import asdict

ORDER = 95
HELP = "the on-disk cache of derived kernels: info, prune or clear"
DESCRIPTION = (
    "Derived kernels are stored as generated source, keyed on a hash of the source that "
    "derives them and the SymPy version. 'info' shows where and what; 'prune' deletes the "
    "entries of other source (older commits) and unreadable files named like entries, never "
    "an entry of today's source; 'clear' deletes all entries (they are derived "
    "again when next needed). QCAR_SYM_CACHE_DIR overrides the "
    "directory."
)
EPILOG = "example: python -m qcar_sym cache info"


def run(args) -> int:
    """Run ``qcar_sym cache``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
    """
    from .. import diskcache as disk
    from .. import models  # noqa: F401 (registers the models whose entries are current)

    if args.action != "info":
        n, stale = (disk.prune(), "stale ") if args.action == "prune" else (disk.clear(), "")
        print(f"removed {n} {stale}cache entr{'y' if n == 1 else 'ies'} from {disk.directory()}")
        return 0
    i = disk.info()
    if args.json:
        print(json.dumps(asdict(i), indent=2))
        return 0
    if i.problem:
        print(f"directory: {i.directory} (unusable: {i.problem}; kernels are derived in every process)")
    else:
        state = "writable" if i.writable else "not writable (kernels are derived in every process)"
        print(f"directory: {i.directory} ({'exists' if i.exists else 'not created yet'}, {state})")
    unreadable = f", {i.unreadable} unreadable (not entries)" if i.unreadable else ""
    print(
        f"entries: {i.entries} ({i.current} of today's source, {i.stale} stale{unreadable}), {i.bytes} bytes"
    )
    print(f"source key: {i.key[:16]} (hash of the deriving source and the library and Python versions)")
    for name in i.names:
        print(f"  {name}")
    return 0


def add_flags(p) -> None:
    """Add the flags of the ``cache`` command.

    Parameters
    ----------
    p : argparse.ArgumentParser
    """
    p.add_argument(
        "action",
        choices=("info", "prune", "clear"),
        help="info: show the cache; prune: delete the entries of other source; clear: delete all",
    )
    p.add_argument("--json", action="store_true", help="info as one JSON object")
