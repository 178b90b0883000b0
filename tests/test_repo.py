"""Repository contracts: README test command == .ci/run, pins, notebook hygiene."""

import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def readme_test_command() -> str:
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- test-command -->\s*```bash\n(.+?)\n```", text, re.S)
    assert m, "README.md must mark its test command with <!-- test-command -->"
    return m.group(1).strip()


def test_ci_runs_the_readme_test_command_verbatim():
    cmd = readme_test_command()
    lines = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert cmd in lines
    for tool in ("ruff check", "ruff format --check", "--nbval ", "environment.txt"):
        assert tool in cmd
    assert "--nbval-lax" not in cmd
    # stored outputs are refreshed with the default BLAS threads and checked under one
    assert "OPENBLAS_NUM_THREADS=1 python -m pytest notebooks tests" in cmd
    # two workers; each notebook's cells stay together, in order, on one kernel
    assert "-n 2 --dist loadfile" in cmd and "pytest-xdist" in (ROOT / "environment.txt").read_text()


def test_environment_pins_everything_and_installs_the_package():
    lines = [ln.strip() for ln in (ROOT / "environment.txt").read_text().splitlines()]
    reqs = [ln for ln in lines if ln and not ln.startswith("#")]
    assert reqs[-1] == "-e ."
    for r in reqs[:-1]:
        assert re.fullmatch(r"[A-Za-z0-9_.\-]+==[0-9][A-Za-z0-9_.\-+]*", r), r
    names = {r.split("==")[0].lower() for r in reqs[:-1]}
    for needed in (
        "sympy",
        "numpy",
        "scipy",
        "control",
        "matplotlib",
        "jupyter",
        "nbval",
        "ruff",
        "hypothesis",
    ):
        assert needed in names


def test_notebooks_are_numbered_executed_and_open_with_objectives():
    nbs = sorted((ROOT / "notebooks").glob("*.ipynb"))
    assert nbs[0].name == "00-overview.ipynb"
    for i, nb in enumerate(nbs):
        assert re.fullmatch(r"\d\d-[a-z0-9]+(-[a-z0-9]+)*\.ipynb", nb.name), nb.name
        assert i == 0 or int(nb.name[:2]) > int(nbs[i - 1].name[:2]), "notebook numbers are unique"
        cells = json.loads(nb.read_text())["cells"]
        assert cells[0]["cell_type"] == "markdown" and "Objectives" in "".join(cells[0]["source"])
        code = [c for c in cells if c["cell_type"] == "code"]
        assert "%matplotlib inline" in "".join(code[0]["source"])
        counts = [c["execution_count"] for c in code]
        assert counts == list(range(1, len(code) + 1)), f"{nb.name}: re-run top to bottom"
        for c in code:
            src = "".join(c["source"])
            assert "NBVAL_IGNORE_OUTPUT" not in src or "time" in src.lower(), (
                f"{nb.name}: ignore only timings"
            )
            for out in c.get("outputs", []):
                assert out["output_type"] != "error", nb.name


def test_course_table_names_exactly_the_notebooks():
    from qcar_sym.course.toc import COURSE

    on_disk = sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb"))
    assert [name for name, _ in COURSE] == on_disk
    readme = (ROOT / "README.md").read_text()
    for name, _ in COURSE:
        assert f"`{name}`" in readme, f"README does not list {name}"


def test_reference_errata_block_is_generated_from_the_reproduction_table():
    import importlib.util

    spec = importlib.util.spec_from_file_location("update_readme", ROOT / "scripts" / "update_readme.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    reference = (ROOT / "docs" / "reference.md").read_text()
    assert mod.errata_block() in reference, "run python scripts/update_readme.py"
    assert (
        reference.count("<!-- errata:start -->") == 1
        and "errata:start" not in (ROOT / "README.md").read_text()
    )


def _rng_violations(source: str, where: str) -> list[str]:
    """Calls of NumPy's global RNG, or default_rng() without a seed, in Python source."""
    import ast

    bad = []
    lines = source.splitlines()
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        if "noqa: NPY002" in lines[node.lineno - 1]:  # a deliberate, commented use (test of the global state)
            continue
        f = node.func
        name = ast.unparse(f)
        if name.endswith("default_rng") and not node.args and not node.keywords:
            bad.append(f"{where}: {name}() without a seed")
        parts = name.split(".")
        if (
            len(parts) >= 2
            and parts[-2] == "random"
            and parts[0] in ("np", "numpy")
            and parts[-1]
            not in (
                "default_rng",
                "Generator",
                "SeedSequence",
                "PCG64",
            )
        ):
            bad.append(f"{where}: global RNG call {name}()")
    return bad


def test_no_global_or_unseeded_rng_anywhere():
    bad = []
    for folder in ("qcar_sym", "bench", "scripts", "tests"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            bad += _rng_violations(path.read_text(), str(path.relative_to(ROOT)))
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb.read_text())["cells"]
        for i, c in enumerate(cells):
            if c["cell_type"] == "code":
                src = "\n".join(ln for ln in "".join(c["source"]).splitlines() if not ln.startswith("%"))
                bad += _rng_violations(src, f"{nb.name} cell {i}")
    assert not bad, bad


def test_rng_scan_catches_what_it_should():
    assert _rng_violations("import numpy as np\nnp.random.normal(size=3)", "x")
    assert _rng_violations("from numpy.random import default_rng\nrng = default_rng()", "x")
    assert not _rng_violations("import numpy as np\nrng = np.random.default_rng(1)\nrng.normal()", "x")
