"""Start-up cost of the CLI with a warm kernel cache, against the import floor.

Run: ``python bench/cli.py [--repeat 5]``.  In a fresh cache directory each command runs
once cold (deriving and storing every kernel and expression it needs), then the floor
``python -c "import numpy, scipy.linalg, sympy"`` and the warm commands run interleaved,
best of ``--repeat`` wall times each.  Agreement: every warm run prints exactly what
the cold run printed (the cache must not change a digit).  Last lines:
``analyse_warm_vs_import_floor: <x>x``, ``reproduce_warm_vs_import_floor: <x>x`` and
``analyse_full_warm_vs_import_floor: <x>x`` (``analyse --model full --json``: the
numeric transfer functions of the 7-DOF car) (ratios of wall times; the goals are
<= 2.5x, <= 5x and <= 1.0x).
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

FLOOR = [sys.executable, "-c", "import numpy, scipy.linalg, sympy"]
COMMANDS = {
    "analyse": [sys.executable, "-m", "qcar_sym", "analyse", "--json"],
    "reproduce": [sys.executable, "-m", "qcar_sym", "reproduce", "--json"],
    "analyse_full": [sys.executable, "-m", "qcar_sym", "analyse", "--model", "full", "--json"],
}


def run(cmd, env) -> tuple[float, str]:
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        env = {**os.environ, "QCAR_SYM_CACHE_DIR": d, "PYTHONHASHSEED": "0"}
        cold = {name: run(cmd, env) for name, cmd in COMMANDS.items()}
        best = {"floor": float("inf"), **{n: float("inf") for n in COMMANDS}}
        for _ in range(a.repeat):
            best["floor"] = min(best["floor"], run(FLOOR, env)[0])
            for name, cmd in COMMANDS.items():
                t, out = run(cmd, env)
                assert out == cold[name][1], f"{name}: the warm run printed something else than the cold run"
                best[name] = min(best[name], t)
    print(f"best of {a.repeat}, wall time [s]; cold = first run in an empty cache")
    print(f"{'command':<28} {'cold':>7} {'warm':>7}")
    print(f"{'import numpy, scipy, sympy':<28} {'':>7} {best['floor']:7.2f}")
    for name in COMMANDS:
        print(f"{' '.join(COMMANDS[name][3:]):<28} {cold[name][0]:7.2f} {best[name]:7.2f}")
    print(f"analyse_warm_vs_import_floor: {best['analyse'] / best['floor']:.2f}x")
    print(f"reproduce_warm_vs_import_floor: {best['reproduce'] / best['floor']:.2f}x")
    print(f"analyse_full_warm_vs_import_floor: {best['analyse_full'] / best['floor']:.2f}x")


if __name__ == "__main__":
    main()
