"""The on-disk kernel cache (issue 11): hits, misses, corruption, unusable directories,
and that a cached kernel gives the same bits (and the same printed digits) as a fresh one."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from qcar_sym import diskcache as disk
from qcar_sym import kernels as K

ROOT = Path(__file__).resolve().parent.parent
x, y = sp.symbols("x y", positive=True)


def _spec(calls):
    def build():
        calls.append(1)
        return K.Spec([sp.sqrt(x * y) + x**3 / y, sp.exp(-x) * y], (2,), (x, y))

    return build


def _entry(d: Path, name: str) -> Path:
    return d / disk.entry_name(name, disk.source_key())


def test_a_miss_derives_and_stores_then_a_hit_derives_nothing(cache_dir):
    calls = []
    f1, _ = K.compiled("test.pair", _spec(calls))
    assert calls == [1] and _entry(cache_dir, "test.pair").exists()
    f2, _ = K.compiled("test.pair", _spec(calls))
    assert calls == [1], "a hit must not call the builder"
    assert (disk.STATS.hits, disk.STATS.misses) == (1, 1)
    a, b = np.array([0.5, 2.0, 7.0]), np.array([3.0, 0.25, 1.5])
    np.testing.assert_array_equal(f1(a, b), f2(a, b))
    # the same numbers as SymPy's own lambdify of the same expressions, to the bit
    ref = sp.lambdify((x, y), [sp.sqrt(x * y) + x**3 / y, sp.exp(-x) * y], modules="numpy", cse=True)
    np.testing.assert_array_equal(f2(a, b), np.stack(ref(a, b), axis=-1))
    # and close to an independent evaluation
    np.testing.assert_allclose(f2(a, b)[:, 0], np.sqrt(a * b) + a**3 / b, rtol=1e-15)


def test_the_library_kernels_from_the_cache_equal_the_freshly_derived_ones(cache_dir):
    from qcar_sym.derivation import rms as DR
    from qcar_sym.kernels import _cheapest
    from qcar_sym.kernels import rms as KR

    outs = ("body_acc", "tyre_load_ratio")
    rng = np.random.default_rng(3)
    p = [rng.uniform(lo, hi, 50) for lo, hi in ((150, 400), (20, 60), (500, 3000), (8e3, 3e4), (1e5, 3e5))]
    KR._rms.__wrapped__("exact", outs)  # miss: derived and stored
    cached = KR._rms.__wrapped__("exact", outs)  # hit: compiled from the stored text
    assert disk.STATS.hits == 1
    # SymPy's own lambdify of the same expressions (its function object, its namespace)
    ref = sp.lambdify(
        KR._args(), [_cheapest(e) for e in KR._values("exact", outs)], modules="numpy", cse=True
    )
    np.testing.assert_array_equal(cached(*p, 1e-3, 9.81), np.stack(ref(*p, 1e-3, 9.81), axis=-1))
    # independent: the symbolic variance substituted numerically, one design
    args = (*sp.symbols("m1 m2 cs k1 k2", positive=True), DR.q, DR.g)
    v = DR.variance("body_acc").subs(dict(zip(args, [*(a[0] for a in p), 1e-3, 9.81], strict=True)))
    assert cached(*(a[0] for a in p), 1e-3, 9.81)[0] == pytest.approx(float(sp.sqrt(v)), rel=1e-12)


def test_a_model_file_is_its_own_key_and_not_another_models():
    from qcar_sym.models import get

    assert [Path(f).name for f in disk.model_files(get("quarter-seat"))] == ["quarter-seat.toml"]
    assert "quarter-seat.toml" not in {Path(f).name for f in disk.model_files(get("quarter"))}


@pytest.mark.parametrize(
    "damage",
    [
        lambda t: t[: len(t) // 2],  # truncated
        lambda t: "not json {",
        lambda t: json.dumps([1, 2, 3]),
        lambda t: t.replace("sqrt", "sqrtx"),  # edited source: the digest no longer matches
        lambda t: json.dumps({**json.loads(t), "format": 0}),
        lambda t: b"\xff\xfe garbage",  # not UTF-8
    ],
    ids=["truncated", "garbage", "wrong-type", "edited", "old-format", "binary"],
)
def test_a_corrupt_entry_is_detected_and_rebuilt(cache_dir, damage):
    calls = []
    K.compiled("test.pair", _spec(calls))
    path = _entry(cache_dir, "test.pair")
    bad = damage(path.read_text())
    path.write_bytes(bad if isinstance(bad, bytes) else bad.encode())
    f, _ = K.compiled("test.pair", _spec(calls))
    assert calls == [1, 1] and disk.STATS.rebuilt == 1
    assert f(4.0, 1.0)[0] == pytest.approx(2.0 + 64.0)
    K.compiled("test.pair", _spec(calls))  # the rebuilt entry is good again
    assert calls == [1, 1]


def test_an_entry_with_a_valid_digest_but_failing_source_is_rebuilt(cache_dir):
    calls = []
    K.compiled("test.pair", _spec(calls))
    path = _entry(cache_dir, "test.pair")
    payload = json.loads(path.read_text())
    payload["source"] = "def _lambdifygenerated(x, y):\n    return [undefined_name]\n"
    disk.store("test.pair", disk.source_key(), payload)
    f, _ = K.compiled("test.pair", _spec(calls))
    assert calls == [1, 1] and f(1.0, 1.0).shape == (2,)


def test_another_source_key_never_uses_the_entry(cache_dir, tmp_path):
    calls = []
    K.compiled("test.pair", _spec(calls))
    other = tmp_path / "model.py"
    other.write_text("# a model file changes the key\n")
    K.compiled("test.pair", _spec(calls), files=(str(other),))
    assert calls == [1, 1]
    other.write_text("# edited\n")
    disk._file_digest.cache_clear()
    K.compiled("test.pair", _spec(calls), files=(str(other),))
    assert calls == [1, 1, 1], "editing a source file must give a new key"


def test_an_unusable_directory_still_works_only_slower(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv(disk.ENV, str(blocker / "cache"))  # cannot be created
    monkeypatch.setattr(disk, "STATS", disk.Stats())
    calls = []
    f, _ = K.compiled("test.pair", _spec(calls))
    K.compiled("test.pair", _spec(calls))
    assert calls == [1, 1] and disk.STATS.write_errors == 2
    assert f(4.0, 1.0)[0] == pytest.approx(66.0)


def test_a_read_only_directory_still_works_and_leaves_no_temporary_file(cache_dir, monkeypatch):
    cache_dir.mkdir()

    def refuse(src, dst):
        raise PermissionError(13, "Permission denied", str(dst))

    monkeypatch.setattr(os, "replace", refuse)
    calls = []
    f, _ = K.compiled("test.pair", _spec(calls))
    assert calls == [1] and disk.STATS.write_errors == 1
    assert list(cache_dir.iterdir()) == []
    assert f(1.0, 4.0)[1] == pytest.approx(4 * np.exp(-1.0))


def _env(**extra) -> dict:
    """A child's environment with this checkout's package first on the path (not an
    installed qcar_sym of another checkout)."""
    path = os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH", "")) if p)
    return {**os.environ, "PYTHONPATH": path, **extra}


def _cli(args, env_dir, seed="0"):
    env = _env(**{disk.ENV: str(env_dir), "PYTHONHASHSEED": seed})
    return subprocess.run(
        [sys.executable, "-m", "qcar_sym", *args], capture_output=True, text=True, env=env, timeout=300
    )


def test_cached_and_derived_runs_print_the_same_digits_and_cache_info_clear(tmp_path):
    d = tmp_path / "c"
    cold = _cli(["analyse", "--json"], d, seed="1")  # derived under another hash seed
    assert cold.returncode == 0, cold.stderr
    info = json.loads(_cli(["cache", "info", "--json"], d).stdout)
    assert info["directory"] == str(d) and info["entries"] == info["current"] > 5
    warm = _cli(["analyse", "--json"], d)
    assert warm.stdout == cold.stdout
    cleared = _cli(["cache", "clear"], d)
    assert cleared.returncode == 0 and f"removed {info['entries']} cache entries" in cleared.stdout
    assert json.loads(_cli(["cache", "info", "--json"], d).stdout)["entries"] == 0


def test_with_a_warm_cache_the_numeric_layers_do_not_import_sympy(tmp_path):
    code = (
        "import sys\n"
        "from qcar_sym.analysis import model_summary, road_rms\n"
        "from qcar_sym.models import params\n"
        "from qcar_sym.analysis.lti import LinearModel\n"
        "from qcar_sym.models.vehicle import Vehicle\n"
        "car = params.QuarterCar.paper()\n"
        "model_summary.report_text(car); road_rms.rms_batch('quarter', car.as_dict(), 8e-4, 40.0)\n"
        "LinearModel(Vehicle.default('half')).poles\n"
        "import contextlib, io\n"
        "from qcar_sym.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['analyse', '--model', 'half', '--json']) == 0\n"
        "print('sympy' in sys.modules)\n"
    )
    env = _env(**{disk.ENV: str(tmp_path / "c")})

    def run():
        return subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300
        )  # noqa: E731

    first = run()
    assert first.returncode == 0, first.stderr
    assert first.stdout.strip() == "True"  # cold: derived
    assert run().stdout.strip() == "False"  # warm: SymPy never imported


def test_persistent_expressions_survive_corruption_and_prune_keeps_only_todays(cache_dir):
    calls = []

    @disk.persistent
    def derived(n):
        calls.append(n)
        return sp.expand((x + y) ** n)

    first = derived(3)
    derived.cache_clear()  # a new process: memory empty, disk warm
    again = derived(3)
    assert again == first and str(again) == str(first) and calls == [3]
    (entry,) = [p for p in cache_dir.glob("*.json") if "sym." in p.read_text()]
    entry.write_bytes(entry.read_bytes()[:20])  # truncated
    derived.cache_clear()
    assert derived(3) == first and calls == [3, 3] and disk.STATS.rebuilt == 1
    # an entry of other source: pruned; today's kernel and expression: kept
    K.compiled("test.pair", _spec([]))
    disk.store("test.old", "0" * 64, {"source": "", "args": [], "shape": [], "dtype": "f", "meta": {}})
    assert len(list(cache_dir.iterdir())) == 3
    assert disk.prune() == 1
    assert len(list(cache_dir.glob("*.json"))) == 2 and disk.info().stale == 0


# --- issue 21: a cache that never runs what it reads ------------------------------------------


def _library_values():
    """(name, freshly derived value) of every kind the derivation stores: expressions with
    undefined functions of t, matrices, Polys over ZZ[...], dicts, dataclasses, the rows of
    the printed-vs-exact comparison (strings, booleans).  The top level is derived again
    (``__wrapped__``: not read from any cache)."""
    from qcar_sym import derivation as D
    from qcar_sym.derivation import analysis as DA
    from qcar_sym.derivation import model as DM
    from qcar_sym.derivation import rms as DR
    from qcar_sym.paper import rms_compare

    calls = [
        ("equations_of_motion", D.equations_of_motion, ()),
        ("mck", D.mck, ()),
        ("characteristic_polynomial", D.characteristic_polynomial, ()),
        ("transfer_function", D.transfer_function, ("zk/zr",)),
        ("road_velocity_model", DR.road_velocity_model, ()),
        ("unit_variance", DR.unit_variance, ("tyre_load_ratio",)),
        ("stability_proof", DA.stability_proof, ()),
        ("natural_frequencies_squared", DA.natural_frequencies_squared, ()),
        ("model matrices", DM._matrices, ("quarter",)),
        ("model output rows", DM._output_rows, ("quarter",)),
        ("model tf", DM._tf, ("quarter", "zk/zr")),
        ("printed_over_exact", rms_compare.printed_over_exact, ("body_acc",)),
        ("compare", rms_compare.compare, ("suspension_travel",)),
    ]
    return [(name, f.__wrapped__(*args)) for name, f, args in calls]


def _assert_same(a, b, where):
    import dataclasses

    assert type(a) is type(b), where
    if isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for i, (u, v) in enumerate(zip(a, b, strict=True)):
            _assert_same(u, v, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert list(a) == list(b), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            _assert_same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    else:
        assert a == b, where
        assert str(a) == str(b) and repr(a) == repr(b), where
        if isinstance(a, sp.Basic | sp.MatrixBase):
            assert sp.srepr(a) == sp.srepr(b), where
            assert a.free_symbols == b.free_symbols, where  # with their assumptions
        if isinstance(a, sp.Poly):
            assert a.domain == b.domain and a.gens == b.gens, where


def test_issue21_X1_derived_values_round_trip_as_data_equal_and_printing_alike():
    from qcar_sym.formula import sym_json

    for name, value in _library_values():
        text = json.dumps(sym_json.encode(value), allow_nan=False)
        assert "pickle" not in text
        _assert_same(value, sym_json.decode(json.loads(text)), name)
        assert sym_json.roundtrips(value, json.loads(text)), name


def test_issue21_X1_a_stored_value_reads_back_through_persistent(cache_dir):
    from qcar_sym import derivation as D

    fresh = D.equations_of_motion.__wrapped__()

    @disk.persistent
    def eom():
        return fresh

    misses, hits = disk.STATS.misses, disk.STATS.hits
    assert eom() is fresh and disk.STATS.misses == misses + 1
    eom.cache_clear()
    back = eom()
    assert disk.STATS.hits == hits + 1 and back is not fresh
    _assert_same(fresh, back, "eom")
    zk = next(a for a in back[0].atoms(sp.Function))
    assert zk.is_real  # Function('zk', real=True): its assumption survives


def test_issue21_X1_no_pickle_in_the_package():
    for f in (ROOT / "qcar_sym").rglob("*.py"):
        text = f.read_text(encoding="utf-8")
        assert "import pickle" not in text and "pickle.load" not in text, f
        assert "from pickle" not in text and "marshal" not in text and "shelve" not in text, f


_EVIL = """
import os, pickle, sys
class Evil:
    def __reduce__(self):
        return (os.system, ("touch " + sys.argv[2],))
