"""Sweeps (issue 12): rows equal `simulate --json` row by row, local processes and a dask
cluster give the local rows, the CSV grows by whole chunks, bad flags are one line."""

import csv
import json
import os

import numpy as np
import pytest

from qcar_sym.cli import main
from qcar_sym.models.vehicle import Vehicle
from qcar_sym.simulation import sweep as SW
from qcar_sym.simulation.model_simulate import simulate_model_road
from qcar_sym.simulation.sweep import design_points, sweep

SHORT = ["--duration", "1", "--road", "iso8608:C"]


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _same_rows(a, b):
    assert [(r["design"], r["seed"]) for r in a] == [(r["design"], r["seed"]) for r in b]
    for x, y in zip(a, b, strict=True):
        assert x["parameters"] == y["parameters"]
        assert x["metrics"].keys() == y["metrics"].keys()
        for k, v in y["metrics"].items():
            assert x["metrics"][k] == (v if isinstance(v, str) else pytest.approx(v, rel=1e-9)), k


@pytest.mark.parametrize("controller", ["fuzzy", "lqr"])
def test_quarter_rows_equal_simulate_json_row_by_row(capsys, controller):
    code, out, _ = _run(
        capsys, "sweep", "--vary", "cs=1000:2500", "--vary", "k1=8000:12000", "--designs", "2",
        "--seeds", "2", "--param", "m1=220", "--controller", controller, "--json", *SHORT,
    )  # fmt: skip
    assert code == 0
    rows = json.loads(out)["rows"]
    assert [(r["design"], r["seed"]) for r in rows] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    for r in rows:
        p = r["parameters"]
        assert set(p) == {"m1", "m2", "cs", "k1", "k2", "ct"} and p["m1"] == 220.0
        assert 1000 <= p["cs"] <= 2500 and 8000 <= p["k1"] <= 12000
        flags = [f"--{k}={p[k]!r}" for k in ("m1", "m2", "cs", "k1", "k2")]
        code, out, _ = _run(
            capsys, "simulate", *flags, "--controller", controller, "--seed", str(r["seed"]), *SHORT, "--json"
        )
        assert code == 0
        want = json.loads(out)["metrics"]
        # the sweep's columns are simulate's summary keys, in simulate's order (simulate adds
        # <output>_rms/_peak of every output after them)
        assert list(r["metrics"]) == list(want)[: len(r["metrics"])] and "comfort_class" in r["metrics"]
        for k, v in r["metrics"].items():
            assert v == (want[k] if isinstance(v, str) else pytest.approx(want[k], rel=1e-9)), k


def test_half_car_rows_are_model_simulate_metrics():
    t = sweep(
        "half",
        {"ksf": (15000.0, 25000.0)},
        2,
        "grid",
        seeds=2,
        road="iso8608:C",
        controller="skyhook",
        duration=1.0,
        workers=1,
    )
    assert t["ksf"].tolist() == [15000.0, 15000.0, 25000.0, 25000.0]
    for r in t.rows():
        v = Vehicle.from_mapping("half", r["parameters"])
        want = simulate_model_road(v, "iso8608:C", "skyhook", duration=1.0, seed=r["seed"]).metrics()
        assert tuple(r["metrics"]) == SW.metric_names("half") and r["metrics"].keys() == want.keys()
        for k, x in want.items():
            assert r["metrics"][k] == pytest.approx(x, rel=1e-9, abs=1e-12)


def test_lhs_is_a_seeded_latin_hypercube_and_grid_every_combination():
    box = {"cs": (1000.0, 2000.0), "k1": (8000.0, 12000.0)}
    a = design_points("quarter", box, 10, "lhs", 3)
    b = design_points("quarter", box, 10, "lhs", 3)
    c = design_points("quarter", box, 10, "lhs", 4)
    assert [v.values for v in a] == [v.values for v in b] != [v.values for v in c]
    for name, (lo, hi) in box.items():
        x = np.array([v.as_dict()[name] for v in a])
        strata = np.floor((x - lo) / (hi - lo) * 10).astype(int)
        assert sorted(strata.tolist()) == list(range(10))  # one point per stratum
    g = design_points("quarter", box, 3, "grid", params={"m2": 40.0})
    assert len(g) == 9 and {v.as_dict()["m2"] for v in g} == {40.0}
    assert [(v.as_dict()["cs"], v.as_dict()["k1"]) for v in g[:4]] == [
        (1000.0, 8000.0), (1000.0, 10000.0), (1000.0, 12000.0), (1500.0, 8000.0)
    ]  # fmt: skip


