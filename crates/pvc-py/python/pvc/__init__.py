"""pvc: minimum-time path following for industrial robots."""
from pvc._pvc import __version__

__all__ = ["__version__"]
