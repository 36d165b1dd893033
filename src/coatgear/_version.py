"""The version written into every table's metadata (kept apart so the package's front door can change freely)."""

__version__ = "0.1.0"
