"""Register ``pomdpc/Model-v0`` with Gymnasium the moment Gymnasium's registry is imported.

Gymnasium 0.26-0.29 ran every ``gymnasium.envs`` entry point on ``import gymnasium``;
Gymnasium 1.0 removed that plugin loader, so an id that no imported module registered is
unknown to ``gymnasium.make``. pomdpc therefore installs ``pomdpc_gym_hook.pth`` next to
this module in site-packages. Python's :mod:`site` runs its one line at interpreter start;
the line imports this module (guarded: nothing happens if it cannot be imported) and calls
:func:`install`, which puts a one-shot finder at the front of :data:`sys.meta_path`. When
``gymnasium.envs.registration`` is later imported, the finder lets the normal finders locate
it, wraps the loader so that :func:`register` runs right after the module has executed, and
removes itself. :func:`register` only records the entry point *string*
``"compiler.gym:PomdpEnv"``, so numpy, scipy and the compiler are imported by
``gymnasium.make`` and never at start-up.

This module runs in every interpreter of the environment: it imports nothing at module
level but :mod:`sys` and costs one string comparison per import until Gymnasium's registry
is imported. Setting the environment variable ``POMDPC_NO_GYM_HOOK`` to a non-empty value
turns the hook off. pyproject.toml also names :func:`register` as the ``gymnasium.envs``
entry point, which Gymnasium 0.26-0.29 call themselves (registration is idempotent).

PYTEST_DONT_REWRITE: pytest rewrites the modules of distributions with a pytest plugin
(pomdpc has one) and warns about each one imported before it starts, as this one always is.
"""

import sys

# Annotations are strings and typing is imported only by type checkers (the idiom they
# understand), so that importing this module at interpreter start costs nothing.
TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable
    from types import ModuleType
    from typing import Any

ENV_ID = "pomdpc/Model-v0"
ENTRY_POINT = "compiler.gym:PomdpEnv"
REGISTRY_MODULE = "gymnasium.envs.registration"
DISABLE_VARIABLE = "POMDPC_NO_GYM_HOOK"


def register(registration: "Any" = None) -> None:
    """Register ``pomdpc/Model-v0`` in Gymnasium's registry unless it is there already.

    Parameters
    ----------
    registration : module, optional
        Gymnasium's ``gymnasium.envs.registration`` module (anything with ``registry`` and
        ``register``); imported when omitted, as the ``gymnasium.envs`` entry point is called.

    Returns
    -------
    None

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> registry = {}
    >>> fake = SimpleNamespace(registry=registry,
    ...                        register=lambda id, entry_point: registry.update({id: entry_point}))
    >>> register(fake); register(fake); registry
    {'pomdpc/Model-v0': 'compiler.gym:PomdpEnv'}
    """
    if registration is None:
        import importlib

        # Called by Gymnasium 0.26-0.29 while gymnasium/__init__ is still running: the
        # registry module is complete then, the package's attributes are not.
        registration = importlib.import_module(REGISTRY_MODULE)
    if ENV_ID not in registration.registry:
        registration.register(id=ENV_ID, entry_point=ENTRY_POINT)


def run_after_import(name: str, callback: "Callable[[ModuleType], object]") -> None:
    """Call ``callback(module)`` once module ``name`` has been imported and executed.

    If ``name`` is imported already, the callback runs now. Otherwise a one-shot finder goes
    to the front of :data:`sys.meta_path`, unless the same request is pending already (site
    runs the lines of a venv's ``.pth`` files twice, CPython 3.11-3.13). An exception in the
    callback becomes a :class:`RuntimeWarning`, so it can never break the import that
    triggered it.

    Parameters
    ----------
    name : str
        Full dotted name of the module to wait for.
    callback : callable
        Called with the executed module.

    Returns
    -------
    None

    Examples
    --------
    >>> run_after_import("sys", lambda module: print(module.__name__))
    sys
    """
    module = sys.modules.get(name)
    if module is not None:
        callback(module)
    elif not any(
        isinstance(finder, _RunAfterImport) and (finder.name, finder.callback) == (name, callback)
        for finder in sys.meta_path
    ):
        sys.meta_path.insert(0, _RunAfterImport(name, callback))


def install() -> None:
    """Arrange for :func:`register` to run when Gymnasium's registry is imported.

    What ``pomdpc_gym_hook.pth`` calls at interpreter start. Does nothing when the
    environment variable ``POMDPC_NO_GYM_HOOK`` is set to a non-empty value.

    Returns
    -------
    None

    Examples
    --------
    >>> import gymnasium
    >>> install(); ENV_ID in gymnasium.registry
    True
    """
    import os  # already imported by site at start-up; kept local so importing us costs nothing

    if not os.environ.get(DISABLE_VARIABLE):
        run_after_import(REGISTRY_MODULE, register)


class _RunAfterImport:
    """Meta path finder that hands out the real spec of one module with a wrapped loader."""

    def __init__(self, name: str, callback: "Callable[[ModuleType], object]") -> None:
        self.name = name
        self.callback = callback

    def find_spec(self, fullname: str, path: "Any" = None, target: "Any" = None) -> "Any":
        if fullname != self.name:
            return None
        # One shot, and out of the way while the other finders are asked. Removing
        # ourselves shifts the list the import system is iterating, but since we ask every
        # remaining finder here, none is skipped.
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        for finder in list(sys.meta_path):
            find_spec = getattr(finder, "find_spec", None)
            spec = find_spec(fullname, path, target) if find_spec is not None else None
            if spec is not None:
                break
        else:
            return None
        if spec.loader is not None and hasattr(spec.loader, "exec_module"):
            spec.loader = _CallbackLoader(spec.loader, self.callback)
        return spec


class _CallbackLoader:
    """Delegates to the real loader and runs the callback after ``exec_module``."""

    def __init__(self, loader: "Any", callback: "Callable[[ModuleType], object]") -> None:
        self.loader = loader
        self.callback = callback

    def __getattr__(self, attribute: str) -> "Any":
        return getattr(self.loader, attribute)

    def exec_module(self, module: "ModuleType") -> None:
        # Put the real loader back before running the module, so that nothing (reload,
        # get_source, importlib.resources) ever sees this wrapper.
        module.__loader__ = self.loader
        if getattr(module, "__spec__", None) is not None:
            module.__spec__.loader = self.loader
        self.loader.exec_module(module)
        try:
            self.callback(module)
        except Exception as error:
            import warnings

            warnings.warn(
                f"pomdpc_gym_hook: {self.callback.__name__}() after importing {module.__name__}"
                f" failed ({type(error).__name__}: {error})",
                RuntimeWarning,
                stacklevel=2,
            )
