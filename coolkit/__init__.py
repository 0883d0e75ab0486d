"""coolkit: heating, cooling and ionization of primordial (H, He) gas.

The public API:

* :class:`Cooling`, :class:`CodeUnits`: what a hydro code holds;
* :func:`equilibrium`, :func:`cooling_curve`: ionization equilibrium and
  equilibrium cooling functions on arrays;
* :class:`RateSet` (``coolkit.rates``): the published rate sets;
* ``coolkit.tables``: HDF5 cooling tables; ``coolkit.solvers``:
  non-equilibrium integrators.
"""

from importlib.metadata import PackageNotFoundError, version as _version

from .cooling import Cooling
from .cooling_function import cooling_curve
from .equilibrium import equilibrium
from .rates import RateSet
from .units import CodeUnits

try:
    __version__ = _version("coolkit")
except PackageNotFoundError:  # running from a source tree without install
    __version__ = "0.0.0+unknown"

__all__ = ["Cooling", "CodeUnits", "RateSet", "cooling_curve", "equilibrium", "__version__"]
