"""On-disk layout of a coolkit cooling table (HDF5) and its checksum.

Layout (schema :data:`SCHEMA_VERSION`)::

    /                      attributes: see REQUIRED_ATTRS
    /axes/log10_nH         (n_nH,)  log10 n_H [cm^-3], uniformly spaced
    /axes/z                (n_z,)   redshift, strictly increasing
    /axes/log10_T          (n_T,)   log10 T [K], uniformly spaced
    /data/<name>           (n_nH, n_z, n_T) float64, attribute ``units``

The storage order (n_H, z, T) with T varying fastest is the order of
Grackle's ``CloudyData_*.h5`` tables (Smith et al. 2017, MNRAS 466, 2217),
so the Grackle export is a straight copy of the arrays.

The checksum is ``sha256:<hex>`` of, in this order: each axis in
:data:`AXES` order, then each dataset in sorted name order; for each array
the UTF-8 name, a NUL byte, its shape as little-endian int64 values and its
values as little-endian float64 in C order.
"""

from __future__ import annotations

import hashlib

import numpy as np

#: Written to and required from the ``schema`` root attribute.
SCHEMA_VERSION = "coolkit-cooling-table/1"
#: Table kinds: ionization equilibrium, or non-equilibrium cooling tracks.
KINDS = ("equilibrium", "isochoric", "isobaric")
#: Axis datasets in storage order (the data arrays' dimension order).
AXES = ("log10_nH", "z", "log10_T")
AXIS_UNITS = {"log10_nH": "log10(cm^-3)", "z": "1", "log10_T": "log10(K)"}
#: Root attributes every table carries (all strings except X).
REQUIRED_ATTRS = ("schema", "kind", "coolkit_version", "rates", "uvb", "X", "recipe", "command",
                  "checksum")
#: Datasets every table must have (the per-process cool_*/heat_* come on top).
REQUIRED_DATA = ("net_over_nH2", "cooling_over_nH2", "heating_over_nH2", "ne_over_nH", "mu",
                 "x_HI", "x_HII", "x_HeI", "x_HeII", "x_HeIII", "f_T")
#: Datasets that may be negative: interpolated linearly, never in log.
SIGNED = frozenset({"net_over_nH2"})
#: Columns of :meth:`coolkit.cooling_function.CoolingCurve.columns` that are the grid, not data.
GRID_COLUMNS = ("T", "nH", "z")


def units_of(name: str) -> str:
    """CGS units of dataset ``name`` (``1`` for dimensionless)."""
    if name.endswith("_over_nH2") or name.startswith(("cool_", "heat_")) or name == "f_T":
        return "erg cm^3 s^-1"
    if name == "mu":
        return "m_H"
    if name == "ne_over_nH" or name.startswith("x_"):
        return "1"
    raise ValueError(f"unknown table dataset {name!r}: expected one of {REQUIRED_DATA} or cool_*/heat_*")


def describe_dataset(name: str) -> str:
    """One-line meaning of dataset ``name`` (stored as its ``description`` attribute)."""
    fixed = {
        "net_over_nH2": "(cooling - heating)/n_H^2; > 0: net cooling",
        "cooling_over_nH2": "total cooling (radiative + Compton)/n_H^2",
        "heating_over_nH2": "total heating (photo + Compton)/n_H^2",
        "ne_over_nH": "electron abundance n_e/n_H",
        "mu": "mean molecular weight",
        "f_T": "radiative cooling/(n_e n_i), n_i = n_HII + n_HeII + n_HeIII",
        "x_HI": "n_HI/n_H", "x_HII": "n_HII/n_H",
        "x_HeI": "n_HeI/n_He", "x_HeII": "n_HeII/n_He", "x_HeIII": "n_HeIII/n_He",
    }
    if name in fixed:
        return fixed[name]
    if name.startswith("cool_"):
        return f"cooling by {name[5:]}/n_H^2"
    if name.startswith("heat_"):
        return f"heating by {name[5:]}/n_H^2"
    raise ValueError(f"unknown table dataset {name!r}")


def checksum(axes: dict[str, np.ndarray], data: dict[str, np.ndarray]) -> str:
    """``sha256:<hex>`` over the axes (in :data:`AXES` order) and the data (sorted names)."""
    h = hashlib.sha256()
    for name, array in [(a, axes[a]) for a in AXES] + sorted(data.items()):
        a = np.ascontiguousarray(array, dtype="<f8")
        h.update(name.encode() + b"\0")
        h.update(np.asarray(a.shape, dtype="<i8").tobytes())
        h.update(a.tobytes())
    return "sha256:" + h.hexdigest()
