"""The version of ctrt-sim (one home; the package and pyproject agree, tested)."""

__version__ = "0.1.0"
