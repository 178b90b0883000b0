"""Names of the quarter car's coordinates, states, inputs and outputs (no SymPy).

The numeric layers need these names without deriving anything; the derivation
(:mod:`qcar_sym.derivation`, :mod:`qcar_sym.derivation.rms`) re-exports them.
State ``x = (zk, zp, zk', zp')`` (eq. 20), inputs ``u = (fa, zr)``.
"""

from __future__ import annotations

from functools import cache

__all__ = ["COORDINATES", "INPUTS", "OUTPUTS", "RMS_OUTPUTS", "STATES", "TRANSFER_FUNCTIONS"]  # noqa: F822

#: Generalised coordinates, state order and input order.
COORDINATES = ("zk", "zp")
STATES = ("zk", "zp", "zk_dot", "zp_dot")
INPUTS = ("fa", "zr")
#: The four transfer functions of the CLI contract (output/input).
TRANSFER_FUNCTIONS = ("zk/zr", "zp/zr", "zk/fa", "zp/fa")
#: RMS outputs: body acceleration [m/s^2], suspension working space zk - zp [m] and
#: dynamic tyre load over static weight k2 (zr - zp) / ((m1 + m2) g) [-].
RMS_OUTPUTS = ("body_acc", "suspension_travel", "tyre_load_ratio")


@cache
def _outputs() -> dict[str, str]:
    """Output names with their meaning [SI unit] as the model ``quarter`` has them (but tyre_force)."""
    from . import get

    q = get("quarter").output
    names = ("zk", "zp", "body_acc", "suspension_travel", "tyre_deflection")
    own = {"tyre_force": "dynamic tyre force k2 (zr - zp), compression positive [N]"}
    return {n: f"{q(n).meaning} [{q(n).unit}]" for n in names} | own


def __getattr__(name: str):
    if name == "OUTPUTS":  # read on first use: no model file is read at import
        return _outputs()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
