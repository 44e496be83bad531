"""The MOMDP lower bound: vectors per observed value, against the flat set and exact VI."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.ir.examples import tiger
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from solver.bounds.alpha_set import AlphaSet
from solver.bounds.initial import blind_lower_bound
from solver.bounds.momdp_alpha_set import MOMDP_FROM_STATES, MomdpAlphaSet, alpha_set_for
from solver.exact import exact_value_iteration
from solver.kernels.solver_model import SolverModel
from solver.policy.alpha import AlphaVectorPolicy
from solver.search.sarsop import SARSOP
from solver.simulation import initial_value, simulate


def random_momdp(
    num_x: int,
    num_y: int,
    num_actions: int,
    *,
    seed: int,
    hidden_first: bool = False,
    local: bool = False,
):
    """A random MOMDP: an observed variable ``x`` (revealed by the observation) and a hidden
    one ``y`` seen through noise; transitions of both depend on the whole state.

    With ``hidden_first`` the hidden variable is declared first, so a slice's states are
    strided, not contiguous, in the flat order. With ``local``, ``x`` moves only to ``x`` or
    ``x + 1`` (mod ``num_x``), as a robot moves between neighbouring cells.
    """
    rng = np.random.default_rng(seed)
    observed = Variable("x", tuple(f"x{i}" for i in range(num_x)), observed=True)
    hidden = Variable("y", tuple(f"y{i}" for i in range(num_y)))
    variables = [hidden, observed] if hidden_first else [observed, hidden]
    states = FactoredSpace(variables)
    n = num_x * num_y
    digits = states.decode(np.arange(n))
    x_of = digits[:, 1] if hidden_first else digits[:, 0]
    num_z = 2
    observations = FactoredSpace.flat(
        [f"x{x}z{z}" for x in range(num_x) for z in range(num_z)], "observation"
    )
    transitions, emissions = [], []
    for _ in range(num_actions):
        # sparse rows: each state reaches 3 successors
        t = np.zeros((n, n))
        for s in range(n):
            near = (x_of == x_of[s]) | (x_of == (x_of[s] + 1) % num_x)
            reachable = np.flatnonzero(near) if local else np.arange(n)
            t[s, rng.choice(reachable, size=3, replace=False)] = rng.dirichlet(np.ones(3))
        transitions.append(t)
        o = np.zeros((n, num_x * num_z))
        for s in range(n):
            noisy = rng.dirichlet(np.ones(num_z) * 0.7)
            o[s, x_of[s] * num_z : (x_of[s] + 1) * num_z] = noisy
        emissions.append(o)
    rewards = rng.uniform(-1.0, 1.0, size=(n, num_actions))
    b0 = np.zeros(n)
    start = np.flatnonzero(x_of == 0)
    b0[start] = rng.dirichlet(np.ones(start.size))
    return Model(
        states,
        FactoredSpace.flat([f"a{i}" for i in range(num_actions)], "action"),
        observations,
        transitions,
        emissions,
        rewards,
        b0=b0,
        discount=0.85,
        name=f"momdp{num_x}x{num_y}",
    )


@pytest.mark.parametrize("hidden_first", [False, True])
def test_a_slice_backup_is_the_flat_backup_on_the_slice(hidden_first: bool) -> None:
    model = random_momdp(3, 4, 2, seed=1, hidden_first=hidden_first)
    sm = SolverModel(model)
    blind = blind_lower_bound(sm)
    flat, split = AlphaSet.of_vectors(blind), alpha_set_for(model, sm, blind, momdp=True)
    assert isinstance(split, MomdpAlphaSet)
    rng = np.random.default_rng(0)
    for _ in range(3):  # grow both sets with the same arbitrary (valid) vectors
        alpha, action = rng.uniform(-5, 0, model.num_states), int(rng.integers(2))
        flat.add(alpha, action)
        for x in range(split.num_x):
            split.add(alpha[split.states_of[x]], action, split.states_of[x][:1])
    for x in range(split.num_x):
        states = split.states_of[x]
        split_zero = split._ids[0].view()[0]  # the slice-0 copy of blind vector 0
        # the same choice in both: blind vector 0 (its copy on the successor's slice)
        obs = np.arange(model.num_observations)
        successor_x = obs // 2
        chosen = np.array([split._ids[int(t)].view()[0] for t in successor_x])
        uniform = np.full(states.size, 1.0 / states.size)
        got = split.backup(sm, 1, np.full(obs.size, 1), obs, chosen, split_zero, states, uniform)
        zeros = np.zeros(obs.size, int)
        want = flat.backup(sm, 1, np.full(obs.size, 1), obs, zeros, 0, states, uniform)
        assert got == pytest.approx(want[states], abs=1e-12)


def test_an_unseen_observation_takes_the_successor_slice_vector_best_at_the_belief() -> None:
    model = random_momdp(3, 4, 2, seed=2)
    sm = SolverModel(model)
    split = alpha_set_for(model, sm, blind_lower_bound(sm), momdp=True)
    rng = np.random.default_rng(3)
    for x in range(split.num_x):  # a second, better vector on every slice
        states = split.states_of[x]
        split.add(rng.uniform(0.0, 1.0, states.size), 0, states[:1])
    states = split.states_of[0]
    support, vals = states[:2], np.array([0.25, 0.75])  # a belief on two of slice 0's states
    no_children = np.array([], dtype=np.int64)
    best = split.backup(sm, 1, no_children, no_children, no_children, 0, support, vals)
    # every observation (x z, z in 0..1) on its slice's blind vector, for comparison
    obs = np.arange(model.num_observations)
    blind_children = split._oldest[obs // 2]
    oldest = split.backup(sm, 1, np.full(obs.size, 1), obs, blind_children, 0, support, vals)
    # by hand: every successor s' is worth the vector of its slice best at the belief's
    # own hidden part, alpha_{x(s')}(y(s')); the observations of s' sum to one
    onward = np.empty(model.num_states)
    for t in range(split.num_x):
        _, position = split.best(split.states_of[t][split.state_y[support]], vals[:, None])
        column = split._vectors[t].view()[:, split.vector_column.raw[position[0]]]
        onward[split.states_of[t]] = column
    want = model.R[states, 1] + model.discount * (model.T[1].toarray()[states] @ onward)
    assert best == pytest.approx(want, abs=1e-12)
    # the better vectors (entries >= 0) beat the blind ones (< 0) everywhere
    assert np.all(best > oldest)


def _converged_bounds(model: Model, momdp: bool, gap: float) -> tuple[float, float]:
    search = SARSOP(model, momdp=momdp)
    assert isinstance(search.gamma, MomdpAlphaSet) is momdp
    search.run(timeout=60.0, target_gap=gap)
    lower, upper = search.lower_root(), search.upper_root()
    assert upper - lower <= gap
    return lower, upper


@pytest.mark.parametrize("seed, hidden_first", [(3, False), (4, True)])
def test_momdp_and_flat_searches_bracket_the_exact_value(seed: int, hidden_first: bool) -> None:
    model = random_momdp(2, 2, 2, seed=seed, hidden_first=hidden_first)
    epsilon = 5e-8  # exact VI's distance to the optimum
    optimum = exact_value_iteration(model, epsilon=epsilon, max_vectors=500).value(model.b0)
    for momdp in (True, False):
        lower, upper = _converged_bounds(model, momdp, 1e-4)
        assert lower - epsilon <= optimum <= upper + epsilon


@pytest.mark.parametrize("seed, hidden_first", [(12, False), (11, True)])
def test_momdp_and_flat_searches_give_the_same_bounds(seed: int, hidden_first: bool) -> None:
    model = random_momdp(3, 4, 2, seed=seed, hidden_first=hidden_first)
    (low_split, up_split), (low_flat, up_flat) = (
        _converged_bounds(model, True, 1e-3),
        _converged_bounds(model, False, 1e-3),
    )
    # both brackets are 1e-3 wide and hold the optimum, so they overlap
    assert low_split <= up_flat + 1e-9 and low_flat <= up_split + 1e-9
    assert low_split == pytest.approx(low_flat, abs=1e-3)


def test_the_momdp_policy_scores_by_slice_and_survives_a_round_trip(tmp_path) -> None:
    model = random_momdp(3, 4, 2, seed=5, hidden_first=True)
    search = SARSOP(model, momdp=True)
    policy = search.run(timeout=5.0, target_gap=1e-3)
    assert policy.layout is not None and policy.vectors.shape[1] == 4
    assert policy.value(model.b0) == pytest.approx(policy.lower)
    # the flat expansion is a valid lower bound with the same value on one-slice beliefs
    floor = float(model.R.min()) / (1 - model.discount)
    flat = AlphaVectorPolicy(policy.flat_vectors(floor), policy.actions)
    rng = np.random.default_rng(2)
    beliefs = []
    for x in range(3):
        belief = np.zeros(model.num_states)
        states = np.flatnonzero(policy.layout.x == x)
        belief[states] = rng.dirichlet(np.ones(states.size))
        beliefs.append(belief)
        assert flat.value(belief) == pytest.approx(policy.value(belief))
        assert flat.action(belief) == policy.action(belief)
    assert policy.best_vectors(np.array(beliefs)).tolist() == [
        policy.best_vector(b) for b in beliefs
    ]
    # a belief over two slices is worth the sum of its parts
    mixed = 0.3 * beliefs[0] + 0.7 * beliefs[2]
    assert policy.value(mixed) == pytest.approx(
        0.3 * policy.value(beliefs[0]) + 0.7 * policy.value(beliefs[2])
    )
    assert policy.action(mixed) == policy.action(beliefs[2])
    # scored in a batch, one-slice rows together and spread ones alone, as one by one
    batch = np.array([beliefs[1], mixed, beliefs[0], beliefs[2], beliefs[1]])
    assert policy.best_vectors(batch).tolist() == [policy.best_vector(b) for b in batch]
    policy.save(tmp_path / "p.npz")
    again = AlphaVectorPolicy.load(tmp_path / "p.npz")
    assert again.vector_x.tolist() == policy.vector_x.tolist()
    assert again.value(mixed) == policy.value(mixed)
    # the simulated value of the policy is bracketed by the bounds
    run = simulate(model, policy, episodes=2000, seed=0)
    assert policy.lower - run.ci95 - run.truncation <= run.mean
    assert run.mean <= policy.upper + run.ci95 + run.truncation


@pytest.mark.parametrize("momdp", [True, False])
def test_an_initial_belief_over_several_observed_values_gets_a_root_for_each(momdp: bool) -> None:
    spread = _spread_start(random_momdp(3, 3, 2, seed=6))
    search = SARSOP(spread, momdp=momdp)
    assert isinstance(search.gamma, MomdpAlphaSet) is momdp and search.roots.size == 3
    weights = [spread.b0[search.split.x == x].sum() for x in range(3)]
    assert search.root_weights.tolist() == pytest.approx(weights)
    policy = search.run(timeout=20.0, target_gap=1e-3)
    assert policy.upper - policy.lower <= 1e-3
    # the robot sees x at the start: the value is the P(x)-weighted sum of the roots'
    roots = search.tree.lower.raw[search.roots]
    assert policy.lower == pytest.approx(float(search.root_weights @ roots))
    assert initial_value(spread, policy) == pytest.approx(policy.lower, abs=1e-9)
    if momdp:  # a split policy knows the parts of a belief itself
        assert policy.value(spread.b0) == pytest.approx(policy.lower, abs=1e-9)
    # and the simulator, which shows the robot x at the start, agrees
    run = simulate(spread, policy, episodes=3000, seed=1)
    slack = run.ci95 + run.truncation
    assert policy.lower - slack <= run.mean <= policy.upper + slack


def _spread_start(model: Model) -> Model:
    return Model(
        model.states, model.actions, model.observations, model.T, model.O, model.R,
        b0=np.random.default_rng(1).dirichlet(np.ones(model.num_states)),
        discount=model.discount,
    )  # fmt: skip


@pytest.mark.parametrize("momdp", [True, False])
def test_trials_take_the_roots_in_turn(momdp: bool) -> None:
    search = SARSOP(_spread_start(random_momdp(3, 3, 2, seed=6)), momdp=momdp)
    roots = search.roots.tolist()
    turns = [search.trial_root() for _ in range(2 * len(roots))]
    assert sorted(turns[: len(roots)]) == sorted(roots)
    assert turns[: len(roots)] == turns[len(roots) :]


@pytest.mark.parametrize("momdp", [True, False])
def test_the_root_backups_after_a_trial_skip_only_backups_that_change_nothing(momdp: bool) -> None:
    model = _spread_start(random_momdp(3, 4, 2, seed=8, local=True))

    def history(skip: bool) -> list[tuple[int, list[float]]]:
        search, seen = SARSOP(model, momdp=momdp, seed=3), []
        for _ in range(8):
            search.trial()
            for _ in range(3):  # the second and third rounds find roots with nothing new
                if skip:
                    search.back_up_other_roots()
                else:  # every other root with a gap, unconditionally
                    tree = search.tree
                    for root in search.roots.tolist():
                        gap = tree.upper.raw[root] > tree.lower.raw[root]
                        if root != search._last_root and gap:
                            search.backup_lower(root)
                search.refresh_roots()
                seen.append((len(search.gamma), search.tree.lower.raw[search.roots].tolist()))
        return seen

    skipping, always = history(True), history(False)
    assert [count for count, _ in skipping] == [count for count, _ in always]
    for (_, got), (_, want) in zip(skipping, always, strict=True):
        assert got == pytest.approx(want, abs=1e-12)


def test_the_set_is_flat_where_the_model_does_not_allow_a_split_or_is_small() -> None:
    model = random_momdp(2, 3, 2, seed=6)
    sm = SolverModel(model)
    blind = blind_lower_bound(sm)
    assert isinstance(alpha_set_for(model, sm, blind, momdp=False), AlphaSet)
    assert model.num_states < MOMDP_FROM_STATES
    assert isinstance(alpha_set_for(model, sm, blind), AlphaSet)
    assert isinstance(alpha_set_for(model, sm, blind, momdp=True), MomdpAlphaSet)
    with pytest.raises(ValueError, match="no state variable is marked observed"):
        sm_tiger = SolverModel(tiger())
        alpha_set_for(tiger(), sm_tiger, blind_lower_bound(sm_tiger), momdp=True)


def test_pruning_never_empties_a_slice() -> None:
    model = random_momdp(3, 2, 2, seed=7)
    sm = SolverModel(model)
    gamma = alpha_set_for(model, sm, blind_lower_bound(sm), momdp=True)
    count = len(gamma)  # 2 blind vectors on each of 3 slices
    assert gamma.keep(np.zeros(count, dtype=bool)) == count - 3
    assert sorted(gamma.vector_x.view().tolist()) == [0, 1, 2]
    value, best = gamma.best(gamma.states_of[2], np.ones((2, 1)) / 2)
    assert best.tolist() == [2] and np.isfinite(value).all()
