"""CLI fuzz test: hypothesis over flag values and parameter-file contents, in process.

Asserts for every draw: the exit code is one the command documents (0 success, 1 a
documented negative answer, 2 bad input), bad input is one line on stderr, nothing raises
(no traceback), no NaN/inf in any JSON printed, and no file is left half-written (the plot
exists only after success, complete; no temporary file remains).  Ctrl-C (130) is tested in
``tests/test_cli_hostile.py``.  Examples are derandomised, without a database (conftest).
"""

import importlib
import json
import re
import sys
import tempfile
from pathlib import Path

from conftest import error_of
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from qcar_sym.models.symbols import PARAMETERS

# capsys is read (and so reset) by every run: sharing it between examples is safe
SUPPRESS = [HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.filter_too_much]

TAB1 = {"m1": 200.0, "m2": 33.0, "cs": 1600.0, "k1": 9000.0, "k2": 2e5}
SPECIAL = [
    "nan", "-nan", "inf", "-inf", "Infinity", "1e309", "-1e309", "1e-300", "1e300", "0", "-0",
    "-1", "5e-324", "9" * 400, "1_000", " 5 ", "0x10", "", "abc", "1e", "--", "--m1",
]  # fmt: skip
valid = st.floats(min_value=1e-2, max_value=1e6).map(str)
# valid values are drawn about half the time, so that successful runs are fuzzed too
numbers = st.one_of(
    valid,
    valid,
    valid,
    valid,
    st.sampled_from(SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
    st.text(max_size=6),
)
json_values = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False),
    st.floats(min_value=1e-2, max_value=1e6),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.booleans(),
    st.none(),
    st.text(max_size=4),
    st.lists(st.integers(0, 9), max_size=2),
)
param_files = st.one_of(
    st.fixed_dictionaries({n: json_values for n in PARAMETERS}).map(json.dumps),
    st.fixed_dictionaries({n: st.floats(0.1, 10.0).map(lambda f, n=n: f * TAB1[n]) for n in PARAMETERS}).map(
        json.dumps
    ),
    st.dictionaries(st.sampled_from([*PARAMETERS, "M1", "g", ""]), json_values, max_size=6).map(json.dumps),
    st.text(max_size=40),
    st.binary(max_size=40),
    st.sampled_from(["", "[]", "{}", "null", "[" * 5000, '{"m1": NaN}', '{"m1": 1e999}']),
)


def _no_nan_json(text: str):
    def refuse(name):
        raise AssertionError(f"non-finite number {name} in JSON")

    return json.loads(text, parse_constant=refuse)


def _param_flags(draw):
    """Up to three parameter flags; valid values (within a decade of Tab. 1) most of the time."""
    flags = []
    for n in draw(st.lists(st.sampled_from(PARAMETERS), max_size=3, unique=True)):
        v = draw(st.one_of(st.floats(0.1, 10.0).map(lambda f, n=n: str(f * TAB1[n])), numbers))
        flags += [f"--{n}={v}"] if draw(st.booleans()) else [f"--{n}", v]
    return flags


