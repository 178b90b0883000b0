"""qcar_sym: the quarter-car suspension derived once in SymPy, evaluated in NumPy.

Import the layer you need: :mod:`qcar_sym.symbols`, :mod:`qcar_sym.derivation`,
:mod:`qcar_sym.kernels`, :mod:`qcar_sym.linear`, ...  Nothing is derived at import.
"""

from .params import QuarterCar

__all__ = ["QuarterCar", "__version__"]
__version__ = "0.1.0"
