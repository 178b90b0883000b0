import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

os.environ.setdefault("PYTHONHASHSEED", "0")


def _no_constants_from_loaded_modules() -> None:
    """Hypothesis (6.155 here, and since some 6.1xx) also draws numbers and strings it mines from the source
    of every local module loaded so far (``providers._get_local_constants``), so a test file
    run alone drew other examples than the whole suite did (issue 21: ``5e-324`` only in
    the full run).  There is no setting for it: the pool of mined constants is made empty
    here, so the examples depend only on the test, its strategies and Hypothesis' own
    constants.  (Only where this Hypothesis has the mechanism; see
    ``tests/test_cli_fuzz.py::test_examples_do_not_depend_on_the_modules_loaded``.)"""
    try:
        from hypothesis.internal.conjecture import providers
        from hypothesis.internal.constants_ast import Constants
    except ImportError:  # another layout: nothing to turn off (the test above says if not)
        return
    if hasattr(providers, "_get_local_constants"):
        empty = Constants()
        providers._get_local_constants = lambda: empty


_no_constants_from_loaded_modules()
settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,  # no replay of local examples: every machine runs the same ones
    # derandomize: the examples are a function of the test alone (with the constants above)
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci")

# Physically plausible but wide ranges (SI): passenger cars to light trucks.
RANGES = {
    "m1": (50.0, 2000.0),
    "m2": (10.0, 200.0),
    "cs": (50.0, 2e4),
    "k1": (1e3, 1e6),
    "k2": (1e4, 5e6),
}


@st.composite
def cars(draw):
    from qcar_sym import QuarterCar

    vals = {
        k: draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False)) for k, (lo, hi) in RANGES.items()
    }
    return QuarterCar(**vals)


def random_designs(rng: np.random.Generator, n: int):
    """Arrays of n random designs in RANGES (log-uniform), parameter-table order."""
    return tuple(np.exp(rng.uniform(np.log(lo), np.log(hi), n)) for lo, hi in RANGES.values())


def error_of(argv, capsys):
    """(exit code, stdout, stderr) of ``qcar_sym.cli.main(argv)`` in process (argparse exits)."""
    from qcar_sym.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    cap = capsys.readouterr()
    return code, cap.out, cap.err


#: The notebook the shared book executes in a fresh kernel (the others show stored outputs).
BOOK_EXECUTED = "02-modes-and-poles.ipynb"


@pytest.fixture(scope="session")
def book(tmp_path_factory):
    """The HTML book, built once per test run by ``book --stored --execute BOOK_EXECUTED``.

    ``tests/test_book.py`` and ``tests/test_book_offline.py`` share it.  Under pytest-xdist
    each worker is a session of its own, so the first worker to ask builds the book in the
    run's common temporary folder under a file lock and the others wait and read it: the
    suite builds the book once whichever workers the two files land on.
    """
    import fcntl
    import subprocess
    import sys
    from pathlib import Path

    from qcar_sym.course.toc import COURSE

    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base  # this run's, shared
    out, done = root / "book", root / "book.done"
    argv = [
        "book",
        "--out",
        str(out),
        "--notebooks",
        str(Path(__file__).resolve().parent.parent / "notebooks"),
    ]
    with open(root / "book.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if not done.exists():
            res = subprocess.run(
                [sys.executable, "-m", "qcar_sym", *argv, "--stored", "--execute", BOOK_EXECUTED],
                capture_output=True,
                text=True,
                timeout=900,
                env={**os.environ, "PYTHONHASHSEED": "0"},
            )
            assert res.returncode == 0, res.stderr[-2000:]
            done.write_text(res.stdout)
    stdout = done.read_text().splitlines()
    for name, _ in COURSE:  # what the command says it did, notebook by notebook
        assert (f"executed {name}" if name == BOOK_EXECUTED else f"stored outputs of {name}") in stdout
    return out


@pytest.fixture(scope="session")
def notebook_model_files(tmp_path_factory):
    """A folder with the model file notebook 13 writes (``engine-mount.toml``), the file its
    exercises are graded on: written by the notebook's own ``model_file()`` with its
    ``PARAMETERS`` and ``ENERGIES``, read from the notebook's code cell that defines them."""
    import ast
    from pathlib import Path

    import nbformat

    from qcar_sym.course.exercises import ENGINE_FILE

    (path,) = (Path(__file__).resolve().parent.parent / "notebooks").glob("13-*.ipynb")
    (cell,) = [c for c in nbformat.read(path, as_version=4).cells if "def model_file(" in c.source]
    tree = ast.parse("\n".join(ln for ln in cell.source.splitlines() if not ln.startswith("%")))
    wanted = {"PARAMETERS", "ENERGIES", "model_file"}
    keep = [
        n
        for n in tree.body
        if (isinstance(n, ast.FunctionDef) and n.name in wanted)
        or (isinstance(n, ast.Assign) and {getattr(t, "id", "") for t in n.targets} & wanted)
    ]
    assert len(keep) == 3, "notebook 13 defines PARAMETERS, ENERGIES and model_file in one cell"
    namespace = {}
    exec(compile(ast.Module(keep, type_ignores=[]), str(path), "exec"), namespace)  # the notebook's data
    folder = tmp_path_factory.mktemp("notebook-models")
    (folder / ENGINE_FILE).write_text(namespace["model_file"]())
    return folder


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """An empty cache directory of this test only (``$QCAR_SYM_CACHE_DIR``), fresh counters."""
    from qcar_sym import diskcache as disk

    d = tmp_path / "cache"
    monkeypatch.setenv(disk.ENV, str(d))
    monkeypatch.setattr(disk, "STATS", disk.Stats())
    return d
