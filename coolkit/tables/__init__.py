"""Cooling tables: build from recipes, save/load HDF5 with provenance, interpolate, export.

Public API: :class:`CoolingTable`, :func:`build_table`, :func:`load_recipe`,
:func:`parse_recipe`, :func:`presets`, and the exporters in
:mod:`coolkit.tables.export`.
"""

from .builder import build_table
from .recipe import Recipe, default_table_path, load_recipe, parse_recipe, presets
from .table import CoolingTable

__all__ = ["CoolingTable", "Recipe", "build_table", "default_table_path", "load_recipe", "parse_recipe",
           "presets"]
