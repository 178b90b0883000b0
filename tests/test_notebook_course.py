"""The course conventions, read from the notebook files (issue 18, items 1, 3 and 4).

For the notebooks that follow them (``CONVENTIONS``; the others join as they are
rewritten): prerequisites and time at the top, 3-5 key takeaways, exercises in cells
tagged ``exercise`` with a collapsed ``solution`` cell whose stored output is the grader
saying ``right``; mathematics displayed as LaTeX, never ``Derivative(`` in an output.
"""

import re
from pathlib import Path

import nbformat
import pytest

from qcar_sym.course.exercises import for_notebook

ROOT = Path(__file__).resolve().parent.parent
CONVENTIONS = ("00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13")


def _nb(prefix: str):
    (path,) = (ROOT / "notebooks").glob(f"{prefix}-*.ipynb")
    return nbformat.read(path, as_version=4)


def _outputs(nb) -> list[str]:
    out = []
    for c in nb.cells:
        for o in c.get("outputs", []):
            out.append(o.get("text", "") + "".join(str(v) for v in o.get("data", {}).values()))
    return out


@pytest.mark.parametrize("prefix", CONVENTIONS)
def test_top_states_prerequisites_and_time_and_end_has_takeaways(prefix):
    nb = _nb(prefix)
    top = nb.cells[0].source
    assert "**Prerequisites.**" in top and "**Time.**" in top
    (takeaways,) = [
        c for c in nb.cells if c.cell_type == "markdown" and c.source.startswith("## Key takeaways")
    ]
    assert 3 <= len(re.findall(r"^\* ", takeaways.source, re.M)) <= 5


@pytest.mark.parametrize("prefix", [p for p in CONVENTIONS if p not in ("00", "10", "12")])
def test_exercises_are_tagged_and_their_solutions_collapsed_and_right(prefix):
    nb = _nb(prefix)
    cells = nb.cells
    exercises = [i for i, c in enumerate(cells) if "exercise" in c.metadata.get("tags", [])]
    assert len(exercises) >= 3
    ids = [e.id for e in for_notebook(int(prefix))]
    for i, ex_id in zip(exercises, ids, strict=True):
        assert ex_id in cells[i].source
        sol = cells[i + 1]
        assert "solution" in sol.metadata.get("tags", []) and sol.metadata["jupyter"]["source_hidden"]
        assert f"{ex_id}: right" in "".join(o.get("text", "") for o in sol.outputs)


@pytest.mark.parametrize("prefix", CONVENTIONS)
def test_no_output_shows_sympy_text(prefix):
    for text in _outputs(_nb(prefix)):
        assert "Derivative(" not in text


def _latex_outputs(nb) -> int:
    return sum("text/latex" in o.get("data", {}) for c in nb.cells for o in c.get("outputs", []))


def test_mathematics_is_displayed_as_latex():
    assert _latex_outputs(_nb("02")) >= 4  # M, K, C and det Z(s)


def test_errata_notebook_lists_by_severity_with_typesetting_collapsed():
    """Notebook 10 (issue 18 item 9): derivations first, then inconsistencies and claims, then
    arithmetic and listings, typesetting last in a collapsed cell; major before minor within each;
    its limit-cycle test is the package's one."""
    nb = _nb("10")
    heads = [
        c.source.splitlines()[0] for c in nb.cells if c.cell_type == "markdown" and c.source.startswith("## ")
    ]
    order = ["derivations", "Inconsistencies and claims", "Arithmetic and listings", "Typesetting"]
    at = [next(i for i, h in enumerate(heads) if word in h) for word in order]
    assert at == sorted(at)
    (last,) = [c for c in nb.cells if c.cell_type == "code" and '"typesetting"' in c.source]
    assert last.metadata["jupyter"]["source_hidden"] and last.metadata["jupyter"]["outputs_hidden"]
    for c in nb.cells:
        if c.cell_type == "code" and "entries(" in c.source and "def entries" not in c.source:
            text = "".join(o.get("text", "") for o in c.outputs)
            sev = [line[1 : line.index("]")] for line in text.splitlines() if line.startswith("[")]
            rank = {"major": 0, "minor": 1, "cosmetic": 2, "-": 3}
            assert [rank[x] for x in sev] == sorted(rank[x] for x in sev), c.source
    assert any("limit_cycle(" in c.source for c in nb.cells if c.cell_type == "code")
