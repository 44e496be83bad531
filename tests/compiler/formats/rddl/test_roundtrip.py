"""Round trip: a classic benchmark exported to RDDL and simulated by pyRDDLGym with a fixed
action sequence has the transition and observation statistics of our own sampler of the
Model (chi-square, fixed seeds), in the dense and in the sparse joint encoding, and the b0
step draws the start belief; the two encodings of one model agree with each other too."""

from __future__ import annotations

import warnings
from collections import Counter

import numpy as np
import pytest
from scipy import stats

from compiler.formats.rddl import writer as rddl
from runtime.gym import PomdpEnv
from tests.compiler.formats.export_cases import load, tiger, valve2
from tests.conftest import BENCHMARK_MODELS

pyRDDLGym = pytest.importorskip("pyRDDLGym", reason="pyRDDLGym is not installed")

#: listen twice, open a door, listen, open the other one: every tiger action from both states
ACTIONS = [0, 0, 1, 0, 2, 0]
EPISODES = 250
P_MIN = 1e-3


def classic_tiger():
    path = BENCHMARK_MODELS / "tiger.95.POMDP"
    return load(path) if path.exists() else tiger()


def classic_shuttle():
    """Stochastic moves with up to three outcomes and five observations, a point b0."""
    path = BENCHMARK_MODELS / "shuttle.95.POMDP"
    return load(path) if path.exists() else valve2()


def rddl_counts(model, tmp_path, encoding="auto", first_seed=0):
    """(s, a, s', o) counts and start states from pyRDDLGym runs of the exported model."""
    export = rddl.write(model, tmp_path / f"{model.name}_domain.rddl", encoding=encoding)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = pyRDDLGym.make(
            str(tmp_path / f"{model.name}_domain.rddl"),
            str(tmp_path / f"{model.name}_instance.rddl"),
        )
    counts, starts = Counter(), Counter()
    for episode in range(EPISODES):
        env.reset(seed=first_seed + episode)
        if export.started:
            env.step(export.action_dict(0))  # the reward-free b0 step
        state = export.state_index(env.state)
        starts[state] += 1
        for a in ACTIONS:
            observation, *_ = env.step(export.action_dict(a))
            after = export.state_index(env.state)
            counts[state, a, after, export.observation_index(observation)] += 1
            state = after
    return counts, starts


def own_counts(model):
    env = PomdpEnv(model)
    counts, starts = Counter(), Counter()
    for episode in range(EPISODES):
        _, info = env.reset(seed=10_000 + episode)
        starts[info["state"]] += 1
        for a in ACTIONS:
            before = info["state"]
            observation, _, _, _, info = env.step(a)
            counts[before, a, info["state"], int(observation)] += 1
    return counts, starts


def table(counts, keys):
    return np.array([counts.get(k, 0) for k in keys], dtype=float)


@pytest.mark.parametrize(
    "make_model, encoding",
    [(classic_tiger, "dense"), (classic_tiger, "sparse"), (valve2, "auto")],
    ids=["tiger.95", "tiger.95-sparse", "valve2"],
)
def test_pyrddlgym_and_our_sampler_agree(make_model, encoding, tmp_path):
    model = make_model()
    theirs, their_starts = rddl_counts(model, tmp_path, encoding)
    assert_same_statistics(model, theirs, their_starts, *own_counts(model))


def test_dense_and_sparse_encodings_agree_in_pyrddlgym(tmp_path):
    model = classic_shuttle()
    dense = rddl_counts(model, tmp_path, "dense")
    sparse = rddl_counts(model, tmp_path, "sparse", first_seed=50_000)
    assert_same_statistics(model, *dense, *sparse)


def assert_same_statistics(model, theirs, their_starts, ours, our_starts):
    """Both samples fit the model's P(s', o | s, a) and b0, and each other."""
    n_o = model.num_observations
    for s, a in sorted({(s, a) for s, a, _, _ in theirs} | {(s, a) for s, a, _, _ in ours}):
        joint = (model.T[a][s].toarray().T * model.O[a].toarray()).ravel()  # P(s', o | s, a)
        cells = [(s, a, t, o) for t in range(model.num_states) for o in range(n_o)]
        support = joint > 0
        for counts in (theirs, ours):
            observed = table(counts, cells)
            assert observed[~support].sum() == 0, "a transition the model forbids"
            if support.sum() > 1 and observed.sum():  # goodness of fit to the model
                expected = joint[support] * observed.sum()
                assert stats.chisquare(observed[support], expected).pvalue > P_MIN
        both = np.stack([table(theirs, cells)[support], table(ours, cells)[support]])
        both = both[:, both.sum(axis=0) > 0]
        if both.shape[1] > 1 and both.sum(axis=1).all():  # the two samplers, homogeneity
            assert stats.chi2_contingency(both).pvalue > P_MIN
    start_states = np.flatnonzero(model.b0)
    if len(start_states) > 1:
        observed = table(their_starts, start_states)
        assert stats.chisquare(observed, model.b0[start_states] * EPISODES).pvalue > P_MIN
        assert (
            stats.chi2_contingency(np.stack([observed, table(our_starts, start_states)])).pvalue
            > P_MIN
        )
