"""Every stored figure of the course went through ``course.figures.finish`` (issue 18, item 6),
and the saved slider state of notebook 04 is the installed ipywidgets' (item 7).

A code cell whose stored outputs hold an image must call ``finish(`` itself or a course
helper that returns ``finish(fig)``; nbval re-running the notebook then proves the
figure's labels, units, log ticks and legends, since ``finish`` raises on any breach.
"""

import ast
import importlib
import inspect
import json
import pkgutil
from importlib.metadata import requires, version
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from packaging.requirements import Requirement  # noqa: E402

import qcar_sym.course as course  # noqa: E402
from qcar_sym.course import figures  # noqa: E402
from qcar_sym.course.notebooks import course_notebooks  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = course_notebooks(ROOT / "notebooks")
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"


def _course_functions():
    for info in pkgutil.iter_modules(course.__path__):
        mod = importlib.import_module(f"qcar_sym.course.{info.name}")
        for name in getattr(mod, "__all__", []):
            fn = getattr(mod, name)
            if inspect.isfunction(fn):
                yield name, fn


def _returns_finish(fn) -> bool:
    """Does ``fn`` end in ``return finish(...)``?"""
    tree = ast.parse(inspect.getsource(fn).lstrip())
    returns = [n for n in ast.walk(tree) if isinstance(n, ast.Return) and n.value is not None]
    return bool(returns) and all(
        isinstance(r.value, ast.Call) and getattr(r.value.func, "id", "") == "finish" for r in returns
    )


#: Course helpers that make a whole figure and check it themselves.
HELPERS = sorted(name for name, fn in _course_functions() if _returns_finish(fn))


def _makes_figure(fn) -> bool:
    """Does ``fn``'s code (not its docstring) call ``plt.subplots`` or ``plt.figure``?"""
    return any(
        isinstance(n, ast.Call)
        and getattr(n.func, "attr", "") in ("subplots", "figure")
        and getattr(n.func.value, "id", "") == "plt"
        for n in ast.walk(ast.parse(inspect.getsource(fn).lstrip()))
    )


def test_every_course_function_that_makes_a_figure_finishes_it():
    makers = [name for name, fn in _course_functions() if _makes_figure(fn)]
    assert makers and sorted(makers) == HELPERS
    assert {"schematic", "free_body_diagrams"} <= set(HELPERS)


@pytest.mark.parametrize("name", ["schematic", "free_body_diagrams"])
def test_the_helpers_really_go_through_finish(name, monkeypatch):
    calls = []

    def spy(fig):
        calls.append(fig)
        return fig

    for mod in ("drawing", "freebody"):
        monkeypatch.setattr(f"qcar_sym.course.{mod}.finish", spy)
    fn = dict(_course_functions())[name]
    fig = fn("quarter")
    plt.close(fig)
    assert calls == [fig]


def _image_cells(path: Path):
    cells = json.loads(path.read_text())["cells"]
    for i, c in enumerate(cells):
        if c["cell_type"] == "code" and any("image/png" in o.get("data", {}) for o in c.get("outputs", [])):
            yield i, "".join(c["source"])


def _checked(source: str) -> bool:
    calls = {
        getattr(n.func, "id", getattr(n.func, "attr", ""))
        for n in ast.walk(ast.parse(source))
        if isinstance(n, ast.Call)
    }
    return bool(calls & {"finish", *HELPERS})


def test_the_notebooks_have_figures_to_check():
    assert sum(1 for p in NOTEBOOKS for _ in _image_cells(p)) >= 25


OTHERS: dict[str, str] = {}


@pytest.mark.parametrize(
    "path",
    [
        pytest.param(p, marks=pytest.mark.xfail(strict=True, reason=OTHERS[p.name[:2]]))
        if p.name[:2] in OTHERS
        else p
        for p in NOTEBOOKS
    ],
    ids=lambda p: p.name[:2],
)
def test_every_stored_figure_went_through_finish(path):
    unchecked = [i for i, src in _image_cells(path) if not _checked(src.replace("%matplotlib inline", ""))]
    assert not unchecked, f"{path.name}: cells {unchecked} store a figure that no finish() checked"


def test_the_cell_rule_catches_a_cell_without_finish():
    assert _checked("fig = schematic('quarter')\nplt.show()")
    assert _checked("plt.show(finish(fig))")
    assert not _checked("fig, ax = plt.subplots()\nax.plot([1, 2])\nplt.show()")
    assert figures.finish.__name__ == "finish"


