"""Soft evidence: perceptive components' probability vectors as observation likelihoods.

Seed 002 (III) describes two kinds of percepts. Speech recognition delivers a distribution
over utterances (``p("Hello robot") = 0.2, p("Hold position") = 0.8``). Activity
recognition delivers *non-normalised* multi-label scores, because activities may co-occur
(``p(waving) = 0.7, p(standing) = 0.8``). Neither is a single observation symbol. Both are
treated as **virtual evidence** (Pearl): a likelihood vector ``λ(o)`` over the observation
values of the modality, with only its ratios mattering, so the scores need not sum to 1.
Labels a percept does not mention get ``floor`` (the detector saw no sign of them).

For a factored observation space the modalities' likelihoods multiply
(:func:`observation_likelihood`), and the belief update averages the observation model
over the evidence (:func:`soft_belief_update`):

``b'(s') ∝ (Σ_o O[a][s', o] λ(o)) · Σ_s T[a][s, s'] b(s)``

which equals the ordinary Bayes filter when ``λ`` is the indicator of one observation.

Examples
--------
>>> percept_likelihood({"waving": 0.7, "standing": 0.8}, ["sitting", "waving", "standing"])
array([0.01, 0.7 , 0.8 ])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace


def percept_likelihood(
    scores: Mapping[str, float], values: Sequence[str], *, floor: float = 0.01
) -> np.ndarray:
    """A likelihood vector over ``values`` from a percept's (multi-label) scores.

    Parameters
    ----------
    scores : mapping
        Label -> score in ``[0, 1]`` (need not sum to 1).
    values : sequence of str
        The observation values of the modality, in order.
    floor : float
        Likelihood of values the percept does not mention (> 0 keeps every state possible).

    Returns
    -------
    numpy.ndarray, shape (len(values),)

    Raises
    ------
    ValueError
        For an unknown label or a score outside ``[0, 1]``.

    Examples
    --------
    >>> percept_likelihood({"hello": 0.2, "hold": 0.8}, ["hello", "hold"]).tolist()
    [0.2, 0.8]
    """
    position = {v: i for i, v in enumerate(values)}
    out = np.full(len(values), float(floor))
    for label, score in scores.items():
        if label not in position:
            raise ValueError(f"percept label '{label}' is not one of {list(values)}")
        if not 0.0 <= float(score) <= 1.0:
            raise ValueError(f"percept score of '{label}' must lie in [0, 1], not {score}")
        out[position[label]] = max(float(score), floor)
    return out


def observation_likelihood(
    observations: FactoredSpace, percepts: Mapping[str, Mapping[str, float]], *, floor: float = 0.01
) -> np.ndarray:
    """Likelihood over the flat observation space from per-modality percepts.

    Parameters
    ----------
    observations : FactoredSpace
        The model's observation space.
    percepts : mapping
        Observation variable -> its percept scores (see :func:`percept_likelihood`).
        Variables without a percept are uninformative (likelihood 1).
    floor : float

    Returns
    -------
    numpy.ndarray, shape (|O|,)
        The outer product of the modalities' likelihoods, in flat order (last fastest).

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> Z = FactoredSpace([Variable("speech", ("hi", "bye")), Variable("act", ("wave", "sit"))])
    >>> observation_likelihood(Z, {"act": {"wave": 0.7}}).tolist()
    [0.7, 0.01, 0.7, 0.01]
    """
    known = {v.name for v in observations.variables}
    for name in percepts:
        if name not in known:
            raise ValueError(f"no observation variable '{name}' (have {sorted(known)})")
    out = np.ones(1)
    for variable in observations.variables:
        if variable.name in percepts:
            factor = percept_likelihood(percepts[variable.name], variable.values, floor=floor)
        else:
            factor = np.ones(variable.size)
        out = np.outer(out, factor).ravel()
    return out


def soft_belief_update(
    model: Model, belief: np.ndarray, action: int, likelihood: np.ndarray
) -> tuple[np.ndarray, float]:
    """Bayes filter with soft evidence (module docstring).

    Parameters
    ----------
    model : Model
    belief : numpy.ndarray, shape (|S|,)
    action : int
        Index of the action just executed.
    likelihood : numpy.ndarray, shape (|O|,)
        ``λ(o)``, e.g. from :func:`observation_likelihood`.

    Returns
    -------
    (numpy.ndarray, float)
        The posterior and the evidence ``Σ_s' (O λ)(s') p(s')``; when the evidence is 0 the
        prediction is returned unchanged with evidence 0.

    Examples
    --------
    >>> import numpy as np
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "action")
    >>> Z = FactoredSpace.flat(["hl", "hr"], "observation")
    >>> m = Model(S, A, Z, [np.eye(2)], [np.array([[.85, .15], [.15, .85]])],
    ...           np.zeros((2, 1)), np.array([.5, .5]), 0.95)
    >>> b, _ = soft_belief_update(m, m.b0, 0, np.array([1.0, 0.0]))   # a hard observation
    >>> [round(float(x), 2) for x in b]
    [0.85, 0.15]
    """
    predicted = model.T[action].T @ np.asarray(belief, dtype=np.float64)
    weight = model.O[action] @ np.asarray(likelihood, dtype=np.float64)
    joint = predicted * weight
    total = float(joint.sum())
    if total <= 0.0:
        return predicted, 0.0
    return joint / total, total