def test_local_processes_give_the_rows_of_this_process():
    kw = dict(
        vary={"cs": (900.0, 2000.0)}, designs=3, seeds=2, road="iso8608:B", controller="fuzzy", duration=0.6
    )
    here = sweep("quarter", workers=1, **kw)
    pool = sweep("quarter", workers=2, chunk=2, **kw)
    _same_rows(pool.rows(), here.rows())


@pytest.mark.parametrize("processes", [False, True])
def test_dask_cluster_gives_the_local_rows(capsys, tmp_path, processes):
    distributed = pytest.importorskip("distributed")
    # dask's worker processes set OMP/MKL/OPENBLAS_NUM_THREADS and PYTHONHASHSEED in this
    # process's environment and leave them: restore it afterwards (later notebook kernels
    # inherit it)
    saved = dict(os.environ)
    argv = [
        "sweep",
        "--vary",
        "cs=1000:2500",
        "--designs",
        "3",
        "--seeds",
        "2",
        "--controller",
        "skyhook",
        "--chunk",
        "2",
    ]
    argv += ["--duration", "0.5", "--road", "iso8608:C", "--json"]
    code, out, _ = _run(capsys, *argv, "--workers", "1")
    local = json.loads(out)["rows"]
    try:
        with distributed.LocalCluster(
            n_workers=2 if processes else 1,
            processes=processes,
            threads_per_worker=1,
            dashboard_address=None,
            host="127.0.0.1",
            protocol="tcp://",
        ) as cluster:
            code, out, _ = _run(
                capsys, *argv, "--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "d.csv")
            )
            assert code == 0
    finally:
        os.environ.clear()
        os.environ.update(saved)
    _same_rows(json.loads(out)["rows"], local)
    with open(tmp_path / "d.csv") as fh:
        assert len(list(csv.DictReader(fh))) == 6


def test_csv_columns_and_rows_equal_the_json(capsys, tmp_path):
    out_csv = tmp_path / "s.csv"
    argv = ["sweep", "--model", "quarter", "--vary", "k2=150000:250000", "--designs", "3", "--seeds", "1"]
    argv += ["--controller", "passive", "--chunk", "1", "--workers", "1", *SHORT]
    code, out, _ = _run(capsys, *argv, "--json")
    rows = json.loads(out)["rows"]
    code, out, _ = _run(capsys, *argv, "--out", str(out_csv))
    assert code == 0 and "3 rows" in out
    with open(out_csv) as fh:
        reader = csv.DictReader(fh)
        head = reader.fieldnames
        got = list(reader)
    assert head == [
        "design",
        "seed",
        *Vehicle.default("quarter").model.parameter_names,
        *SW.metric_names("quarter"),
    ]
    for g, r in zip(got, rows, strict=True):
        assert int(g["design"]) == r["design"] and float(g["k2"]) == r["parameters"]["k2"]
        assert float(g["body_acc_rms_m_s2"]) == r["metrics"]["body_acc_rms_m_s2"]  # repr round-trips
        assert g["comfort_class"] == r["metrics"]["comfort_class"]


def test_ctrl_c_exits_130_keeping_whole_finished_chunks(capsys, tmp_path, monkeypatch):
    calls = []
    real = SW.run_chunk

    def interrupted(spec, items):
        calls.append(len(items))
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(spec, items)

    monkeypatch.setattr(SW, "run_chunk", interrupted)
    out_csv = tmp_path / "s.csv"
    argv = ["sweep", "--vary", "cs=1000:2000", "--designs", "4", "--seeds", "2", "--controller", "lqr"]
    code, _, err = _run(capsys, *argv, "--chunk", "3", "--workers", "1", "--out", str(out_csv), *SHORT)
    assert code == 130 and "interrupted" in err
    text = out_csv.read_text()
    assert text.endswith("\n")
    lines = text.splitlines()
    assert len(lines) == 1 + 6  # header + the two finished chunks of 3
    assert [ln.split(",")[:2] for ln in lines[1:]] == [
        ["0", "0"],
        ["0", "1"],
        ["1", "0"],
        ["1", "1"],
        ["2", "0"],
        ["2", "1"],
    ]


