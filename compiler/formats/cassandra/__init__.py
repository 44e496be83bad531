"""Cassandra ``.pomdp`` files: the whole grammar read, the canonical form written."""

from compiler.formats.cassandra.file import read, write

__all__ = ["read", "write"]
