"""Assertions for users' own tests of compiled models ("validate compiled matrices in tests").

``assert_entry``, ``assert_stochastic``, ``assert_valid`` and ``entry_value`` name states,
actions and observations by name and fail with the ops that wrote the entry
(:mod:`compiler.testing.assertions`); the ``pomdpc_compile`` fixture compiles a scenario once
per test session (:mod:`compiler.testing.plugin`). docs/example_test.py is a copyable example.

pytest loads the plugin in every session of an environment where pomdpc is installed, which
imports this package first; so the assertions (and the compiler behind them) are re-exported
lazily (PEP 562 module ``__getattr__``) and load only when a test uses them.

Examples
--------
>>> from compiler.testing import assert_entry
>>> assert_entry.__module__
'compiler.testing.assertions'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # what the lazy names are, for type checkers and editors
    from compiler.testing.assertions import (
        assert_entry,
        assert_stochastic,
        assert_valid,
        entry_value,
    )

__all__ = ["assert_entry", "assert_stochastic", "assert_valid", "entry_value"]


def __getattr__(name: str) -> object:
    """The assertions, imported on first use (PEP 562)."""
    if name not in __all__:
        raise AttributeError(f"module 'compiler.testing' has no attribute {name!r}")
    from compiler.testing import assertions

    value = getattr(assertions, name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    """The module's names, the lazy ones included (PEP 562)."""
    return sorted({*globals(), *__all__})
