"""POMDPX, APPL/SARSOP's factored XML: read and written, factored where the dynamics factor."""

from compiler.formats.pomdpx.file import read, write

__all__ = ["read", "write"]
