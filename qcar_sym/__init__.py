"""qcar_sym: vehicle suspension models derived once in SymPy, evaluated in NumPy.

The package is a house of tiers, each importing only the tiers below it (held by
``tests/test_layering.py``):

==============  ==========================================================================
tier            what it holds
==============  ==========================================================================
ground floor    ``errors``, ``io``, ``diskcache``, ``fmt``, ``formula`` (parser, dimensions)
``models``      what a model is, the symbol table, :class:`Vehicle`, one file per model
``road``        eq. 28 and ISO 8608 (``road.psd``), road signals in time (``road.profiles``)
``derivation``  pure SymPy: Lagrange, M C K, state space, Laplace, TFs, RMS, zero tests
``check``       a user's formula against any symbolic model's derivation
``kernels``     the only place that lambdifies (disk cache)
``analysis``    linear model, poles, modes, stability, frequency response, RMS, metrics
``control``     passive, skyhook, LQR, the fuzzy controller (``control.flc``)
``simulation``  the closed loop in time, batched closed loop, sweeps
``design``      optimisation of any model, controller tuning
``paper``       what the reference paper prints, its routes, the reproduction table
``course``      the notebook sequence, plots, the HTML book
``cli``         ``python -m qcar_sym``
==============  ==========================================================================

The names a notebook user needs are re-exported here and imported on first use, so
``import qcar_sym`` costs nothing: :class:`Vehicle`, :func:`linear_model`, :mod:`models`,
:class:`QuarterCar`.

Examples
--------
>>> import qcar_sym
>>> lm = qcar_sym.linear_model(qcar_sym.Vehicle.default("quarter"))
>>> [round(w, 4) for w in lm.natural_frequencies()]
[6.5612, 79.5945]
"""

from __future__ import annotations

import importlib

__all__ = ["QuarterCar", "Vehicle", "__version__", "linear_model", "models"]
__version__ = "0.1.0"

#: name -> (module, attribute or None for the module itself)
_LAZY = {
    "QuarterCar": ("qcar_sym.models.params", "QuarterCar"),
    "Vehicle": ("qcar_sym.models.vehicle", "Vehicle"),
    "linear_model": ("qcar_sym.analysis.lti", "linear_model"),
    "models": ("qcar_sym.models", None),
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, attr = _LAZY[name]
    mod = importlib.import_module(module)
    value = mod if attr is None else getattr(mod, attr)
    globals()[name] = value
    return value


def __dir__():
    return sorted([*globals(), *_LAZY])