def _run(argv, capsys, params_content=None, allowed=(0, 2), json_mode=False, plot=False):
    """Run in a fresh temporary folder; check every invariant; return (code, out, err)."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if params_content is not None:
            f = tmp / "car.json"
            if isinstance(params_content, bytes):
                f.write_bytes(params_content)
            else:
                f.write_text(params_content, encoding="utf-8", errors="surrogatepass")
            argv = [*argv, "--params", str(f)]
        if plot:
            argv = [*argv, "--plot", str(tmp / "out" / "plot.png")]
        before = set(tmp.rglob("*"))
        code, out, err = error_of(argv, capsys)
        assert code in allowed, (argv, code, err)
        assert "Traceback" not in err
        if code == 2:
            assert out == "" and len(err.strip().splitlines()) == 1, (argv, err)
            assert err.startswith("qcar_sym"), err
        if json_mode and code in (0, 1):
            _no_nan_json(out)
        if code == 0 and not json_mode:
            assert not re.search(r"\b(nan|inf)\b", out, re.I), out
        written = set(tmp.rglob("*")) - before
        assert not [p for p in written if p.name.endswith(".tmp")], written
        png = tmp / "out" / "plot.png"
        if plot and code == 0:
            assert png.read_bytes().startswith(b"\x89PNG") and png.read_bytes().endswith(b"IEND\xaeB`\x82")
        elif plot:
            assert not png.exists()
        return code, out, err


@st.composite
def analyse_args(draw):
    argv = ["analyse"]
    if draw(st.booleans()):
        argv.append("--json")
    argv += _param_flags(draw)
    if draw(st.booleans()):
        argv += [
            "--road",
            draw(st.sampled_from(["iso8608:A", "ISO8608:h", "iso8608:Z", "iso8608:", "bump", ""])),
        ]
    if draw(st.booleans()):
        argv += ["--road-coefficient", draw(numbers)]
    if draw(st.booleans()):
        argv += ["--speed", draw(numbers)]
    return argv


# Every failure a fuzz run ever found stays an explicit example (issue 21: T1, T2).
@settings(max_examples=80, suppress_health_check=SUPPRESS)
@given(argv=analyse_args(), content=st.one_of(st.none(), st.none(), param_files))
@example(argv=["analyse", "--m1", "5e-324"], content=None)
@example(argv=["analyse", "--json", "--k2=5e-324"], content=None)
@example(argv=["analyse", "--json", "--cs", "4.9e-324"], content=None)
@example(argv=["analyse", "--json"], content=json.dumps({**TAB1, "m1": 5e-324}))
def test_fuzz_analyse(argv, content, capsys):
    _run(argv, capsys, content, json_mode="--json" in argv)


@st.composite
def report_args(draw):
    return ["report", *_param_flags(draw)]


@settings(max_examples=40, suppress_health_check=SUPPRESS)
@given(argv=report_args(), content=st.one_of(st.none(), st.none(), param_files))
@example(argv=["report", "--m1", "5e-324"], content=None)  # T1: the draw that made CI red
@example(argv=["report", "--m2=1e-310"], content=None)
def test_fuzz_report(argv, content, capsys):
    _run(argv, capsys, content)


@st.composite
def simulate_args(draw):
    """Valid flags except (half the time) one hostile field, so both outcomes are fuzzed."""
    bad = draw(
        st.sampled_from([None, None, None, "road", "controller", "duration", "fs", "speed", "seed", "param"])
    )
    vals = {
        "road": draw(st.sampled_from(["bump", "BUMP", "step", "sine", "iso8608:c", "ISO8608:A"])),
        "controller": draw(st.sampled_from(["passive", "FUZZY", "fuzzy", "skyhook", "lqr", "Lqr"])),
        "duration": draw(st.one_of(st.sampled_from(["0.6", "1", "2"]), st.floats(0.01, 2.0).map(str))),
        "fs": draw(st.sampled_from(["1000", "500", "1000.5", "2000"])),
        "speed": draw(st.one_of(st.none(), st.floats(0.5, 60.0).map(str))),
        "seed": draw(st.one_of(st.none(), st.integers(0, 2**32 - 1).map(str))),
    }
    hostile = {
        "road": st.sampled_from(["iso8608:Q", "x", "", "iso8608", "bump:"]),
        "controller": st.sampled_from(["pid", "", "fuzzy "]),
        "duration": st.one_of(st.sampled_from(["0.2", "-1", "nan", "1e400", "0", "1e9", "x", ""]), numbers),
        "fs": st.one_of(st.sampled_from(["200", "100", "nan", "-5", "1e12"]), numbers),
        "speed": numbers,
        "seed": st.one_of(st.integers(-5, 2**33).map(str), st.text(max_size=3)),
    }
    if bad in hostile:
        vals[bad] = draw(hostile[bad])
    argv = ["simulate"]
    for k, v in vals.items():
        if v is not None:
            argv += [f"--{k}", v]
    if bad == "param":
        argv += _param_flags(draw)
    if draw(st.booleans()):
        argv.append("--json")
    return argv


def _cheap(argv):
    """Keep the fuzz fast: at most 2000 samples (bigger valid runs are tested elsewhere)."""
    try:
        d = float(argv[argv.index("--duration") + 1])
        fs = float(argv[argv.index("--fs") + 1]) if "--fs" in argv else 1000.0
    except (ValueError, IndexError):
        return True
    return not (d * fs > 2000 and d * fs <= 1e6)


@settings(max_examples=60, suppress_health_check=SUPPRESS)
@given(
    argv=simulate_args().filter(_cheap),
    content=st.one_of(st.none(), st.none(), st.none(), param_files),
    plot=st.booleans(),
)
@example(argv=["simulate", "--road", "bump", "--duration", "1", "--k1", "5e-324"], content=None, plot=True)
def test_fuzz_simulate(argv, content, plot, capsys):
    _run(argv, capsys, content, json_mode="--json" in argv, plot=plot)


@st.composite
def optimise_args(draw):
    method = draw(st.sampled_from(["sqp", "SQP", "sqp", "ga", "Ga", "bfgs"]))
    argv = ["optimise", "--method", method]
    argv += ["--objective", draw(st.sampled_from(["exact", "paper", "PAPER", "Exact", "x"]))]
    argv += ["--constraints", draw(st.sampled_from(["exact", "paper", "EXACT", "exact", "y"]))]
    if draw(st.booleans()):
        argv += ["--speed", draw(st.one_of(valid, valid, numbers))]
    if draw(st.booleans()):
        argv += ["--road-coefficient", draw(st.one_of(st.floats(1e-300, 1e-3).map(repr), numbers))]
    if method == "ga":
        argv += ["--pop-size", draw(st.sampled_from(["2", "6", "0", "x"])), "--generations", "2"]
        if draw(st.booleans()):
            argv += ["--seed", draw(st.one_of(st.integers(-3, 2**33).map(str), st.just("")))]
    if draw(st.booleans()):
        argv.append("--json")
    return argv


@settings(max_examples=40, suppress_health_check=SUPPRESS)
@given(argv=optimise_args())
def test_fuzz_optimise(argv, capsys):
    code, out, err = _run(argv, capsys, allowed=(0, 1, 2), json_mode="--json" in argv)
    if code == 1:
        assert "INFEASIBLE" in (err if "--json" in argv else out)


# --- issue 21: examples that do not depend on the run ------------------------------------


def test_examples_do_not_depend_on_the_modules_loaded(tmp_path, monkeypatch):
    """The same test draws the same examples before and after a local module full of
    constants is imported (Hypothesis would otherwise mine them: conftest turns it off)."""
    seen = []

    @settings(max_examples=200, derandomize=True, database=None)
    @given(st.floats(), st.integers(), st.text(max_size=4))
    def draw(f, i, t):
        seen.append(repr((f, i, t)))

    draw()
    before = list(seen)
    consts = [f"{k}.{k}25e-3" for k in range(1, 300)] + [f"'qcar{k}'" for k in range(100)]
    consts += [str(7_000_001 + 13 * k) for k in range(300)]
    mod = tmp_path / "qcar_mined_constants.py"
    mod.write_text("VALUES = [" + ", ".join(consts) + "]\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.import_module("qcar_mined_constants")
    try:
        seen.clear()
        draw()
        assert seen == before, "Hypothesis examples changed with the modules loaded"
    finally:
        sys.modules.pop("qcar_mined_constants", None)
