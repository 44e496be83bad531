"""Similarity metrics (seed 002 IV.C)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from building_blocks import DATA_DIR
from compiler.upper.similarity import (
    MetricError,
    accuracy_metric,
    activity_metric,
    confusion_metric,
    constant_metric,
    metric_from_spec,
    observation_rows,
    phonetic_distance,
    speech_metric,
)


def test_papers_example_similar_utterances_confuse_more():
    """'hello robot' mixes up with 'hold position' more than with 'bring me the cup please'."""
    similar = observation_rows(speech_metric(["hello robot", "hold position"]))
    dissimilar = observation_rows(speech_metric(["hello robot", "bring me the cup please"]))
    assert similar[0, 1] > dissimilar[0, 1]
    # "the probability distribution in the first example is more evenly distributed"
    assert abs(similar[0, 0] - similar[0, 1]) < abs(dissimilar[0, 0] - dissimilar[0, 1])
    for rows in (similar, dissimilar):
        assert np.allclose(rows.sum(axis=1), 1.0) and (np.diag(rows) > 0.5).all()


def test_phonetic_distance_is_a_normalised_symmetric_distance():
    assert phonetic_distance("hello robot", "hello robot") == 0.0
    assert phonetic_distance("", "") == 0.0 and phonetic_distance("", "hello") == 1.0
    a, b = "to the left table", "to the right table"
    assert phonetic_distance(a, b) == phonetic_distance(b, a)
    assert 0.0 < phonetic_distance(a, b) < phonetic_distance(a, "hello robot") <= 1.0


@given(st.lists(st.text(alphabet="abcdefghij ", max_size=12), min_size=1, max_size=5))
def test_speech_observation_rows_are_distributions_peaked_on_the_truth(utterances):
    rows = observation_rows(speech_metric(utterances))
    assert np.allclose(rows.sum(axis=1), 1.0)
    assert (rows.diagonal()[:, None] >= rows - 1e-12).all()


def test_confusion_table_rows_reproduce_the_measured_rates():
    table = {
        "hello robot": {"hello robot": 45, "hold position": 5},
        "hold position": {"hold position": 40, "hello robot": 10},
    }
    rows = observation_rows(
        confusion_metric(
            ["Greeted", "Holding"],
            table,
            aliases={"hello robot": "Greeted", "hold position": "Holding"},
        )
    )
    assert rows.tolist() == [[0.9, 0.1], [0.2, 0.8]]
    with pytest.raises(MetricError, match="unknown utterance 'hullo'"):
        confusion_metric(["a"], {"hullo": {"a": 1}})
    with pytest.raises(MetricError, match="no counts for 'b'"):
        confusion_metric(["a", "b"], {"a": {"a": 1}})


def test_waiter_confusion_table_confuses_the_two_destinations_most():
    values = ["NoDialog", "Greeted", "WishCup", "DestLeft", "DestRight"]
    spec = {
        "speech": {
            "utterances": dict.fromkeys(values, "x"),
            "confusion": "waiter_speech_confusion.yaml",
        }
    }
    rows = observation_rows(metric_from_spec(spec, values, DATA_DIR))
    off = rows - np.diag(np.diag(rows))
    assert np.unravel_index(off.argmax(), off.shape) in {(3, 4), (4, 3)}


def test_activity_metric_follows_features_and_margins():
    features = {
        "point_fwd": ["arm", "right", "still"],
        "point_back": ["arm", "right", "still"],
        "walk": ["legs", "still"],
    }
    values = ["point_fwd", "point_back", "walk"]
    m = activity_metric(
        features,
        values,
        margins={"point_fwd": {"point_back": 0.2}},
        default_margin=2.0,
        alpha=1.0,
        floor=0.0,
    )
    assert m[0, 0] == 1.0 and m[0, 1] == m[1, 0] == pytest.approx(np.exp(-0.2))
    assert m[0, 2] == pytest.approx(0.25 * np.exp(-2.0))
    sharper = activity_metric(
        features, values, margins={"point_fwd": {"point_back": 0.2}}, alpha=3.0, floor=0.0
    )
    assert sharper[0, 1] < m[0, 1]  # a larger scale factor separates activities more
    with pytest.raises(MetricError, match="no feature set for activity 'sit'"):
        activity_metric(features, ["sit"])


def test_accuracy_and_constant_metrics():
    m = accuracy_metric(4, 0.9)
    assert np.allclose(observation_rows(m).sum(axis=1), 1) and m[0, 3] == 0.0
    assert constant_metric(["a", "b"], "b").tolist() == [[0.0, 1.0], [0.0, 1.0]]
    with pytest.raises(MetricError):
        metric_from_spec({"telepathy": 1}, ["a"], DATA_DIR)
