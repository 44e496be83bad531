"""Differential test against Storm: P(phi) through our DRA product equals Storm's ``P=? [phi]``.

Storm (stormpy 2.0.0) builds its own deterministic automaton with Spot, sharing no code with
ours. 220 random formulas of depth <= 4 over a, b, c (seeded), each on a random labelled
Markov chain of 5-30 states; the formula goes to Storm in ``! & | X F G U`` only
(:func:`solver.ltl.syntax.to_storm`). The chain is written as DRN text with one extra
unreachable state carrying every label (Storm rejects a label no state has).
"""

from __future__ import annotations

import collections
import random
import tempfile
from pathlib import Path

import numpy as np
import pytest

from solver.ltl.product import chain_probability
from solver.ltl.syntax import to_storm, to_text
from solver.ltl.translate import translate
from tests.solver.ltl.formulas import random_formula

stormpy = pytest.importorskip("stormpy", reason="stormpy (optional test extra) is not installed")

FORMULAS = 220
PROPS = ("a", "b", "c")


def random_chain(rng: random.Random):
    n = rng.randint(5, 30)
    P = np.zeros((n, n))
    for s in range(n):
        if rng.random() < 0.15:
            P[s, s] = 1.0
            continue
        succ = rng.sample(range(n), rng.randint(1, min(4, n)))
        weights = [rng.random() + 0.05 for _ in succ]
        for t, w in zip(succ, weights, strict=True):
            P[s, t] += w / sum(weights)
    chances = {"a": 0.4, "b": 0.4, "c": 0.2}
    labels = {p: np.array([rng.random() < chances[p] for _ in range(n)]) for p in PROPS}
    return P, labels


def drn_text(P: np.ndarray, labels) -> str:
    n = len(P)
    lines = ["@type: DTMC", "@parameters", "", "@reward_models", "", "@nr_states", str(n + 1)]
    lines += ["@nr_choices", str(n + 1), "@model"]
    for s in range(n):
        names = " ".join(p for p in PROPS if labels[p][s])
        lines += [f"state {s}{' init' if s == 0 else ''} {names}".rstrip(), "\taction 0"]
        lines += [f"\t\t{t} : {float(P[s, t])!r}" for t in np.flatnonzero(P[s])]
    lines += [f"state {n} {' '.join(PROPS)}", "\taction 0", f"\t\t{n} : 1.0"]
    return "\n".join(lines) + "\n"


def storm_probability(P: np.ndarray, labels, formula, folder: Path, k: int) -> float:
    path = folder / f"chain{k}.drn"
    path.write_text(drn_text(P, labels))
    model = stormpy.build_model_from_drn(str(path))
    prop = stormpy.parse_properties(f"P=? [{to_storm(formula)}]")[0]
    result = stormpy.model_checking(model, prop)
    return result.get_value(model.initial_states[0])


def test_probabilities_equal_storms(capsys):
    rng = random.Random(20261212)
    used = collections.Counter()
    largest = 0.0
    strictly_between = storm_failures = compared = 0
    with tempfile.TemporaryDirectory() as folder:
        while compared < FORMULAS:
            formula = random_formula(rng, 4)
            P, labels = random_chain(rng)
            try:
                theirs = storm_probability(P, labels, formula, Path(folder), compared)
            except RuntimeError as err:
                # Storm 2.0.0 fails on some of Spot's generalised-Rabin automata ("The
                # acceptance given by the Acceptance and by the acc-name headers do not
                # match"): not a verdict on our automaton, so that formula is replaced
                assert "acc-name" in str(err), str(err)
                storm_failures += 1
                continue
            dra = translate(formula)
            used[dra.construction] += 1
            ours = chain_probability(P, labels, 0, dra)
            assert ours == pytest.approx(theirs, abs=1e-6), to_text(formula)
            largest = max(largest, abs(ours - theirs))
            strictly_between += 0.01 < ours < 0.99
            compared += 1
    with capsys.disabled():
        print(
            f"\nStorm differential: {compared} formulas, constructions {dict(used)}, "
            f"{strictly_between} values in (0.01, 0.99), max |ours - Storm| = {largest:.2e}, "
            f"{storm_failures} formulas replaced because Storm failed on them"
        )
    assert storm_failures < FORMULAS // 10
    assert used["direct"] > 0 and used["safra"] > 0
