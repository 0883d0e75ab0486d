"""Sphinx configuration for the coolkit documentation.

Build (from the repository root, with coolkit and the ``docs`` extra installed):

    python -m sphinx -W --keep-going -b html docs docs/_build/html

At ``builder-inited`` the local extension ``_ext/coolkit_docs.py``

* runs ``figures/make_figures.py`` (every figure is drawn by coolkit code),
* runs every tutorial script in ``tutorials/`` and captures its output,
* writes the per-process rate-set comparison tables from the rate-set files,

all into ``_generated/`` (not committed). A failing figure script or
tutorial fails the build.
"""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

import coolkit  # noqa: E402  (must be installed: pip install ".[docs]")

project = "coolkit"
author = "the coolkit developers"
copyright = "coolkit developers"
release = coolkit.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphinx_click",
    "coolkit_docs",
]

exclude_patterns = ["_build", "tutorials/README*", "Thumbs.db", ".DS_Store"]
templates_path: list[str] = []
root_doc = "index"
# Keep "--option" as typed: smart quotes would turn the CLI's "--" into en dashes
# (sphinx-click renders the click help text through docutils).
smartquotes = False
language = "en"

# --- autodoc / napoleon (numpy-style docstrings) ---------------------------
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented"
autodoc_default_options = {"members": True, "show-inheritance": True}
autoclass_content = "class"
# Words in napoleon's ":type:" fields (e.g. "array of shape (n,)") are cross-referenced
# by the Python domain; when two documented classes both have a ``shape`` attribute
# (coolkit.tables.CoolingTable and Recipe), Sphinx warns "more than one target found
# for cross-reference 'shape'". That is a docs-tooling artefact, not a docstring error.
suppress_warnings = ["ref.python"]

# --- math ------------------------------------------------------------------
# MathJax is loaded from its CDN by the browser only; the build itself is offline.

# --- HTML ------------------------------------------------------------------
html_theme = "alabaster"
html_title = f"coolkit {release}"
html_static_path: list[str] = []
html_theme_options = {
    "description": "Cooling and thermochemistry of primordial (H, He) gas",
    "fixed_sidebar": True,
    "page_width": "1100px",
    "sidebar_width": "230px",
}
numfig = True

# --- numbers quoted in the text, computed by coolkit at build time -----------
from coolkit import constants as _const  # noqa: E402
from coolkit.rates import compton as _compton  # noqa: E402
from coolkit.rates import photoionization as _photo  # noqa: E402

rst_epilog = f"""
.. |compton_coeff| replace:: {_compton.COMPTON_COEFFICIENT:.5e}
.. |compton_T0_4| replace:: {_compton.COMPTON_COEFFICIENT * _const.T_CMB0**4:.4e}
.. |compton_27_4| replace:: {_compton.COMPTON_COEFFICIENT * 2.7**4:.4e}
.. |T_CMB0| replace:: {_const.T_CMB0}
.. |nu_HI| replace:: {_photo.NU_HI:.6e}
.. |nu_HeI| replace:: {_photo.NU_HeI:.6e}
.. |nu_HeII| replace:: {_photo.NU_HeII:.6e}
.. |coolkit_version| replace:: {release}
"""
