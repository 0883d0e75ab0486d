"""coolkit: heating, cooling and ionization of primordial (H, He) gas."""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("coolkit")
except PackageNotFoundError:  # running from a source tree without install
    __version__ = "0.0.0+unknown"
