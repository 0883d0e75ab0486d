"""Non-equilibrium solvers: the fast batched implicit solver and reference integrators.

* :class:`FastSolver` / :func:`advance` (:mod:`coolkit.solvers.fast`): advance
  many cells by dt at once (Rosenbrock ROS2, per-cell adaptive steps).
* :mod:`coolkit.solvers.cvode`: SUNDIALS CVODE (BDF) per cell, exact rates.
* :mod:`coolkit.solvers.cantera_net`: a Cantera reactor network built from
  the same rate-set file (fixed temperature).
* :func:`cooling_tracks` (:mod:`coolkit.solvers.tracks`): non-equilibrium
  isochoric/isobaric cooling tracks for tables.
* :mod:`coolkit.solvers.odes`: the equations and their analytic Jacobian.
"""

from .fast import AdvanceResult, ConvergenceError, FastSolver, advance
from .tracks import cooling_tracks

__all__ = ["AdvanceResult", "ConvergenceError", "FastSolver", "advance", "cooling_tracks"]
