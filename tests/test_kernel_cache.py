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


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv(disk.ENV, str(d))
    monkeypatch.setattr(disk, "STATS", disk.Stats())
    return d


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


def test_a_model_built_on_another_model_has_both_files_in_its_key():
    from qcar_sym.models import get

    names = {Path(f).name for f in disk.model_files(get("quarter-seat"))}
    assert {"quarter_seat.py", "quarter.py"} <= names  # quarter_seat imports quarter's MODEL
    assert "quarter_seat.py" not in {Path(f).name for f in disk.model_files(get("quarter"))}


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


def _cli(args, env_dir, seed="0"):
    env = {**os.environ, disk.ENV: str(env_dir), "PYTHONHASHSEED": seed}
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
        "from qcar_sym.analysis import model_summary, rms\n"
        "from qcar_sym.models import params\n"
        "from qcar_sym.analysis.lti import LinearModel\n"
        "from qcar_sym.models.vehicle import Vehicle\n"
        "car = params.QuarterCar.paper()\n"
        "model_summary.report_text(car); rms.rms(car, 8e-4)\n"
        "LinearModel(Vehicle.default('half')).poles\n"
        "print('sympy' in sys.modules)\n"
    )
    env = {**os.environ, disk.ENV: str(tmp_path / "c")}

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
    assert derived(3) == first and calls == [3]
    (pkl,) = cache_dir.glob("*.pkl")
    pkl.write_bytes(pkl.read_bytes()[:20])  # truncated
    derived.cache_clear()
    assert derived(3) == first and calls == [3, 3] and disk.STATS.rebuilt == 1
    # an entry of other source: pruned; today's kernel and expression: kept
    K.compiled("test.pair", _spec([]))
    disk.store("test.old", "0" * 64, {"source": "", "args": [], "shape": [], "dtype": "f", "meta": {}})
    assert len(list(cache_dir.iterdir())) == 3
    assert disk.prune() == 1
    assert sorted(p.suffix for p in cache_dir.iterdir()) == [".json", ".pkl"]
