"""The ``pomdpc`` command line.

Each group of subcommands lives in its own module exposing ``register(subparsers)``; this
module only assembles them and turns every :class:`~compiler.errors.PomdpcError` into a
``FILE:LINE:COL: error: MESSAGE`` line on stderr with exit code 2 (no traceback).
Located warnings (:class:`~compiler.errors.PomdpcWarning`) print as ``...: warning: ...``.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from compiler.errors import PomdpcError, PomdpcWarning

#: Modules contributing subcommands, in help order.
COMMAND_MODULES = (
    "compiler.cli.model_commands",
    "compiler.cli.solve_commands",
    "compiler.cli.simulate_commands",
    "compiler.cli.ontology_commands",
)

EXIT_USER_ERROR = 2
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141


def _show_warning(message, category, filename, lineno, file=None, line=None):  # noqa: ANN001
    stream = file or sys.stderr
    if isinstance(message, PomdpcWarning):
        print(message.format(), file=stream)
    else:
        print(f"warning: {message}", file=stream)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="pomdpc",
        description="Compile POMDPs of robot missions from building blocks, solve them, run them.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for module_name in COMMAND_MODULES:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:  # that command group is not part of this build
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``pomdpc`` with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    previous = warnings.showwarning
    warnings.showwarning = _show_warning
    try:
        code = int(args.handler(args) or 0)
        sys.stdout.flush()  # a closed pipe must surface here, not at interpreter exit
        return code
    except PomdpcError as err:
        print(err.format(), file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("pomdpc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`pomdpc explain ... | head`): stop quietly, as cat does.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    finally:
        warnings.showwarning = previous


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