def test_progress_bar_on_request(capsys):
    argv = ["sweep", "--vary", "cs=1000:2000", "--designs", "2", "--controller", "passive", "--workers", "1"]
    code, out, err = _run(capsys, *argv, "--chunk", "1", "--progress", *SHORT)
    assert code == 0 and "2/2 simulations" in err and "1/2 simulations" in err
    assert out.splitlines()[0].startswith("design,seed,m1,")


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--vary", "cs=3:1"], "--vary: cs = 3:1 is out of range: need finite LO < HI"),
        (["--vary", "cs"], "expected NAME=LO:HI"),
        (["--vary", "zz=1:2"], "unknown parameter 'zz' of model 'quarter'"),
        (["--vary", "k1=-5:10"], "k1 = -5.0 is out of range"),
        (["--vary", "cs=1:2", "--param", "cs=3"], "either varied or fixed"),
        (
            ["--vary", "cs=1:2", "--designs", "0"],
            "--designs = 0 is out of range: must be an integer 1..100000",
        ),
        (["--vary", "cs=1:2", "--seeds", "0"], "--seeds = 0 is out of range"),
        (["--vary", "cs=1:2", "--fs", "150"], "--fs = 150 is out of range: --fs must be > 200 Hz"),
        (["--vary", "cs=1:2", "--duration", "2000"], "--duration * --fs = 2e+06 samples is out of range"),
        (["--vary", "cs=1:2", "--out", "x.txt"], "--out 'x.txt' is not a .csv file"),
        (["--vary", "cs=1:2", "--scheduler", "nowhere"], "expected tcp://HOST:PORT"),
        (["--vary", "cs=1:2", "--road", "gravel"], "road 'gravel' is unknown"),
        (["--vary", "cs=1:2", "--controller", "pid"], "controller 'pid' is unknown"),
        (
            ["--vary", "cs=1:2", "--vary", "k1=1e4:2e4", "--sampling", "grid", "--designs", "1001"],
            "simulations is out of range",
        ),
    ],
)
def test_bad_flags_are_one_line_errors(capsys, flags, message):
    base = {"--designs": "2", "--road": "bump", "--controller": "passive"}
    argv = ["sweep", *flags]
    for k, v in base.items():
        if k not in flags:
            argv += [k, v]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert message in err and err.count("\n") == 1, err


# ------------------------------------------------ hardening (issue 21: D1, D2, S5, T4, H1, C1, U7)


def _leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".partial"))


def test_d1_a_sweep_that_fails_late_leaves_an_existing_out_as_it_was(tmp_path, monkeypatch):
    out_csv = tmp_path / "s.csv"
    out_csv.write_text("earlier results\n")
    real = SW.run_chunk
    calls = []

    def fails_on_the_second_chunk(spec, items):
        calls.append(1)
        if len(calls) == 2:
            raise SW.InputError("found late: the cluster went away")
        return real(spec, items)

    monkeypatch.setattr(SW, "run_chunk", fails_on_the_second_chunk)
    with pytest.raises(SW.InputError, match="found late"):
        sweep("quarter", {"cs": (1000.0, 2000.0)}, 3, "grid", road="iso8608:C", duration=1.0,
              workers=1, chunk=1, out=out_csv)  # fmt: skip
    assert out_csv.read_text() == "earlier results\n" and _leftovers(tmp_path) == []


