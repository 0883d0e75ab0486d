"""Rate forms (one module per process) and published rate sets.

* :mod:`~coolkit.rates.collisional_ionization`, :mod:`~coolkit.rates.collisional_excitation`,
  :mod:`~coolkit.rates.recombination`, :mod:`~coolkit.rates.bremsstrahlung`,
  :mod:`~coolkit.rates.compton`, :mod:`~coolkit.rates.photoionization`: pure,
  vectorized functions of T (and z, J(nu)), each citing its source.
* :class:`RateSet`: a published set of coefficients, loaded from YAML
  (built-ins: :func:`available`).
* :mod:`~coolkit.rates.uvb`: UV backgrounds.
"""

from .catalogue import PROCESSES
from .rateset import RateSet, RateSetError, available

__all__ = ["PROCESSES", "RateSet", "RateSetError", "available"]
