"""Any :class:`~compiler.ir.model.Model` as a Gymnasium environment (``pomdpc/Model-v0``).

The environment samples the hidden state from ``b0`` on ``reset`` and, on ``step(a)``, the
next state from ``T[a][s]``, the observation from ``O[a][s']`` and pays ``R(s, a)``:

* ``action_space = Discrete(|A|)``, action ``a`` is model action ``a``;
* ``observation_space = Discrete(|O| + 1)``: observation ``o`` is model observation ``o``;
  the extra last index ``|O|`` is what ``reset`` returns, since a POMDP emits no observation
  before the first action;
* ``info`` carries the true state (``"state"``, its index, and ``"state_name"``); the
  policy must not look at it, the tests and the runtime's monitors may;
* ``terminated`` is True on entering a state that is absorbing under every action with zero
  reward (what SARSOP treats as terminal); ``truncated`` only through a time limit.

Registration follows Gymnasium 1.x's convention: importing this module registers the id, so
``gymnasium.make("runtime.gym:pomdpc/Model-v0", model=PATH)`` (Gymnasium imports the module
before the colon) works in a fresh interpreter, and so does ``import runtime.gym`` followed by
``gymnasium.register_envs(runtime.gym)`` (a no-op that keeps linters from dropping the import)
and ``gymnasium.make("pomdpc/Model-v0", ...)``. Nothing of pomdpc runs when only Gymnasium is
imported. The registered entry point is :func:`make_env`, which wraps the env in
``TimeLimit`` at the horizon :func:`solver.simulation.simulate` uses for the model's discount;
the horizon depends on the model, known only at ``make`` time, so the registered spec itself
carries no ``max_episode_steps`` while the made env's ``env.spec`` does.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["left", "right"]); A = FactoredSpace.flat(["listen"], "action")
>>> Z = FactoredSpace.flat(["hear-left", "hear-right"], "observation")
>>> m = Model(S, A, Z, [np.eye(2)], [[[0.85, 0.15], [0.15, 0.85]]], [[-1.0], [-1.0]],
...           [0.5, 0.5], 0.95, name="tiger-listen")
>>> env = PomdpEnv(m)
>>> obs, info = env.reset(seed=0)
>>> int(obs), sorted(info)
(2, ['state', 'state_name'])
>>> obs, reward, terminated, truncated, info = env.step(0)
>>> reward, terminated, truncated
(-1.0, False, False)
"""

from __future__ import annotations

import os
from typing import Any, SupportsFloat

import gymnasium
import numpy as np
import scipy.sparse as sp
from gymnasium import spaces
from gymnasium.wrappers import TimeLimit

from compiler.io import load_model
from compiler.ir.model import Model
from solver.simulation import default_horizon

__all__ = ["ENTRY_POINT", "ENV_ID", "PomdpEnv", "make_env"]

ENV_ID = "pomdpc/Model-v0"


def _absorbing_zero_reward(model: Model) -> np.ndarray:
    """States that every action keeps with probability 1 and that pay nothing."""
    keep = np.ones(model.num_states, dtype=bool)
    for t in model.T:
        keep &= np.isclose(t.diagonal(), 1.0)
    return keep & np.all(model.R == 0.0, axis=1)


