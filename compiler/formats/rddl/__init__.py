"""RDDL (pyRDDLGym 2.x dialect): a domain and an instance file for a POMDP (write only)."""

from compiler.formats.rddl.writer import write

__all__ = ["write"]
