"""Point-based POMDP solvers over :class:`compiler.ir.model.Model`, returning a ``Policy``.

Solvers read only the IR (``compiler.ir``) and the shared floor (``compiler.errors``,
``compiler.atomic``); importing :mod:`solver` never loads the compiler's scenario, upper or lower
tier, the ontology or the CLI (``tests/test_architecture.py`` checks it). The public face:

- :func:`solve` and :data:`METHODS` (:mod:`solver.solve`), each method a
  :class:`~solver.solve.Solver`;
- :func:`simulate` (:mod:`solver.simulation`), Monte Carlo evaluation of a policy;
- :func:`load_policy` and :func:`save_policy` (:mod:`solver.policy.files`), ``.npz`` and
  SARSOP ``.policy`` files;
- :class:`Policy`, :class:`AlphaVectorPolicy` and :class:`BoundsHistory`
  (:mod:`solver.policy.alpha`).

The attribute ``solver.solve`` is the function; the module is ``sys.modules["solver.solve"]``
(``from solver.solve import METHODS`` works as usual).

Examples
--------
>>> from compiler.ir.examples import tiger
>>> policy = solve(tiger(), "hsvi", timeout=5.0)
>>> round(simulate(tiger(), policy, episodes=200, seed=0).mean) >= 15
True
"""

from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory, Policy
from solver.policy.files import load_policy, save_policy
from solver.simulation import simulate
from solver.solve import METHODS, Solver, solve

__all__ = [
    "METHODS",
    "AlphaVectorPolicy",
    "BoundsHistory",
    "Policy",
    "Solver",
    "load_policy",
    "save_policy",
    "simulate",
    "solve",
]
