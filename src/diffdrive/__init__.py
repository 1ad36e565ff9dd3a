"""diffdrive: a toolkit for differential-drive mobile robots.

Models, controllers, obstacle avoidance, simulation and firmware.
``import diffdrive`` loads no plotting code; figures load matplotlib when first drawn.
It loads numba, to put the package's cache locator (:mod:`diffdrive._jit`) in place before
any compiled function is defined.
"""

from importlib.metadata import PackageNotFoundError, version

from ._jit import install_cache_locator

install_cache_locator()

try:
    __version__ = version("diffdrive")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = ["__version__"]
