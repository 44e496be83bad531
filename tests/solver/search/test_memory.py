"""solver.search.memory: the bytes of a search's parts, each buffer counted once."""

from __future__ import annotations

import numpy as np

from compiler.ir.examples import random_model
from solver.growing import GrowingArray
from solver.search.memory import _buffer_bytes, memory_report
from solver.search.sarsop import SARSOP


def test_a_shared_buffer_is_counted_once_and_a_growing_array_by_its_capacity() -> None:
    block = np.zeros(1000)
    seen: set[int] = set()
    assert _buffer_bytes([block, block[10:20], {"view": block[:5]}], seen) == block.nbytes
    growing = GrowingArray(np.float64, range(20))  # capacity 40
    assert _buffer_bytes(growing, set()) == 40 * 8


def test_the_parts_grow_with_the_search_and_add_up_to_the_counted_total() -> None:
    search = SARSOP(random_model(30, 3, 3, seed=4, discount=0.95), kernels="numpy")
    before = memory_report(search)
    for _ in range(30):
        search.trial()
        search.maintain()
    after = memory_report(search)
    parts = ("alpha set", "belief-value pairs", "face grid", "initial bounds", "model")
    tree_parts = ("belief tree", "successor cache", "recent successors", "belief keys")
    assert after["counted"] == sum(after[p] for p in (*parts, *tree_parts))
    assert after["belief tree"] > before["belief tree"]
    assert after["successor cache"] > before["successor cache"] > 0  # the root's, then more
    assert after["belief keys"] > before["belief keys"]
    assert after["alpha set"] >= search.gamma.vectors_t.view().nbytes
    assert after["peak resident"] >= after["counted"]
