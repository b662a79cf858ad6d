"""The installed package version."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("airbag_tables")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "0+unknown"
