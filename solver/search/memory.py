"""Where a search's bytes go: the numpy buffers of each of its parts (issue 16, item 5).

:func:`memory_report` walks the attributes of the parts of a
:class:`~solver.search.engine.BoundSearch` (belief tree, alpha set, belief-value pairs, face
grid, the solver's model view, the initial bounds) and adds up the bytes of the numpy arrays
and scipy sparse matrices it finds, counting each buffer once, by its allocated capacity (a
:class:`~solver.growing.GrowingArray` holds up to a quarter more than it uses); arrays the
compiled kernels returned (owned by numba, not by numpy) are counted too. The belief tree's
cache of successor matrices is its own part, so is its cache of the most recently used
nodes' successors, and the tree's dict of belief keys (Python
objects) is estimated with ``sys.getsizeof``; other Python objects are not counted. The
process's peak resident size, which includes the interpreter with numpy, scipy and (once
loaded) numba, is reported beside them.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> from solver.search.sarsop import SARSOP
>>> report = memory_report(SARSOP(tiger()))
>>> sorted(report)[:3], report["alpha set"] > 0
(['alpha set', 'belief keys', 'belief tree'], True)
"""

from __future__ import annotations

import resource
import sys

import numpy as np
import scipy.sparse as sp

from solver.growing import GrowingArray, GrowingMatrix

#: Containers followed while walking (deeper structures are counted at their own attribute).
_CONTAINERS = (list, tuple, dict)


def _buffer_bytes(value: object, seen: set[int], depth: int = 0) -> int:
    """Bytes of the numpy buffers reachable from ``value`` not yet in ``seen``."""
    if isinstance(value, GrowingArray | GrowingMatrix):
        value = value._data  # the whole allocation, not the filled prefix
    if isinstance(value, np.ndarray):
        base = value
        while isinstance(base.base, np.ndarray):  # a view: count the array owning the bytes
            base = base.base
        if id(base) in seen:
            return 0
        seen.add(id(base))
        return int(base.nbytes)
    if sp.issparse(value):
        parts = [getattr(value, name, None) for name in ("data", "indices", "indptr", "row", "col")]
        return sum(_buffer_bytes(part, seen, depth) for part in parts if part is not None)
    if depth > 3:
        return 0
    if isinstance(value, dict):
        return sum(_buffer_bytes(item, seen, depth + 1) for item in value.values())
    if isinstance(value, _CONTAINERS):
        return sum(_buffer_bytes(item, seen, depth + 1) for item in value)
    if type(value).__module__.startswith("solver."):
        names = list(getattr(value, "__dict__", {})) + list(getattr(type(value), "__slots__", ()))
        return sum(_buffer_bytes(getattr(value, name, None), seen, depth + 1) for name in names)
    return 0


def _key_bytes(keys: dict[bytes, int]) -> int:
    """``sys.getsizeof`` of a dict of byte-string keys, its keys and its int values."""
    return sys.getsizeof(keys) + sum(sys.getsizeof(key) + 28 for key in keys)


def peak_resident_bytes() -> int:
    """The process's peak resident set size in bytes (``ru_maxrss``)."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak if sys.platform == "darwin" else peak * 1024)


def memory_report(search: object) -> dict[str, int]:
    """Bytes held by each part of a search, plus the process's peak resident size.

    Parameters
    ----------
    search : BoundSearch
        Any object with the attributes ``tree``, ``gamma``, ``upper``, ``grid``, ``sm`` and
        ``fib`` (:class:`~solver.search.engine.BoundSearch` and its subclasses).

    Returns
    -------
    dict
        ``{"belief tree", "successor cache", "recent successors", "belief keys", "alpha set",
        "belief-value pairs", "face grid", "model", "initial bounds", "counted",
        "peak resident"}`` in bytes; ``counted`` is the sum of the parts.
    """
    seen: set[int] = set()
    tree = getattr(search, "tree", None)
    parts = {
        "alpha set": getattr(search, "gamma", None),
        "belief-value pairs": getattr(search, "upper", None),
        "face grid": getattr(search, "grid", None),
        "initial bounds": getattr(search, "fib", None),
        "model": getattr(search, "sm", None),
        "successor cache": getattr(tree, "_successors", None),
        "recent successors": getattr(tree, "_recent", None),
        "belief tree": tree,  # after the model and the cache: it refers to both
    }
    report = {name: _buffer_bytes(part, seen) for name, part in parts.items()}
    report["belief keys"] = _key_bytes(getattr(tree, "_keys", {}))
    report["counted"] = sum(report.values())
    report["peak resident"] = peak_resident_bytes()
    return report