with open(sys.argv[1], "wb") as fh:
    pickle.dump((1, "x", "y"), fh)  # a format-1 header first, as the old entries had
    pickle.dump(Evil(), fh)
with open(sys.argv[1], "rb") as fh:
    pass
"""


def _evil_pickle(path: Path, marker: Path) -> None:
    subprocess.run([sys.executable, "-c", _EVIL, str(path), str(marker)], check=True, timeout=60)
    assert path.stat().st_size > 0 and not marker.exists()


def test_issue21_X1_a_malicious_pickle_in_the_cache_runs_nothing(tmp_path):
    d = tmp_path / "c"
    d.mkdir()
    marker = tmp_path / "marker"
    _evil_pickle(d / "evil.pkl", marker)
    # also under the name a format-1 entry of a derived value had (read by the old code)
    name = "sym.qcar_sym.derivation.mck()[]"
    _evil_pickle(d / (disk.entry_name(name, disk.source_key())[:-5] + ".pkl"), marker)
    info = _cli(["cache", "info", "--json"], d)
    assert info.returncode == 0, info.stderr
    got = json.loads(info.stdout)
    assert got["entries"] == 2 and got["stale"] == 2 and got["current"] == 0
    assert not marker.exists()
    assert _cli(["cache", "info"], d).returncode == 0 and not marker.exists()
    pruned = _cli(["cache", "prune"], d)
    assert pruned.returncode == 0 and "removed 2 stale cache entries" in pruned.stdout
    assert not marker.exists() and list(d.iterdir()) == []


def test_issue21_X1_malicious_json_entries_run_nothing(cache_dir, tmp_path):
    marker = tmp_path / "marker"
    cmd = f"__import__('os').system('touch {marker}')"
    calls = []

    @disk.persistent
    def value():
        calls.append(1)
        return sp.Integer(7)

    assert value() == 7
    key = disk.source_key()
    name = next(p for p in (json.loads(f.read_text()) for f in cache_dir.glob("*.json")))["name"]
    for bad in (
        {"sympy": cmd},
        {"sympy": f"Add(Integer(1), '{cmd}')"},  # a string would be sympified, i.e. evaluated
        {"sympy": f"Symbol('x')({cmd})"},
        {"sympy": "Integer(1).__class__"},
        {"data": "os.system", "fields": {"command": f"touch {marker}"}},
    ):
        disk.store(name, key, {"value": bad})  # a valid digest: the parser must refuse it
        value.cache_clear()
        assert value() == 7
    assert len(calls) == 6 and disk.STATS.rebuilt == 5 and not marker.exists()
    # kernel source that would act is never compiled
    K.compiled("test.pair", _spec([]))
    good = json.loads(_entry(cache_dir, "test.pair").read_text())
    for src in (
        f"import os\ndef _lambdifygenerated(x, y):\n    return [x, y]\nos.system('touch {marker}')\n",
        f"def _lambdifygenerated(x, y):\n    {cmd}\n    return [x, y]\n",
        f"def _lambdifygenerated(x, y, z=__import__('os').system('touch {marker}')):\n    return [x, y]\n",
        f"def _lambdifygenerated(x, y):\n    return [numpy.save('{marker}', x), y]\n",
    ):
        disk.store("test.pair", disk.source_key(), {**good, "source": src})
        calls = []
        K.compiled("test.pair", _spec(calls))
        assert calls == [1]
    assert not marker.exists()


@pytest.mark.parametrize(
    "source",
    [
        "import os\ndef _lambdifygenerated(x):\n    return [x]\n",
        "def _lambdifygenerated(x):\n    import os\n    return [x]\n",
        "def _lambdifygenerated(x):\n    return [__import__('os')]\n",
        "def _lambdifygenerated(x):\n    return [open('f')]\n",
        "def _lambdifygenerated(x):\n    return [numpy.save('f', x)]\n",
        "def _lambdifygenerated(x):\n    return [numpy.lib.npyio]\n",
        "def _lambdifygenerated(x):\n    return [x.__class__]\n",
        "def _lambdifygenerated(x):\n    return [(lambda: 1)()]\n",
        "def _lambdifygenerated(x):\n    return [[0] * 10**9]\n",
        "def _lambdifygenerated(x):\n    return [x ** 100000]\n",
        "def _lambdifygenerated(x):\n    return [9 ** x]\n",
        "def _lambdifygenerated(x):\n    return ['text']\n",
        "def _lambdifygenerated(x):\n    return [x[0]]\n",
        "def _lambdifygenerated(x):\n    return [getattr(x, 'y')]\n",
        "def _lambdifygenerated(x):\n    return [builtins.exec('1')]\n",
        "def _lambdifygenerated(x):\n    return [x]\ndef other():\n    pass\n",
        "@numpy.vectorize\ndef _lambdifygenerated(x):\n    return [x]\n",
        "def _lambdifygenerated(*x):\n    return [x]\n",
        "def _lambdifygenerated(x):\n    for i in range(3):\n        x = x\n    return [x]\n",
        "def _lambdifygenerated(x):\n    y.z = 1\n    return [x]\n",
        "def other(x):\n    return [x]\n",
        "def _lambdifygenerated(x):\n    return [x](\n",
    ],
)
def test_issue21_X1_kernel_source_outside_lambdify_output_is_refused(source):
    with pytest.raises(K.UnsafeSource):
        K.check_source(source)


def test_issue21_X1_lambdify_output_passes_the_source_check():
    t = sp.Symbol("t")
    exprs = [sp.sqrt(x * y) + x**3 / y, sp.exp(-x) * y, sp.Rational(3, 2) * x ** sp.Rational(3, 2), sp.pi * t]
    src = K._generate(K.Spec(exprs, (4,), (x, y, t)))["source"]
    K.check_source(src)
    cplx = K._generate(K.Spec([sp.I * x + y**-2], (1,), (x, y)))["source"]
    K.check_source(cplx)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "Add(Integer(1), 'x')",
        "Mul(Symbol('x'), [Integer(1)])",
        "Symbol('x', evil=True)",
        "Symbol('x', positive=1)",
        "Symbol(Integer(1))",
        "Function('f')('x')",
        "Symbol('x')(Integer(1))",
        "Integer('5')",
        "Float('nan')",
        "Float('1', precision=100000)",
        "Pow(Integer(10), Integer(100000))",
        "Integer(1) + Integer(2)",
        "Integer(1).p",
        "Integer(1)[0]",
        "sympify('x')",
        "Integer(1), Integer(2)",
        "Add(Integer(1)",
        "Integer(1))",
        "-'x'",
        "S.Half",
        "",
    ],
)
def test_issue21_X1_the_srepr_parser_refuses_everything_else(text):
    from qcar_sym.formula import sym_json

    with pytest.raises((sym_json.Unstorable, ValueError)):
        sym_json.parse_srepr(text)


def test_issue21_X1_the_srepr_parser_reads_what_srepr_writes():
    from qcar_sym.formula import sym_json

    t = sp.Symbol("t", real=True)
    zk = sp.Function("zk", real=True)
    values = [
        zk(t).diff(t, 2) - sp.Rational(-3, 7) * sp.Float("2.5") * zk(t),
        sp.Piecewise((x, x > 1), (0, True)),
        -sp.oo + sp.I * sp.pi + sp.E,
        sp.zeros(0, 3),
        sp.ImmutableMatrix([[x, 1], [y, sp.sqrt(2)]]),
        sp.Matrix([[x**-2, sp.exp(-x)]]),
        sp.Abs(sp.Symbol("z")) + sp.Max(x, y),
        sp.Integer(-(10**50)),
    ]
    for v in values:
        _assert_same(v, sym_json.parse_srepr(sym_json.srepr(v)), sp.srepr(v))
    for p in (
        sp.Poly(x**2 + 3 * y * x + 1, x),
        sp.Poly(sp.Rational(1, 2) * x**3 - 1, x),
        sp.Poly(x * y - sp.Rational(2, 3) * y, x, domain=sp.QQ[y]),
        sp.Poly(sp.sqrt(2) * x + 1, x, domain=sp.EX),
    ):
        _assert_same(p, sym_json.decode(json.loads(json.dumps(sym_json.encode(p)))), str(p))


def _prompt(args, d, **kw):
    """The CLI on cache directory ``d``, with a timeout only as a guard against a hang."""
    env = _env(**{disk.ENV: str(d)})
    return subprocess.run(
        [sys.executable, "-m", "qcar_sym", *args], capture_output=True, text=True, env=env, timeout=120, **kw
    )


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_issue21_T5_H3_a_fifo_and_a_link_to_dev_zero_are_never_read(tmp_path):
    d = tmp_path / "c"
    d.mkdir()
    os.mkfifo(d / "x.json")
    (d / "z.json").symlink_to("/dev/zero")
    (d / "big.json").symlink_to(tmp_path / "sparse")
    with open(tmp_path / "sparse", "wb") as fh:
        fh.truncate(disk.MAX_ENTRY_BYTES + 1)
    (d / "dir.json").mkdir()
    with open(d / "huge.json", "wb") as fh:
        fh.truncate(disk.MAX_ENTRY_BYTES + 1)
    info = _prompt(["cache", "info", "--json"], d)
    assert info.returncode == 0, info.stderr
    got = json.loads(info.stdout)
    assert (got["entries"], got["current"], got["stale"], got["unreadable"]) == (4, 0, 0, 4)
    text = _prompt(["cache", "info"], d)
    assert text.returncode == 0 and "4 unreadable (not entries)" in text.stdout
    pruned = _prompt(["cache", "prune"], d)
    assert pruned.returncode == 0 and "removed 4 stale cache entries" in pruned.stdout
    assert sorted(p.name for p in d.iterdir()) == ["dir.json"]
    assert (tmp_path / "sparse").exists()  # a link is removed, never its target


def test_issue21_T5_H3_a_fifo_named_like_an_entry_is_rebuilt_not_waited_on(cache_dir):
    cache_dir.mkdir()
    os.mkfifo(_entry(cache_dir, "test.pair"))
    calls = []
    f, _ = K.compiled("test.pair", _spec(calls))  # would block in open() without O_NONBLOCK
    assert calls == [1] and disk.STATS.rebuilt == 1 and f(4.0, 1.0)[0] == pytest.approx(66.0)
    assert _entry(cache_dir, "test.pair").is_file()  # replaced by the rebuilt entry


def test_issue21_U9_entries_keyed_on_files_outside_SOURCES_are_current_and_kept(cache_dir):
    from qcar_sym.paper import rms_compare

    assert "paper/rms_compare.py" not in disk.SOURCES  # the case prune used to delete

    @disk.persistent(sources=rms_compare._SOURCES)
    def compared(n):
        return sp.Integer(n)

    @disk.persistent(model_arg=True)
    def of_model(name):
        return sp.Symbol(name)

    compared(2), of_model("half")
    K.compiled("test.pair", _spec([]))
    i = disk.info()
    assert (i.entries, i.current, i.stale, i.unreadable) == (3, 3, 0, 0)
    assert disk.prune() == 0 and len(list(cache_dir.glob("*.json"))) == 3
    # an edited file of such a key makes its entry stale (and only then is it pruned)
    entry = next(f for f in cache_dir.glob("*.json") if "compared" in f.read_text())
    payload = json.loads(entry.read_text())
    assert payload["files"] == ["paper/rms_compare.py", "formula/dimensions.py"]
    disk.store(
        payload["name"], "f" * 64, {"value": payload["value"]}, tuple(disk._PKG / f for f in payload["files"])
    )
    assert disk.info().stale == 1 and disk.prune() == 1 and disk.info().current == 3


def test_issue21_U9_a_fresh_cache_has_nothing_stale(tmp_path):
    d = tmp_path / "c"
    assert _prompt(["analyse", "--json", "--model", "quarter-seat"], d).returncode == 0
    got = json.loads(_prompt(["cache", "info", "--json"], d).stdout)
    assert got["entries"] == got["current"] > 5 and got["stale"] == got["unreadable"] == 0
    assert f"({got['current']} of today's source, 0 stale)" in _prompt(["cache", "info"], d).stdout
    assert "removed 0 stale" in _prompt(["cache", "prune"], d).stdout


def test_issue21_U8_a_cache_dir_that_is_a_file_is_reported_unusable(tmp_path):
    f = tmp_path / "a-file"
    f.write_text("")
    for d, what in ((f, "it is a file, not a directory"), (f / "sub", f"{f} is a file, not a directory")):
        got = json.loads(_prompt(["cache", "info", "--json"], d).stdout)
        assert got["exists"] is False and got["writable"] is False and got["problem"] == what
        text = _prompt(["cache", "info"], d).stdout
        assert f"(unusable: {what}; kernels are derived in every process)" in text
        assert "not created yet" not in text and "writable" not in text.splitlines()[0].split("(")[1]
    missing = json.loads(_prompt(["cache", "info", "--json"], tmp_path / "new" / "c").stdout)
    assert missing["exists"] is False and missing["writable"] is True and missing["problem"] == ""
