"""One entry point for every point-based solver: :func:`solve`.

Examples
--------
>>> from compiler.ir.testing_models import tiger
>>> policy = solve(tiger(), "sarsop", timeout=10.0)
>>> round(policy.lower, 2), policy.upper - policy.lower <= 1e-3, policy.method
(19.37, True, 'sarsop')
"""

from __future__ import annotations

from typing import Any

from compiler.errors import PomdpcError, did_you_mean
from compiler.ir.model import Model
from solver.point_based.pbvi import PBVI
from solver.point_based.perseus import Perseus
from solver.policy.alpha import AlphaVectorPolicy
from solver.progress import ProgressCallback
from solver.search.hsvi import HSVI
from solver.search.sarsop import SARSOP

#: Method name -> solver class (each has ``run(timeout=..., target_gap=...)``).
METHODS: dict[str, type] = {"sarsop": SARSOP, "hsvi": HSVI, "pbvi": PBVI, "perseus": Perseus}


class SolverError(PomdpcError, ValueError):
    """A solver request that cannot be served (unknown method, model outside its scope)."""


def solve(
    model: Model,
    method: str = "sarsop",
    *,
    timeout: float = 60.0,
    target_gap: float = 1e-3,
    seed: int = 0,
    progress: ProgressCallback | None = None,
    **options: Any,
) -> AlphaVectorPolicy:
    """Solve ``model`` with a point-based method and return its alpha-vector policy.

    Parameters
    ----------
    model : Model
        The POMDP (rewards to maximise, discount below 1).
    method : {"sarsop", "hsvi", "pbvi", "perseus"}
    timeout : float
        Seconds of solving (after the initial bounds); the best policy so far is returned.
        Ctrl-C returns it too.
    target_gap : float
        Stop once ``upper - lower`` at the initial belief is at most this (absolute, as
        SARSOP's ``--precision``). PBVI and Perseus report a fixed upper bound (the
        fast-informed one, or the grid bound of :mod:`solver.bounds.face_grid` where beliefs stay
        on few small faces), so for them this rarely ends the run.
    seed : int
        Seed of the solver's random choices.
    progress : callable, optional
        Called with a :class:`~solver.progress.ProgressEvent` after each improvement step;
        :class:`~solver.progress.TerminalProgress` prints them on a terminal.
    **options
        Passed to the method's class (e.g. ``num_beliefs`` for Perseus).

    Returns
    -------
    AlphaVectorPolicy
        With ``lower``/``upper`` at the initial belief, ``history`` (a BoundsHistory) and
        ``info`` (backups, trials, alphas, pairs, beliefs, time shares, ...).

    Raises
    ------
    SolverError
        For an unknown method or a discount outside ``(0, 1)``.
    """
    key = method.lower()
    if key not in METHODS:
        raise SolverError(f"unknown solver method '{method}'", None, did_you_mean(key, METHODS))
    if not 0.0 < model.discount < 1.0:
        raise SolverError(
            f"discount {model.discount:g} is outside (0, 1): point-based bounds need discounting",
            None,
            "set a discount below 1 (e.g. 0.95) in the model",
        )
    solver = METHODS[key](model, seed=seed, progress=progress, **options)
    return solver.run(timeout=timeout, target_gap=target_gap)
