"""Saving and loading policies by file extension: ``.npz`` (ours, lossless) or ``.policy``.

Examples
--------
>>> import tempfile, pathlib
>>> import numpy as np
>>> from solver.policy.alpha import AlphaVectorPolicy
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> policy = AlphaVectorPolicy(np.array([[1.0, 0.0], [0.0, 1.0]]), [0, 1])
>>> for name in ("p.npz", "p.policy"):
...     save_policy(policy, folder / name)
...     print(name, load_policy(folder / name).vectors.tolist())
p.npz [[1.0, 0.0], [0.0, 1.0]]
p.policy [[1.0, 0.0], [0.0, 1.0]]
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from compiler.errors import Location, ModelFileError, did_you_mean
from compiler.ir.model import Model, read_npz
from solver.policy.alpha import AlphaVectorPolicy
from solver.policy.momdp import Layout, MomdpLayout
from solver.policy.sarsop_xml import read_policy, write_policy

#: Policy file extensions and what they hold.
POLICY_FORMATS = {".npz": "pomdpc alpha vectors", ".policy": "SARSOP XML"}


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in POLICY_FORMATS:
        raise ModelFileError(
            f"cannot tell the policy format of '{path.name}'",
            Location(str(path)),
            did_you_mean(suffix, POLICY_FORMATS)
            if suffix
            else "use a .npz (pomdpc) or .policy (SARSOP XML) file name",
        )
    return suffix


def save_policy(
    policy: AlphaVectorPolicy,
    path: str | os.PathLike[str],
    model: Model | None = None,
    *,
    layout: Layout = "auto",
) -> None:
    """Write ``policy`` in the format ``path``'s extension names, atomically.

    Parameters
    ----------
    policy : AlphaVectorPolicy
    path : path-like
        ``.npz`` (bit-identical on load) or ``.policy`` (SARSOP XML).
    model : Model, optional
        Passed to :func:`solver.policy.sarsop_xml.write_policy` (size check, MOMDP layout).
    layout : {"auto", "flat", "momdp"}
        The vector layout of a ``.policy`` file (:func:`~solver.policy.momdp.policy_layout`
        gives the one a model file needs); an ``.npz`` holds the policy's own vectors (flat,
        or per observed value for a MOMDP policy: :attr:`AlphaVectorPolicy.layout`).
    """
    file = Path(path)
    if _suffix(file) == ".npz":
        policy.save(file)
    else:
        write_policy(policy, file, model=model, layout=layout)


def load_policy(path: str | os.PathLike[str], model: Model | None = None) -> AlphaVectorPolicy:
    """Read a policy written by :func:`save_policy` (or by SARSOP's pomdpsol).

    Parameters
    ----------
    path : path-like
    model : Model, optional
        Checks the policy against the model; required for SARSOP MOMDP-layout files.

    Returns
    -------
    AlphaVectorPolicy
    """
    file = Path(path)
    suffix = _suffix(file)
    if not file.is_file():
        raise ModelFileError("no such file", Location(str(file)))
    if suffix == ".policy":
        return read_policy(file, model)
    policy = _load_npz_policy(file)
    if model is not None:
        _check_fits(policy, model, file)
    return policy


def _load_npz_policy(file: Path) -> AlphaVectorPolicy:
    """:meth:`AlphaVectorPolicy.load`, after :func:`~compiler.ir.model.read_npz` has made
    sure the file is a pomdpc policy archive, so that a text file, a damaged zip or a model
    given as the policy is one located error instead of ``zipfile.BadZipFile``."""
    read_npz(file, "pomdpc-policy")
    try:
        policy = AlphaVectorPolicy.load(file)
    except (KeyError, ValueError, TypeError, IndexError) as exc:
        problem = f"no array or field {exc}" if isinstance(exc, KeyError) else str(exc)
        raise ModelFileError(
            f"a damaged pomdpc policy file ({problem})", Location(str(file))
        ) from None
    return policy


def _check_fits(policy: AlphaVectorPolicy, model: Model, file: Path) -> None:
    if policy.num_states != model.num_states:
        raise ModelFileError(
            f"the policy's vectors have {policy.num_states} entries but the model has "
            f"{model.num_states} states",
            Location(str(file)),
            "was the policy computed for another model?",
        )
    if policy.layout is not None:
        split = MomdpLayout.of(model)
        if not (
            np.array_equal(split.x, policy.layout.x) and np.array_equal(split.y, policy.layout.y)
        ):
            raise ModelFileError(
                "the policy splits the states by other observed variables than the model's "
                f"({', '.join(model.observed_variables) or 'none'})",
                Location(str(file)),
                "was the policy computed for another model?",
            )
    if policy.num_vectors and int(policy.actions.max()) >= model.num_actions:
        raise ModelFileError(
            f"the policy uses action {int(policy.actions.max())} but the model has "
            f"{model.num_actions} actions",
            Location(str(file)),
        )
