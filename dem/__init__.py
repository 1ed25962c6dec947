"""bondwave DEM engine: bonded discs after Trent (1989). SI units throughout."""
__version__ = "0.1.0"
