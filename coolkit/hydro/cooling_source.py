"""Operator-split radiative cooling/heating through the public cooling API.

The harness uses cooling only through an object with the interface of
``coolkit.Cooling`` (duck typing)::

    cooling.solve(density, internal_energy, dt, species=species)
        # advances specific internal energy (and the species dict of mass
        # densities, if given) IN PLACE over dt  [CGS]
    cooling.cooling_time(density, internal_energy, species=species)
        # [s]; > 0 net cooling, < 0 net heating
    cooling.temperature(density, internal_energy, species=species)   # [K]
    cooling.equilibrium_species(density, internal_energy)             # dict

Here density is the mass density [g cm^-3], internal energy the specific
internal energy [erg g^-1]; species are mass densities keyed by
``HI, HII, HeI, HeII, HeIII, e``. The solvers carry species as mass
fractions (``fluid.scalars``, advected by the grid, carried by SPH
particles); this module converts to and from the mass densities the API
takes. The splitting (cooling over the whole hydro step at fixed density)
is first-order operator splitting (Toro 2009, ch. 15.3), applied twice per
step (Strang) by the solvers.
"""

from __future__ import annotations

import numpy as np

from .frames import StaticFrame


class CoolingSource:
    """Source term applying ``cooling.solve`` to each cell/particle.

    Parameters
    ----------
    cooling : object
        Any object with the ``coolkit.Cooling`` interface (module docstring),
        configured in CGS (``units=None``).
    frame : StaticFrame or SupercomovingEdS
        Maps code variables to CGS and gives the redshift (if any), which
        is passed on via ``cooling.set_redshift(z)`` when the cooling object
        has that method, else by setting its ``redshift`` attribute.
    track_species : bool
        Carry non-equilibrium species (network mode). They are initialised
        from ``cooling.equilibrium_species`` on first use.
    """

    def __init__(self, cooling, frame=None, track_species: bool = False):
        for meth in ("solve", "cooling_time"):
            if not callable(getattr(cooling, meth, None)):
                raise TypeError(f"cooling = {cooling!r} has no method {meth}(); "
                                "expected the coolkit.Cooling interface")
        self.cooling = cooling
        self.frame = StaticFrame() if frame is None else frame
        self.track_species = bool(track_species)

    def _set_redshift(self, t):
        z = self.frame.redshift(t)
        if z is None:
            return
        if hasattr(self.cooling, "set_redshift"):
            self.cooling.set_redshift(z)
        elif hasattr(self.cooling, "redshift"):
            self.cooling.redshift = z

    def _species(self, fluid, rho_cgs, u_cgs):
        if not self.track_species:
            return None
        if not fluid.scalars:
            sp = self.cooling.equilibrium_species(rho_cgs, u_cgs)
            fluid.scalars.update({k: np.asarray(val) / rho_cgs for k, val in sp.items()})
        return {k: X * rho_cgs for k, X in fluid.scalars.items()}

    def apply(self, fluid, t, dt):
        self._set_redshift(t)
        dt_cgs, rho_cgs, u_cgs = self.frame.to_cgs(t, dt, fluid.rho, fluid.u)
        u_new = np.array(u_cgs, dtype=float)
        species = self._species(fluid, rho_cgs, u_new)
        if species is None:
            self.cooling.solve(rho_cgs, u_new, dt_cgs)
        else:
            self.cooling.solve(rho_cgs, u_new, dt_cgs, species=species)
            for k in fluid.scalars:
                fluid.scalars[k][...] = species[k] / rho_cgs
        fluid.u[...] = self.frame.u_from_cgs(t, dt, u_new)

    def temperature(self, fluid, t):
        """Gas temperature [K] of each cell/particle via ``cooling.temperature``."""
        self._set_redshift(t)
        _, rho_cgs, u_cgs = self.frame.to_cgs(t, 0.0, fluid.rho, fluid.u)
        species = self._species(fluid, rho_cgs, u_cgs)
        if species is None:
            return self.cooling.temperature(rho_cgs, u_cgs)
        return self.cooling.temperature(rho_cgs, u_cgs, species=species)
