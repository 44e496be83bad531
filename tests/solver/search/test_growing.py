"""solver.growing: stores that grow by a quarter and compact in place."""

from __future__ import annotations

import numpy as np

from solver.growing import GROWTH, GrowingArray, GrowingMatrix, move_rows


def test_a_growing_array_keeps_its_values_and_over_allocates_by_a_quarter_at_most() -> None:
    values = GrowingArray(np.int64)
    for k in range(5000):
        values.append(k)
    assert values.view().tolist() == list(range(5000))
    assert values._data.size <= GROWTH * 5000 + 1


def test_a_matrix_grows_by_a_quarter_and_keeps_its_columns() -> None:
    rng = np.random.default_rng(3)
    columns = rng.normal(size=(7, 500))
    matrix = GrowingMatrix(7, capacity=4)
    for k in range(500):
        matrix.append(columns[:, k])
    assert np.array_equal(matrix.view(), columns)
    assert 500 <= matrix.capacity <= GROWTH * 500 + 1


def test_keep_compacts_in_place_as_replace_does_with_a_copy() -> None:
    rng = np.random.default_rng(4)
    columns = rng.normal(size=(300, 900))
    mask = rng.random(900) < 0.7
    compacted, replaced = GrowingMatrix(300), GrowingMatrix(300)
    for k in range(900):
        compacted.append(columns[:, k])
        replaced.append(columns[:, k])
    buffer = compacted._data
    compacted.keep(mask)
    replaced.replace(replaced.view()[:, mask])
    assert np.array_equal(compacted.view(), columns[:, mask])
    assert np.array_equal(replaced.view(), columns[:, mask])
    assert compacted._data is buffer  # 70% kept: the buffer is reused, not copied
    compacted.append(columns[:, 0])
    assert np.array_equal(compacted.view()[:, -1], columns[:, 0])


def test_after_pruning_most_columns_the_buffer_shrinks() -> None:
    matrix = GrowingMatrix(3)
    for k in range(1000):
        matrix.append(np.full(3, float(k)))
    keep = np.zeros(1000, dtype=bool)
    keep[::50] = True
    matrix.keep(keep)
    assert matrix.view()[0].tolist() == [float(k) for k in range(0, 1000, 50)]
    assert matrix.capacity == 64  # the smallest buffer
    matrix.replace(np.ones((3, 10)))
    assert matrix.capacity == 64 and matrix.view().shape == (3, 10)


def test_moving_rows_in_place_gives_the_matrix_of_the_new_width() -> None:
    rng = np.random.default_rng(6)
    for _ in range(200):
        rows, old = int(rng.integers(1, 60)), int(rng.integers(1, 40))
        new = int(rng.integers(1, 50))
        filled = int(rng.integers(0, min(old, new) + 1))
        matrix = rng.normal(size=(rows, old))
        flat = np.full(rows * max(old, new), np.nan)
        flat[: rows * old] = matrix.ravel()
        move_rows(flat, rows, old, new, filled)
        moved = flat[: rows * new].reshape(rows, new)[:, :filled]
        assert np.array_equal(moved, matrix[:, :filled]), (rows, old, new, filled)


def test_a_matrix_grows_and_shrinks_in_its_own_buffer_unless_a_view_is_alive() -> None:
    rng = np.random.default_rng(7)
    columns = rng.normal(size=(500, 300))
    matrix = GrowingMatrix(500, capacity=8)
    for k in range(300):
        matrix.append(columns[:, k])
    assert matrix.copied_bytes == 0  # reallocated, never copied
    assert np.array_equal(matrix.view(), columns)
    keep = np.zeros(300, dtype=bool)
    keep[::10] = True
    matrix.keep(keep)  # 30 of 300 kept: the buffer shrinks, in place too
    assert matrix.copied_bytes == 0 and matrix.capacity == 64
    assert np.array_equal(matrix.view(), columns[:, keep])
    held = matrix.view()  # alive while the matrix grows: the buffer is copied instead
    for k in range(100):
        matrix.append(columns[:, k])
    assert matrix.copied_bytes > 0
    assert np.array_equal(held, columns[:, keep])
    assert np.array_equal(matrix.view(), np.hstack([columns[:, keep], columns[:, :100]]))