def test_d2_a_write_error_leaves_no_half_row_and_the_old_out(tmp_path, monkeypatch):
    out_csv = tmp_path / "s.csv"
    out_csv.write_text("earlier results\n")
    real_write = os.write
    writes = []

    def disk_full_on_the_second_chunk(fd, data):
        writes.append(len(data))
        if len(writes) == 3:  # header, chunk 1, then chunk 2: half of it, then ENOSPC
            real_write(fd, bytes(data[: len(data) // 2]))
            raise OSError(28, "No space left on device")
        return real_write(fd, data)

    monkeypatch.setattr(SW.os, "write", disk_full_on_the_second_chunk)
    with pytest.raises(OSError, match="No space left") as info:
        sweep("quarter", {"cs": (1000.0, 2000.0)}, 3, "grid", road="iso8608:C", duration=1.0,
              workers=1, chunk=1, out=out_csv)  # fmt: skip
    assert info.value.filename == str(out_csv)  # the error names the file the user typed
    assert out_csv.read_text() == "earlier results\n" and _leftovers(tmp_path) == []


def test_d1_cli_exit_2_and_out_untouched(capsys, tmp_path, monkeypatch):
    out_csv = tmp_path / "s.csv"
    out_csv.write_text("earlier results\n")

    def unreachable(address, timeout):
        raise SW.InputError(f"--scheduler {address!r}: cannot connect")

    monkeypatch.setattr(SW, "_connect", unreachable)
    code, _, err = _run(capsys, "sweep", "--vary", "cs=1000:2000", "--designs", "2", "--controller", "passive",
                        "--scheduler", "tcp://127.0.0.1:9", "--out", str(out_csv), *SHORT)  # fmt: skip
    assert code == 2 and err.count("\n") == 1
    assert out_csv.read_text() == "earlier results\n" and _leftovers(tmp_path) == []


def test_a_finished_sweep_gives_out_the_usual_file_mode(tmp_path):
    out_csv = tmp_path / "s.csv"
    sweep(
        "quarter", {"cs": (1000.0, 2000.0)}, 2, "grid", road="iso8608:C", duration=1.0, workers=1, out=out_csv
    )
    umask = os.umask(0)
    os.umask(umask)
    assert out_csv.stat().st_mode & 0o777 == 0o666 & ~umask and _leftovers(tmp_path) == []


@pytest.mark.parametrize(
    ("road", "flags"),
    [
        ("bump", {"duration": 0.4}),  # the bump starts at 0.5 s
        ("step", {"duration": 0.4}),
    ],
)
def test_s5_every_row_of_a_flat_road_is_refused(road, flags):
    with pytest.raises(SW.InputError, match="the road is flat"):
        sweep("quarter", {"cs": (1000.0, 2000.0)}, 2, "grid", road=road, workers=1, **flags)


def test_s5_cli_flat_road_is_exit_2(capsys):
    code, _, err = _run(capsys, "sweep", "--vary", "cs=1000:2000", "--designs", "2", "--road", "bump",
                        "--controller", "passive", "--duration", "0.4", "--workers", "1")  # fmt: skip
    assert code == 2 and "flat" in err and "--duration" in err and err.count("\n") == 1


def test_s5_a_non_finite_metric_is_refused(monkeypatch):
    class Broken:
        def __init__(self, b):
            self.b = b

        def __getattr__(self, name):
            return getattr(self.b, name)

        def summary(self, i):
            return {**self.b.summary(i), "body_acc_rms_m_s2": float("nan")}

    import qcar_sym.simulation.batch_simulate as BS

    real_batch = BS.simulate_batch_roads
    monkeypatch.setattr(BS, "simulate_batch_roads", lambda *a, **k: Broken(real_batch(*a, **k)))
    with pytest.raises(SW.InputError, match="body_acc_rms_m_s2 = nan is not finite"):
        sweep("quarter", {"cs": (1000.0, 2000.0)}, 2, "grid", road="iso8608:C", duration=1.0, workers=1)


def _server(reply: bytes | None):
    """A TCP server on a free loopback port: it accepts and then sends ``reply`` (or nothing)."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()
    held = []

    def serve():
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            held.append(conn)
            if reply is not None:
                conn.sendall(reply)

    threading.Thread(target=serve, daemon=True).start()
    return srv, held


@pytest.mark.parametrize(
    "reply", [None, b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n" * 4], ids=["silent", "http"]
)
def test_t4_h1_a_peer_that_is_no_dask_scheduler_is_one_line(reply):
    pytest.importorskip("distributed")
    srv, held = _server(reply)
    try:
        with pytest.raises(SW.InputError) as info:
            SW._connect(f"tcp://127.0.0.1:{srv.getsockname()[1]}", 1.0)
    finally:
        srv.close()
        for c in held:
            c.close()
    msg = str(info.value)
    assert msg.startswith("--scheduler 'tcp://127.0.0.1:") and "\n" not in msg and len(msg) < 400
    # silent: the time limit; HTTP: distributed misreads a frame length (or the limit, on a slow machine)
    assert "no dask scheduler answered within 1 s" in msg or "does not speak the dask protocol" in msg


@pytest.mark.parametrize("value", ["0", "-1", "nan", "1e9", "x"])
def test_scheduler_timeout_range(capsys, value):
    try:
        code = main(["sweep", "--vary", "cs=1:2", "--designs", "2", "--road", "bump", "--controller", "passive",
                     "--scheduler-timeout", value])  # fmt: skip
    except SystemExit as exc:  # argparse's errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and "--scheduler-timeout" in err and err.count("\n") == 1, err


def test_c1_tracks_and_sampling_any_case(capsys):
    code, out, _ = _run(capsys, "sweep", "--vary", "cs=1000:2000", "--designs", "2", "--controller", "passive",
                        "--tracks", "CORRELATED", "--sampling", "GRID", "--workers", "1", "--json", *SHORT)  # fmt: skip
    assert code == 0 and len(json.loads(out)["rows"]) == 2


def test_u7_ctrl_c_is_one_line(capsys, monkeypatch):
    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(SW, "sweep", interrupted)
    code, _, err = _run(capsys, "sweep", "--vary", "cs=1000:2000", "--designs", "2", "--controller", "passive",
                        *SHORT)  # fmt: skip
    assert code == 130 and err == "qcar_sym: interrupted\n"