def _installed_pins():
    lines = (ROOT / "environment.txt").read_text().splitlines()
    return dict(ln.split("==") for ln in lines if "==" in ln and not ln.startswith("#"))


def test_the_pinned_widget_packages_are_installed_and_fit_ipywidgets():
    pins = _installed_pins()
    for name in ("ipywidgets", "jupyterlab_widgets", "widgetsnbextension", "jupyterlab"):
        assert version(name) == pins[name], name
    needs = {r.name: r for r in map(Requirement, requires("ipywidgets")) if not r.marker}
    for name in ("jupyterlab_widgets", "widgetsnbextension"):
        assert needs[name].specifier.contains(pins[name]), (
            f"ipywidgets {pins['ipywidgets']} needs {needs[name]}"
        )


def _saved_widget_states():
    for path in NOTEBOOKS:
        state = json.loads(path.read_text())["metadata"].get("widgets", {}).get(WIDGET_STATE)
        if state:
            yield path, state


def test_saved_slider_state_uses_the_installed_ipywidgets_models():
    import ipywidgets

    saved = list(_saved_widget_states())
    assert [p.name[:2] for p, _ in saved] == ["04"]
    live = {}
    for w in (ipywidgets.FloatSlider(), ipywidgets.VBox(), ipywidgets.HBox(), ipywidgets.Output()):
        for m in (w, w.layout, getattr(w, "style", None)):
            if m is not None:
                live[m._model_module] = m._model_module_version
    major = int(ipywidgets.__protocol_version__.split(".")[0])
    for path, state in saved:
        assert state["version_major"] == major, path.name
        for model_id, m in state["state"].items():
            assert m["model_module_version"] == live[m["model_module"]], (
                path.name,
                model_id,
                m["model_name"],
            )
        shown = [
            o["data"]["application/vnd.jupyter.widget-view+json"]
            for c in json.loads(path.read_text())["cells"]
            for o in c.get("outputs", [])
            if "application/vnd.jupyter.widget-view+json" in o.get("data", {})
        ]
        assert shown, path.name
        for view in shown:  # every displayed widget can be rebuilt from the saved state
            assert view["version_major"] == major and view["model_id"] in state["state"], path.name


def test_jupyterlab_loads_the_widget_manager_of_the_pinned_jupyterlab_widgets():
    from importlib.metadata import files

    pkg = next(f for f in files("jupyterlab_widgets") if str(f).endswith("jupyterlab-manager/package.json"))
    manager = json.loads(pkg.locate().read_text())
    install = json.loads(pkg.locate().with_name("install.json").read_text())
    assert manager["name"] == "@jupyter-widgets/jupyterlab-manager"
    assert install["packageName"] == "jupyterlab_widgets"  # a prebuilt extension: no build step
    caret = manager["dependencies"]["@jupyterlab/application"]  # "^4.0.0"
    assert caret.startswith("^") and version("jupyterlab").split(".")[0] == caret[1:].split(".")[0]


def _slider_cell():
    """Notebook 04's setup cell and its slider cell, as one program (the live version)."""
    cells = json.loads(next(ROOT.glob("notebooks/04-*.ipynb")).read_text())["cells"]
    code = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    sliders = next(c for c in code if "widgets.FloatSlider(" in c)
    grid = next(ln for c in code for ln in c.splitlines() if ln.startswith("w = np.geomspace("))
    return code[0].replace("%matplotlib inline", ""), grid, sliders


def test_sliders_at_their_ends_redraw_figures_that_pass_finish(monkeypatch):
    setup, grid, sliders = _slider_cell()
    ns: dict = {}
    exec(setup + "\n" + grid, ns)  # noqa: S102 - the notebook's own code
    exec(sliders.replace("display(panel, out)", ""), ns)  # noqa: S102
    drawn = []
    monkeypatch.setattr(plt, "show", lambda *a, **k: drawn.append(plt.gcf()))
    S = ns["sliders"]
    base = {n: s.value for n, s in S.items()}
    cars = [{n: s.min for n, s in S.items()}, {n: s.max for n, s in S.items()}]  # every slider at an end
    cars += [base | {n: (s.min, s.max)[i % 2]} for i, (n, s) in enumerate(S.items())]  # one at a time
    for values in cars:
        ns["explore"](**values)  # finish raises on a breach
        plt.close("all")
    assert len(drawn) == len(cars) == 7
