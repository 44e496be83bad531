"""Similarity metrics for observation models of HRI modalities (seed 002, IV.C).

An observation model of one modality is obtained from a similarity metric ``m`` between its
values: ``O_mod(i, j) = m(i, j) / sum_j m(i, j)``: the more similar two states' percepts, the
more often one is perceived as the other. The metrics here return the matrix ``m`` (rows:
true values, columns: perceived values); the lower tier's ``similarity`` function normalises
it and combines the modalities into the product observation space.

- **Speech** from an experimentally acquired confusion table (:func:`confusion_metric`), or,
  without one, from the phonetic distance of the utterance texts (:func:`phonetic_distance`,
  metaphone codes compared by Levenshtein distance; phonetic distance correlates with word
  confusion in recognisers, seed 002 ref. [17]): ``m(i, j) = exp(-sharpness * d(i, j))``.
- **Activities** from feature sets and SVM margins (:func:`activity_metric`). Seed 002's
  formula is garbled in the source text; it is re-derived here as
  ``m(i, j) = |F_i ∩ F_j| / |F_i ∪ F_j| * exp(-alpha * margin(i, j))``: activities that
  share many important features and that the classifier separates by a small margin are
  confused more (pointing forward vs. backward with the same arm, not pointing vs. walking).
- **Localisation** with one accuracy, errors going to neighbouring regions
  (:func:`accuracy_metric`).

Examples
--------
>>> m = speech_metric(["hello robot", "hold position"])
>>> O = observation_rows(m)
>>> bool(O[0, 1] > 0.05)
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import jellyfish
import numpy as np

from compiler.yaml_lines import accepted_range, load_yaml, number_text_hint

#: Metric kinds a perception block may name in a template (``{kind: {...}}``).
METRIC_KINDS = ("speech", "activity", "accuracy", "constant", "matrix")


class MetricError(ValueError):
    """A metric specification that cannot be evaluated; the upper tier locates it."""


def phonetic_code(text: str) -> str:
    """The metaphone code of an utterance, word by word (spaces removed).

    Examples
    --------
    >>> phonetic_code("hello robot")
    'HLRBT'
    """
    return "".join(jellyfish.metaphone(word) for word in text.split())


def phonetic_distance(a: str, b: str) -> float:
    """Normalised phonetic distance in ``[0, 1]`` between two utterances.

    The Levenshtein distance of the metaphone codes divided by the longer code's length, so
    that utterances differing in sound *and* length are far apart. Two silent (empty)
    utterances have distance 0; silence and speech distance 1.

    Parameters
    ----------
    a, b : str
        Utterance texts.

    Returns
    -------
    float

    Examples
    --------
    >>> near = phonetic_distance("hello robot", "hold position")
    >>> far = phonetic_distance("hello robot", "bring me the cup please")
    >>> bool(near < far)
    True
    """
    code_a, code_b = phonetic_code(a), phonetic_code(b)
    longest = max(len(code_a), len(code_b))
    if longest == 0:
        return 0.0
    return jellyfish.levenshtein_distance(code_a, code_b) / longest


def speech_metric(
    utterances: Sequence[str], *, sharpness: float = 4.0, floor: float = 0.0, cutoff: float = 0.0
) -> np.ndarray:
    """Phonetic similarity ``m(i, j) = exp(-sharpness * d(i, j)) + floor`` of utterances.

    Similarities below ``cutoff`` become 0 (utterances that far apart are never confused),
    which keeps observation models of large vocabularies sparse.

    Parameters
    ----------
    utterances : sequence of str
        One utterance per state value (``""`` for silence).
    sharpness : float
        How fast similarity falls with distance (> 0).
    floor : float
        Background confusion added to every entry (>= 0).
    cutoff : float
        Similarities below it are set to 0 (the diagonal, 1, is always kept).

    Returns
    -------
    numpy.ndarray, shape (n, n)

    Examples
    --------
    >>> speech_metric(["yes", "yes"]).tolist()
    [[1.0, 1.0], [1.0, 1.0]]
    """
    if sharpness <= 0 or floor < 0:
        raise MetricError("sharpness must be positive and floor non-negative")
    n = len(utterances)
    distance = np.array(
        [[phonetic_distance(utterances[i], utterances[j]) for j in range(n)] for i in range(n)]
    )
    metric = np.exp(-sharpness * distance)
    metric[metric < cutoff] = 0.0
    return metric + floor


def confusion_metric(
    values: Sequence[str],
    table: Mapping[str, Mapping[str, float]],
    *,
    aliases: Mapping[str, str] | None = None,
    floor: float = 0.0,
) -> np.ndarray:
    """A metric from a confusion table ``said -> {recognised: count}``.

    Parameters
    ----------
    values : sequence of str
        The state values in order.
    table : mapping
        Counts (or any non-negative weights). Keys are values or, through ``aliases``,
        utterance texts. Missing pairs count 0.
    aliases : mapping, optional
        ``utterance text -> value`` so that tables may be keyed by what was said.
    floor : float
        Added to every entry.

    Returns
    -------
    numpy.ndarray, shape (n, n)

    Examples
    --------
    >>> confusion_metric(["a", "b"], {"a": {"a": 9, "b": 1}, "b": {"b": 10}}).tolist()
    [[9.0, 1.0], [0.0, 10.0]]
    """
    index = {v: i for i, v in enumerate(values)}
    for text, value in (aliases or {}).items():
        index.setdefault(text, index[value])
    m = np.zeros((len(values), len(values)))
    for said, row in table.items():
        if said not in index:
            raise MetricError(f"confusion table names unknown utterance '{said}'")
        if not isinstance(row, Mapping):
            raise MetricError(f"confusion row of '{said}' must map utterances to counts")
        for heard, count in row.items():
            if heard not in index:
                raise MetricError(f"confusion table names unknown utterance '{heard}'")
            if isinstance(count, bool) or not isinstance(count, int | float) or count < 0:
                raise MetricError(f"confusion count {said} -> {heard} must be >= 0")
            m[index[said], index[heard]] = float(count)
    m += floor
    empty = np.flatnonzero(m.sum(axis=1) <= 0)
    if empty.size:
        raise MetricError(f"confusion table has no counts for '{values[int(empty[0])]}'")
    return m


def activity_metric(
    features: Mapping[str, Sequence[str]],
    values: Sequence[str],
    *,
    margins: Mapping[str, Mapping[str, float]] | None = None,
    default_margin: float = 2.0,
    alpha: float = 1.0,
    floor: float = 0.01,
) -> np.ndarray:
    """Activity similarity from feature sets and SVM margins (module docstring).

    ``m(i, j) = J(F_i, F_j) * exp(-alpha * margin(i, j)) + floor`` with the Jaccard index
    ``J`` (1 for two empty sets) and ``margin(i, i) = 0``; margins are symmetric, pairs not
    listed get ``default_margin``.

    Parameters
    ----------
    features : mapping
        Activity -> its important features ``F_a``.
    values : sequence of str
        The activity values in order (each must have a feature list).
    margins : mapping, optional
        ``{a: {b: margin}}`` between SVM classifications of a and b.
    default_margin, alpha, floor : float

    Returns
    -------
    numpy.ndarray, shape (n, n)

    Examples
    --------
    >>> f = {"point_fwd": ["arm", "right"], "point_back": ["arm", "right"], "walk": ["legs"]}
    >>> m = activity_metric(f, ["point_fwd", "point_back", "walk"],
    ...                     margins={"point_fwd": {"point_back": 0.5}}, floor=0.0)
    >>> bool(m[0, 1] > m[0, 2])
    True
    """
    missing = [v for v in values if v not in features]
    if missing:
        raise MetricError(f"no feature set for activity '{missing[0]}'")
    sets = [frozenset(features[v]) for v in values]
    margin = np.full((len(values), len(values)), float(default_margin))
    np.fill_diagonal(margin, 0.0)
    position = {v: i for i, v in enumerate(values)}
    for a, row in (margins or {}).items():
        for b, value in row.items():
            if a not in position or b not in position:
                unknown = a if a not in position else b
                raise MetricError(f"margin names unknown activity '{unknown}'")
            number = metric_number(value, f"margin {a} - {b}", 0.0)
            margin[position[a], position[b]] = margin[position[b], position[a]] = number
    jaccard = np.array(
        [[_jaccard(x, y) for y in sets] for x in sets],
    )
    return jaccard * np.exp(-alpha * margin) + floor


def _jaccard(x: frozenset[str], y: frozenset[str]) -> float:
    union = len(x | y)
    return 1.0 if union == 0 else len(x & y) / union


def accuracy_metric(size: int, accuracy: float) -> np.ndarray:
    """``accuracy`` on the diagonal, the rest shared by the neighbouring values.

    Localisation confuses a region with the regions next to it (in the variable's value
    order), never with far away ones, which also keeps the observation model sparse. At the
    two ends the single neighbour gets the whole error mass.

    Examples
    --------
    >>> accuracy_metric(3, 0.8).round(2).tolist()
    [[0.8, 0.2, 0.0], [0.1, 0.8, 0.1], [0.0, 0.2, 0.8]]
    """
    if size == 1:
        return np.ones((1, 1))
    m = np.zeros((size, size))
    index = np.arange(size)
    m[index, index] = accuracy
    neighbours = np.full(size, 2.0)
    neighbours[[0, -1]] = 1.0
    m[index[1:], index[:-1]] = (1.0 - accuracy) / neighbours[1:]
    m[index[:-1], index[1:]] = (1.0 - accuracy) / neighbours[:-1]
    return m


def constant_metric(values: Sequence[str], percept: str) -> np.ndarray:
    """Every value is perceived as ``percept`` (silence when nobody speaks, nobody in view).

    Such a percept carries no information, like a uniform one, but has one outcome instead
    of ``n``, which keeps the solvers' observation branching small.

    Examples
    --------
    >>> constant_metric(["quiet", "hello"], "quiet").tolist()
    [[1.0, 0.0], [1.0, 0.0]]
    """
    if percept not in values:
        raise MetricError(f"constant percept '{percept}' is not one of {list(values)}")
    m = np.zeros((len(values), len(values)))
    m[:, list(values).index(percept)] = 1.0
    return m


def observation_rows(metric: np.ndarray) -> np.ndarray:
    """``O(i, j) = m(i, j) / sum_j m(i, j)`` (seed 002, IV.C).

    Examples
    --------
    >>> observation_rows(np.array([[3.0, 1.0], [1.0, 1.0]])).tolist()
    [[0.75, 0.25], [0.5, 0.5]]
    """
    metric = np.asarray(metric, dtype=np.float64)
    sums = metric.sum(axis=1, keepdims=True)
    if (sums <= 0).any():
        raise MetricError("a metric row is all zero")
    return metric / sums


def metric_from_spec(spec: Mapping[str, Any], values: Sequence[str], base_dir: Path) -> np.ndarray:
    """Evaluate a perception block's metric specification ``{kind: {...}}``.

    Parameters
    ----------
    spec : mapping
        One key of :data:`METRIC_KINDS`: ``speech: {utterances, confusion, sharpness,
        floor, cutoff}`` (``confusion`` a YAML file relative to ``base_dir``, or ``""`` for the
        phonetic metric), ``activity: {features, margins, defaultMargin, alpha, floor}``,
        ``accuracy: p``, ``constant: VALUE`` or ``matrix: [[...]]``.
    values : sequence of str
        The values of the perceived variable, in order.
    base_dir : Path
        Folder that relative table paths start from.

    Returns
    -------
    numpy.ndarray, shape (n, n)

    Examples
    --------
    >>> metric_from_spec({"accuracy": 0.9}, ["a", "b"], Path(".")).round(2).tolist()
    [[0.9, 0.1], [0.1, 0.9]]
    """
    if not isinstance(spec, Mapping) or len(spec) != 1:
        raise MetricError(f"a metric must be one of {', '.join(METRIC_KINDS)}: {{kind: ...}}")
    kind, body = next(iter(spec.items()))
    if kind == "accuracy":
        return accuracy_metric(len(values), metric_number(body, "accuracy", 0.0, 1.0))
    if kind == "matrix":
        return _matrix(body)
    if kind == "constant":
        return constant_metric(values, str(body))
    if kind == "speech":
        return _speech_from_spec(body, values, base_dir)
    if kind == "activity":
        if not isinstance(body, Mapping) or "features" not in body:
            raise MetricError("an activity metric needs {features: {activity: [feature, ...]}}")
        return activity_metric(
            body["features"],
            values,
            margins=body.get("margins") or {},
            default_margin=metric_number(body.get("defaultMargin", 2.0), "defaultMargin", 0.0),
            alpha=metric_number(body.get("alpha", 1.0), "alpha", 0.0),
            floor=metric_number(body.get("floor", 0.01), "floor", 0.0),
        )
    raise MetricError(f"unknown metric kind '{kind}' (expected {', '.join(METRIC_KINDS)})")


def metric_number(
    value: Any, what: str, low: float | None = None, high: float | None = None
) -> float:
    """A metric's number, by the one number rule of :meth:`compiler.yaml_lines.YamlNode.as_number`.

    A number (not text such as ``"0.9"``, not a bool), finite, in ``[low, high]``.

    Examples
    --------
    >>> metric_number(0.9, "accuracy", 0.0, 1.0)
    0.9
    >>> metric_number("0.9", "accuracy", 0.0, 1.0)
    Traceback (most recent call last):
    ...
    compiler.upper.similarity.MetricError: accuracy must be a number, not the text '0.9' (drop the quotes: write 0.9)
    """  # noqa: E501
    if isinstance(value, str):
        hint = number_text_hint(value)
        raise MetricError(f"{what} must be a number, not the text '{value}'" + _hint(hint))
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise MetricError(f"{what} must be a number, not {value!r}")
    number = float(value)
    if (
        not np.isfinite(number)
        or (low is not None and number < low)
        or (high is not None and number > high)
    ):
        raise MetricError(f"{what} must lie in {accepted_range(low, high)}, not {value!r}")
    return number


def _hint(hint: str | None) -> str:
    return "" if hint is None else f" ({hint})"


def _matrix(body: Any) -> np.ndarray:
    """A ``matrix:`` metric: a nested list of finite non-negative numbers."""
    rows = body if isinstance(body, list) else [body]
    for row in rows:
        for entry in row if isinstance(row, list) else [row]:
            metric_number(entry, "a matrix entry", 0.0)
    try:
        return np.asarray(body, dtype=np.float64)
    except ValueError:
        raise MetricError("a matrix metric must be a list of equally long rows") from None


def _speech_from_spec(body: Mapping[str, Any], values: Sequence[str], base_dir: Path) -> np.ndarray:
    utterances = body.get("utterances") or {}
    missing = [v for v in values if v not in utterances]
    if missing:
        raise MetricError(f"no utterance given for dialog value '{missing[0]}'")
    texts = [str(utterances[v]) for v in values]
    floor = metric_number(body.get("floor", 0.0), "floor", 0.0)
    table_path = str(body.get("confusion") or "")
    if not table_path:
        return speech_metric(
            texts,
            sharpness=metric_number(body.get("sharpness", 4.0), "sharpness", 0.0),
            floor=floor,
            cutoff=metric_number(body.get("cutoff", 0.0), "cutoff", 0.0),
        )
    table = load_confusion_table(base_dir / table_path)
    aliases = {text: value for value, text in zip(values, texts, strict=True)}
    return confusion_metric(values, table, aliases=aliases, floor=floor)


def load_confusion_table(path: Path) -> dict[str, dict[str, float]]:
    """Read a confusion table YAML file ``said: {recognised: count}`` (plain data only).

    Examples
    --------
    >>> from building_blocks import DATA_DIR
    >>> table = load_confusion_table(DATA_DIR / "waiter_speech_confusion.yaml")
    >>> table["DestLeft"]["DestRight"]
    25
    """
    data = load_yaml(path).to_python()
    if not isinstance(data, dict) or not all(isinstance(r, dict) for r in data.values()):
        raise MetricError(f"{path}: a confusion table maps utterances to {{utterance: count}}")
    return data
