"""Exchange formats: one module or subpackage per format, its reader and writer side by side.

Formats import only the IR (:mod:`compiler.ir`), :mod:`compiler.errors` and
:mod:`compiler.atomic`; :mod:`compiler.io` maps file extensions to them.
"""

from __future__ import annotations

from types import ModuleType


def __getattr__(name: str) -> ModuleType:
    """Each format's module on first use (PEP 562), so reading a ``.pomdp`` loads no XML.

    (``import compiler.formats.X as module``, not ``from compiler.formats import X``: the
    latter asks this package for ``X`` first, which would call this function again.)

    ``compiler.formats.pomdpx`` alone costs ~0.1 s (its writer pulls ``xml.sax.saxutils``,
    then ``urllib`` and ``ssl``), the DRN, PDDL, PRISM and RDDL writers ~0.07 s more: a
    tenth of a ``pomdpc solve`` of a small ``.pomdp``. :mod:`compiler.io` reaches every format
    through this package's attributes.

    Examples
    --------
    >>> import compiler.formats as formats
    >>> formats.cassandra.read.__name__
    'read'
    """
    if name == "cassandra":
        import compiler.formats.cassandra as module
    elif name == "pomdpx":
        import compiler.formats.pomdpx.file as module
    elif name == "rddl":
        import compiler.formats.rddl.writer as module
    elif name == "drn":
        import compiler.formats.drn as module
    elif name == "pddl":
        import compiler.formats.pddl as module
    elif name == "prism":
        import compiler.formats.prism as module
    else:
        raise AttributeError(f"module 'compiler.formats' has no attribute {name!r}")
    return module
