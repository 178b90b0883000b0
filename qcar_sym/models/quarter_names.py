"""Names of the quarter car's coordinates, states, inputs and outputs (no SymPy).

The numeric layers need these names without deriving anything; the derivation
(:mod:`qcar_sym.derivation`, :mod:`qcar_sym.derivation.rms`) re-exports them.
State ``x = (zk, zp, zk', zp')`` (eq. 20), inputs ``u = (fa, zr)``.
"""

from __future__ import annotations

__all__ = ["COORDINATES", "INPUTS", "OUTPUTS", "RMS_OUTPUTS", "STATES", "TRANSFER_FUNCTIONS"]

#: Generalised coordinates, state order and input order.
COORDINATES = ("zk", "zp")
STATES = ("zk", "zp", "zk_dot", "zp_dot")
INPUTS = ("fa", "zr")
#: Output names with their physical meaning (SI units).
OUTPUTS = {
    "zk": "body displacement [m]",
    "zp": "wheel displacement [m]",
    "body_acc": "body acceleration zk'' [m/s^2]",
    "suspension_travel": "suspension deflection zk - zp [m]",
    "tyre_deflection": "tyre deflection zp - zr [m]",
    "tyre_force": "dynamic tyre force k2 (zr - zp), compression positive [N]",
}
#: The four transfer functions of the CLI contract (output/input).
TRANSFER_FUNCTIONS = ("zk/zr", "zp/zr", "zk/fa", "zp/fa")
#: RMS outputs: body acceleration [m/s^2], suspension working space zk - zp [m] and
#: dynamic tyre load over static weight k2 (zr - zp) / ((m1 + m2) g) [-].
RMS_OUTPUTS = ("body_acc", "suspension_travel", "tyre_load_ratio")
