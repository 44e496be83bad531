"""numba compilation of the solver kernels, loaded before a solver's clock starts.

Every kernel is a plain Python function compiled with ``numba.njit(cache=True)``: the machine
code is cached on disk, so only the first run after an install compiles (about 8 s for all
of them); later runs load it in about a second. Loading happens at the first call, so
:func:`compile_kernel` makes one call with tiny arguments of the kernel's real types, where
the caller chooses to (:class:`solver.search.engine.BoundSearch` does it before its clock starts).

Examples
--------
>>> from solver.kernels.upper import compiled_upper_backup  # compile_kernel(_upper_backup, ...)
>>> kernel = compiled_upper_backup()
>>> kernel is None or callable(kernel)
True
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

#: Models with at least this many states use the compiled kernels: below it, loading numba
#: (about a second) takes longer than the whole solve.
COMPILED_FROM = 20


def compile_kernel(function: Callable[..., Any], *warm_up: Any) -> Callable[..., Any] | None:
    """``function`` compiled by numba and loaded by one call on ``warm_up``; None without numba.

    Parameters
    ----------
    function : callable
        A module-level function (numba caches by source file) it can compile in nopython mode.
    *warm_up
        Arguments of the types the kernel will be called with.

    Returns
    -------
    callable or None
    """
    try:
        import numba
    except ImportError:
        return None
    kernel = numba.njit(cache=True, nogil=True)(function)
    kernel(*warm_up)
    return kernel
