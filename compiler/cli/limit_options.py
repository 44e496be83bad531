"""``--max-states`` and ``--max-nonzeros``: the size limits of one command (docs/limits.md).

Every command that reads or compiles a model (compile, info, validate, convert, explain, solve,
simulate) takes them; :func:`add_limit_options` adds both and runs the command's handler with
those limits in force (:func:`compiler.ir.limits.using`), the environment's
``POMDPC_MAX_STATES`` / ``POMDPC_MAX_NONZEROS`` (or the defaults) standing for an absent one.

Examples
--------
>>> parser = argparse.ArgumentParser()
>>> add_limit_options(parser, lambda args: 0)
>>> parser.parse_args(["--max-states", "5000"]).max_states
5000
"""

from __future__ import annotations

import argparse
import functools
from collections.abc import Callable

from compiler.cli import options

Handler = Callable[[argparse.Namespace], int]


def add_limit_options(parser: argparse.ArgumentParser, handler: Handler) -> None:
    """Add ``--max-states N`` and ``--max-nonzeros N`` and set ``handler`` to run under them.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        One subcommand's parser.
    handler : callable
        The subcommand's ``run_...`` function; the parser's ``handler`` default becomes a
        wrapper of the same name that puts the limits in force while it runs.
    """
    group = parser.add_argument_group("size limits (docs/limits.md)")
    group.add_argument(
        "--max-states",
        type=options.at_least_one,
        default=None,
        metavar="N",
        help="refuse state, action or observation spaces larger than N "
        "(default: $POMDPC_MAX_STATES or 1000000)",
    )
    group.add_argument(
        "--max-nonzeros",
        type=options.at_least_one,
        default=None,
        metavar="N",
        help="refuse models (and single ops or statements) storing more than N non-zeros "
        "(default: $POMDPC_MAX_NONZEROS or 20000000)",
    )
    parser.set_defaults(handler=_under_limits(handler))


def _under_limits(handler: Handler) -> Handler:
    @functools.wraps(handler)
    def run(args: argparse.Namespace) -> int:
        # imported here, as every handler imports what it runs: `pomdpc --help` stays light
        from compiler.ir import limits

        chosen = limits.current().replace(
            max_states=getattr(args, "max_states", None),
            max_nonzeros=getattr(args, "max_nonzeros", None),
        )
        with limits.using(chosen):
            return handler(args)

    return run