class PomdpEnv(gymnasium.Env[np.int64, np.int64]):
    """A Gymnasium environment that simulates a POMDP :class:`Model`.

    Episodes end only on entering an absorbing zero-reward state; :func:`make_env` (what
    ``gymnasium.make`` calls) adds the time limit.

    Parameters
    ----------
    model : Model or path-like
        The model, or a file any reader of :func:`compiler.io.load_model` accepts
        (``.npz``, ``.pomdp``, ``.pomdpx``, scenario ``.yaml``).
    render_mode : {None, "ansi"}
        ``"ansi"`` makes :meth:`render` return a line naming the state and last step.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(self, model: Model | str | os.PathLike[str], render_mode: str | None = None):
        if not isinstance(model, Model):
            model = load_model(model)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        self.model = model
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(model.num_actions)
        self.observation_space = spaces.Discrete(model.num_observations + 1)
        self.no_observation = model.num_observations
        self._terminal = _absorbing_zero_reward(model)
        self._b0_cdf = np.cumsum(model.b0)
        self._state = -1
        self._last = ""

    # -- sampling from sparse rows --------------------------------------------------
    def _draw(self, cdf: np.ndarray) -> int:
        u = self.np_random.random() * cdf[-1]
        return int(min(np.searchsorted(cdf, u, side="right"), len(cdf) - 1))

    def _draw_row(self, matrix: sp.csr_matrix, row: int) -> int:
        start, end = matrix.indptr[row], matrix.indptr[row + 1]
        if start == end:
            raise RuntimeError(f"row {row} of a matrix of {self.model.name!r} is empty")
        return int(matrix.indices[start + self._draw(np.cumsum(matrix.data[start:end]))])

    def _info(self) -> dict[str, Any]:
        return {"state": self._state, "state_name": self.model.states.name(self._state)}

    # -- the Env API -----------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        """Draw the hidden state from ``b0``; the observation is the "none yet" index."""
        super().reset(seed=seed)
        self._state = self._draw(self._b0_cdf)
        self._last = "reset"
        return np.int64(self.no_observation), self._info()

    def step(self, action: Any) -> tuple[np.int64, SupportsFloat, bool, bool, dict[str, Any]]:
        """Apply model action ``action``: sample ``s'`` and ``o``, pay ``R(s, a)``."""
        if self._state < 0:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        a = int(action)
        if not self.action_space.contains(np.int64(a)):
            raise ValueError(f"action {action!r} is outside {self.action_space}")
        reward = float(self.model.R[self._state, a])
        self._state = self._draw_row(self.model.T[a], self._state)
        observation = self._draw_row(self.model.O[a], self._state)
        self._last = f"{self.model.actions.name(a)} -> {self.model.observations.name(observation)}"
        terminated = bool(self._terminal[self._state])
        return np.int64(observation), reward, terminated, False, self._info()

    def render(self) -> str | None:
        """With ``render_mode="ansi"``: the state and the last step as one line."""
        if self.render_mode != "ansi":
            return None
        state = self.model.states.name(self._state) if self._state >= 0 else "-"
        return f"{self.model.name}: state {state} ({self._last})\n"


def make_env(
    model: Model | str | os.PathLike[str],
    render_mode: str | None = None,
    horizon: int | None = None,
) -> gymnasium.Env:
    """A :class:`PomdpEnv` truncated at the model's horizon: the entry point of ``ENV_ID``.

    ``gymnasium.make`` keeps its own ``max_episode_steps`` argument and applies it as an
    outer ``TimeLimit``: it shortens episodes below the model's horizon, but cannot lengthen
    them past this inner limit; ``horizon`` (a keyword of ``make`` that reaches this function)
    sets that limit.

    Parameters
    ----------
    model : Model or path-like
        The model, or a file :func:`compiler.io.load_model` reads.
    render_mode : {None, "ansi"}
        Passed to :class:`PomdpEnv`.
    horizon : int, optional
        Steps after which an episode is truncated. ``None`` (the default) takes the horizon
        :func:`solver.simulation.simulate` uses, :func:`solver.simulation.default_horizon`
        (an undiscounted model has none, so it runs untruncated); ``-1`` means no time limit,
        as ``max_episode_steps=-1`` does for ``gymnasium.make``.

    Returns
    -------
    gymnasium.Env
        ``TimeLimit(PomdpEnv(model))``, or the bare ``PomdpEnv`` without a limit.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> env = gymnasium.make(ENV_ID, model=tiger())
    >>> env.spec.max_episode_steps, env.spec.entry_point
    (283, 'runtime.gym:make_env')
    >>> gymnasium.make(ENV_ID, model=tiger(), max_episode_steps=5).spec.max_episode_steps
    5
    >>> gymnasium.make(ENV_ID, model=tiger(), horizon=1000).spec.max_episode_steps
    1000
    """
    env = PomdpEnv(model, render_mode=render_mode)
    if horizon is None and env.model.discount < 1.0:
        horizon = default_horizon(env.model)
    if horizon is None or horizon == -1:
        return env
    return TimeLimit(env, int(horizon))


#: ``"module:function"`` as Gymnasium's registry expects: a string keeps ``env.spec``
#: serialisable (``EnvSpec.to_json`` refuses callables); derived so a rename cannot stale it.
ENTRY_POINT = f"{__name__}:{make_env.__name__}"

# Importing the module registers the id: Gymnasium 1.x's convention (no plugin entry points).
gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)
