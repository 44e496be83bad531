"""Numbers inside perception metrics follow the one number rule (issue 11, class 3)."""

from pathlib import Path

import pytest

from compiler.upper.similarity import MetricError, metric_from_spec

VALUES = ["a", "b"]


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ({"accuracy": "0.9"}, r"accuracy must be a number, not the text '0.9' \(drop the quotes"),
        ({"accuracy": float("nan")}, r"accuracy must lie in \[0, 1\], not nan"),
        ({"accuracy": 1.5}, r"accuracy must lie in \[0, 1\], not 1.5"),
        ({"matrix": [[1, "2"], [0, 1]]}, r"a matrix entry must be a number, not the text '2'"),
        ({"matrix": [[1, float("inf")], [0, 1]]}, r"a matrix entry must lie in \[0, inf\)"),
        ({"matrix": [[1, 2], [0]]}, "a matrix metric must be a list of equally long rows"),
        (
            {"activity": {"features": {"a": [], "b": []}, "margins": {"a": {"b": "0.5"}}}},
            r"margin a - b must be a number, not the text '0.5'",
        ),
        ({"activity": {"features": {"a": [], "b": []}, "alpha": "nan"}}, "alpha must be a number"),
        ({"speech": {"utterances": {"a": "x", "b": "y"}, "floor": -1}}, r"floor must lie in \[0"),
    ],
)
def test_metric_numbers_are_finite_numbers_in_range(spec, message):
    with pytest.raises(MetricError, match=message):
        metric_from_spec(spec, VALUES, Path("."))


def test_valid_metrics_still_build():
    assert metric_from_spec({"matrix": [[3, 1], [1, 3]]}, VALUES, Path(".")).tolist() == [
        [3.0, 1.0],
        [1.0, 3.0],
    ]
    assert metric_from_spec({"accuracy": 1}, VALUES, Path(".")).tolist() == [[1, 0], [0, 1]]
