"""Results computed from the whole package, kept on disk (:func:`qcar_sym.diskcache.computed`):
the reproduction rows read back digit for digit and key for key, other source never reads
them, and what would not read back the same is not stored."""

import json

import pytest

from qcar_sym import diskcache as disk


def _counting(value):
    calls = []

    def compute():
        calls.append(1)
        return value

    return compute, calls


def test_a_second_call_reads_the_stored_value_and_computes_nothing(cache_dir):
    compute, calls = _counting({"b": [1.5, 2], "a": None, "c": "x"})
    first = disk.computed("test.result", compute)
    again = disk.computed("test.result", compute)
    assert calls == [1] and again == first and list(again) == ["b", "a", "c"]  # key order kept
    assert (disk.STATS.misses, disk.STATS.hits) == (1, 1)
    assert "test.result" in disk.info().names  # an entry of today's source, for `cache info`


@pytest.mark.parametrize("value", [{"t": (1, 2)}, [float("nan")], {1: "integer key"}, {"s": {1, 2}}])
def test_what_would_not_read_back_the_same_is_computed_every_time(cache_dir, value):
    compute, calls = _counting(value)
    assert disk.computed("test.odd", compute) is value
    assert disk.computed("test.odd", compute) is value
    assert calls == [1, 1] and disk.STATS.unstored == 2 and not list(cache_dir.glob("*.json"))


def test_other_source_never_reads_the_entry(cache_dir, tmp_path, monkeypatch):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("x = 1\n")
    b.write_text("x = 2\n")
    monkeypatch.setattr(disk, "package_files", lambda: (str(a),))
    assert disk.computed("test.src", lambda: 1) == 1
    monkeypatch.setattr(disk, "package_files", lambda: (str(b),))
    assert disk.computed("test.src", lambda: 2) == 2  # another file's content: computed again
    assert disk.STATS.hits == 0 and disk.STATS.misses == 2


def test_a_corrupt_entry_is_computed_again(cache_dir):
    key = disk.source_key(disk.package_files())
    assert disk.store("test.bad", key, {"json": "{not json"})
    compute, calls = _counting([3])
    assert disk.computed("test.bad", compute) == [3] and calls == [1] and disk.STATS.rebuilt == 1
    assert disk.computed("test.bad", compute) == [3] and calls == [1]  # stored again, readable


def test_the_key_covers_every_source_and_model_file_of_the_package():
    files = disk.package_files()
    names = {f.replace("\\", "/").split("qcar_sym/", 1)[1] for f in files}
    assert {
        "paper/reproduction/rms.py",
        "models/library/quarter.toml",
        "diskcache.py",
        "cli/__init__.py",
    } <= names
    assert all(f.endswith((".py", ".toml")) and "__pycache__" not in f for f in files)
    assert "numpy" in disk._versions() and "scipy" in disk._versions()


def test_the_reproduction_rows_read_back_exactly(cache_dir):
    """The rows as the process holds them, stored and read back: same JSON text (every digit,
    every key in its order), so ``reproduce`` prints the same bytes warm as cold."""
    from qcar_sym.paper.reproduction import all_rows

    rows = all_rows()
    assert disk.computed("test.rows", lambda: rows) == rows
    back = disk.computed("test.rows", lambda: pytest.fail("computed again"))
    assert json.dumps(back, indent=2) == json.dumps(rows, indent=2)


def test_the_rows_are_kept_under_one_name(monkeypatch):
    from qcar_sym.paper.reproduction import _rows_once

    seen = []
    monkeypatch.setattr(disk, "computed", lambda name, compute: seen.append(name) or ["row"])
    assert _rows_once.__wrapped__() == ["row"] and seen == ["paper.reproduction.rows"]
