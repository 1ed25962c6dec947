"""bondwave DEM engine: bonded discs after Trent (1989). SI units throughout."""
# Before any kernel is decorated: numba's cache goes to a folder keyed by every dem/ source
# file, so an edit to an inlined helper can never leave a cached kernel running the old code.
from . import _cache

CACHE_DIR = _cache.configure()

__version__ = "0.1.0"
