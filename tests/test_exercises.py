"""Every exercise's worked solution passes its grader and its plausible wrong answer fails.

The expected values come from the package (``Exercise.compute``), the worked solutions
another way (a hand formula, another method), so a passing solution is a cross-check.
"""

import math

import pytest

from qcar_sym.course import grade
from qcar_sym.course.exercises import EXERCISES, for_notebook, get
from qcar_sym.errors import InputError, UnknownName

NOTEBOOKS = (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13)


@pytest.mark.parametrize("ex", EXERCISES, ids=lambda e: e.id)
def test_solution_passes_and_wrong_answer_fails(ex, request, monkeypatch):
    if ex.model_file:  # graded on the model file its notebook writes (conftest writes it the same way)
        monkeypatch.chdir(request.getfixturevalue("notebook_model_files"))
    assert grade(ex.id, ex.answer()).verdict == "right"
    assert grade(ex.id, ex.answer("wrong")).verdict != "right"


@pytest.mark.parametrize("nb", NOTEBOOKS)
def test_each_notebook_has_three_exercises_of_which_one_derives(nb):
    exs = for_notebook(nb)
    assert len(exs) >= 3
    assert "derive" in {e.task for e in exs}
    for e in exs:
        assert e.question.strip() and e.task in ("derive", "predict", "design")
        assert (e.kind == "formula") == bool(e.quantity)
        assert e.kind == "formula" or (e.compute is not None and e.unit and e.tolerance >= 0)


def test_the_four_verdicts():
    assert grade("nb03-ex1", "-cs").verdict == "right"
    assert grade("nb03-ex1", "cs").verdict == "off by a constant factor"
    assert grade("nb06-ex1", "q*(m1 + m2)/(2*cs*k1)").verdict == "wrong dimension"
    assert grade("nb02-ex1", "k1 + 2*k2").verdict == "wrong"


def test_numeric_unit_slip_is_a_constant_factor():
    hz = get("nb02-ex2").value()
    assert grade("nb02-ex2", hz).right
    assert grade("nb02-ex2", hz * 2 * math.pi).verdict == "off by a constant factor"
    assert grade("nb01-ex3", get("nb01-ex3").value() / 1e3).verdict == "off by a constant factor"
    assert grade("nb02-ex2", hz * 1.5).verdict == "wrong"


def test_a_missing_model_file_is_one_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match=r"nb13-ex1 is graded on the model file engine-mount\.toml"):
        grade("nb13-ex1", "m1*zk_dd")
    with pytest.raises(InputError, match=r"nb13-ex2 is graded on the model file engine-mount\.toml"):
        grade("nb13-ex2", 1.0)


def test_bad_input_is_one_line():
    with pytest.raises(UnknownName, match="nb99-ex1"):
        grade("nb99-ex1", "1")
    with pytest.raises(InputError, match="nb02-ex2"):
        grade("nb02-ex2", "fast")
    with pytest.raises(ValueError):
        grade("nb02-ex1", "__import__('os')")
